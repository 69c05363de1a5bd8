find_package(Catch2 2.13 REQUIRED)
include(Catch)

file(GLOB DELASSUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(delassus_tests test_main.cpp ${DELASSUS_TEST_SOURCES})
target_link_libraries(delassus_tests PRIVATE delassus_problems Catch2::Catch2 delassus_warnings)
# Tests find ../shared/data relative to the source tree and the CLI next to themselves.
target_compile_definitions(delassus_tests PRIVATE
  DELASSUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DELASSUS_CLI="$<TARGET_FILE:delassus>")
add_dependencies(delassus_tests delassus)
# A test that finds no ../shared/data prints "SKIPPED:" (tests/shared_data.hpp); CTest then
# reports it as skipped rather than passed.
catch_discover_tests(delassus_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: ")
