# Example 1, built against an installed Delassus:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=P   (P: the prefix given to cmake --install)
#   cmake --build build
cmake_minimum_required(VERSION 3.25)
project(SolveFclibFile LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Delassus 0.1 REQUIRED)

add_executable(solve_fclib_file solve_fclib_file.cpp)
# Delassus::files reads fclib files; it brings Delassus::solvers (ContactSolver) and laws.
target_link_libraries(solve_fclib_file PRIVATE Delassus::files)
target_compile_options(solve_fclib_file PRIVATE -Wall -Wextra)
