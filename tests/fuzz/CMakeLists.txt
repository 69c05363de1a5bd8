# libFuzzer targets (DELASSUS_FUZZ, clang only; see docs/reliability.md). Each links
# libFuzzer's main through -fsanitize=fuzzer; the libraries carry the coverage and sanitizer
# instrumentation of the reliability block of the top CMakeLists.txt.
foreach(fuzzer fclib_fuzzer lcp_fuzzer options_fuzzer)
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_include_directories(${fuzzer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${fuzzer} PRIVATE delassus_problems delassus_warnings)
  target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${fuzzer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()

# Seed corpora: the fclib seeds are written by the project's own writer (fclib_seeds), so they
# follow the reader; the LCP and options seeds are small hand-written files in corpus/.
add_executable(fclib_seeds fclib_seeds.cpp)
target_include_directories(fclib_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fclib_seeds PRIVATE delassus_files delassus_warnings)
set_target_properties(fclib_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
