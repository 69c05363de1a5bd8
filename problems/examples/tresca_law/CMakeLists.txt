# Example 2, built against an installed Delassus:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=P   (P: the prefix given to cmake --install)
#   cmake --build build
cmake_minimum_required(VERSION 3.25)
project(TrescaLaw LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Delassus 0.1 REQUIRED)

add_executable(tresca_law tresca_law.cpp)
# The law needs Delassus::laws, the solve Delassus::solvers (which brings laws).
target_link_libraries(tresca_law PRIVATE Delassus::solvers)
target_compile_options(tresca_law PRIVATE -Wall -Wextra)
