find_package(Catch2 2.13 REQUIRED)
include(Catch)

file(GLOB DELASSUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The Siconos peer's test (perf/siconos_peer.hpp) only where perf/ builds the peer: the same
# finds as perf/CMakeLists.txt (cached, so both agree); delassus_siconos_peer is defined there.
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
find_path(SICONOS_NUMERICS_INCLUDE_DIR FrictionContactProblem.h PATH_SUFFIXES siconos/numerics)
find_path(SICONOS_CONFIG_INCLUDE_DIR SiconosConfig.h PATH_SUFFIXES siconos)
if(SICONOS_NUMERICS_LIBRARY AND SICONOS_NUMERICS_INCLUDE_DIR AND SICONOS_CONFIG_INCLUDE_DIR)
  set(DELASSUS_TEST_SICONOS_PEER ON)
else()
  list(FILTER DELASSUS_TEST_SOURCES EXCLUDE REGEX ".*/test_siconos_peer\\.cpp$")
endif()
add_executable(delassus_tests test_main.cpp ${DELASSUS_TEST_SOURCES})
if(DELASSUS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 with -fsanitize reports -Wmaybe-uninitialized inside libstdc++'s <regex>, which
  # Catch2's main instantiates (std_function.h, regex_automaton.h): not our code.
  set_source_files_properties(test_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(delassus_tests PRIVATE delassus_problems Catch2::Catch2 delassus_warnings)
if(DELASSUS_TEST_SICONOS_PEER)
  target_link_libraries(delassus_tests PRIVATE delassus_siconos_peer)
endif()
# Tests find ../shared/data relative to the source tree and the CLI next to themselves.
target_compile_definitions(delassus_tests PRIVATE
  DELASSUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DELASSUS_CLI="$<TARGET_FILE:delassus>")
add_dependencies(delassus_tests delassus)
# A test that finds no ../shared/data prints "SKIPPED:" (tests/shared_data.hpp); CTest then
# reports it as skipped rather than passed.
catch_discover_tests(delassus_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: ")
# The house rule of the code folders: no function longer than 80 lines (tools/function_lengths.py
# lists the longest; this test fails naming each one above the bound).
add_test(NAME "functions of laws, solvers, assembly and problems are at most 80 lines"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/function_lengths.py --max 80
                 laws solvers assembly problems
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
