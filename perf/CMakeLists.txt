# perf/: benchmarks, each one documented command (docs/dynamics-benchmark.md).
add_executable(delassus_step_benchmark step_benchmark.cpp)
target_link_libraries(delassus_step_benchmark PRIVATE delassus_problems delassus_warnings)

# --- siconos peer (begin) ---
# Siconos numerics 4.4 (Debian libsiconos-numerics-dev), the peer of issue 7: linked here (and
# in tests/) only, never from the core libraries. Its C headers need restrict spelt __restrict
# in C++, and are included as system headers (their warnings are not ours).
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
find_path(SICONOS_NUMERICS_INCLUDE_DIR FrictionContactProblem.h PATH_SUFFIXES siconos/numerics)
find_path(SICONOS_CONFIG_INCLUDE_DIR SiconosConfig.h PATH_SUFFIXES siconos)
if(SICONOS_NUMERICS_LIBRARY AND SICONOS_NUMERICS_INCLUDE_DIR AND SICONOS_CONFIG_INCLUDE_DIR)
  message(STATUS "Siconos numerics: ${SICONOS_NUMERICS_LIBRARY} (delassus_peer_table is built)")
  add_library(delassus_siconos_peer STATIC siconos_peer.cpp)
  target_include_directories(delassus_siconos_peer SYSTEM PRIVATE
    ${SICONOS_NUMERICS_INCLUDE_DIR} ${SICONOS_CONFIG_INCLUDE_DIR})
  target_compile_definitions(delassus_siconos_peer PRIVATE restrict=__restrict)
  target_link_libraries(delassus_siconos_peer
    PUBLIC delassus_solvers ${SICONOS_NUMERICS_LIBRARY} PRIVATE delassus_warnings)
  # Run from the repository root: perf/peer_table.py (docs/benchmarks-peer.md).
  add_executable(delassus_peer_table peer_table.cpp)
  target_link_libraries(delassus_peer_table PRIVATE delassus_siconos_peer delassus_problems delassus_warnings)
  target_compile_definitions(delassus_peer_table PRIVATE DELASSUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(WARNING "Siconos numerics not found (library siconos_numerics, header "
                  "siconos/numerics/FrictionContactProblem.h): delassus_peer_table is not built; "
                  "install libsiconos-numerics-dev")
endif()
# --- siconos peer (end) ---
