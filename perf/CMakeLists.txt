# perf/: benchmarks, each one documented command (docs/dynamics-benchmark.md).
add_executable(delassus_step_benchmark step_benchmark.cpp)
target_link_libraries(delassus_step_benchmark PRIVATE delassus_problems delassus_warnings)
