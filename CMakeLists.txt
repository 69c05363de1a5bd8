cmake_minimum_required(VERSION 3.25)
project(Delassus VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies, all from Debian 12 (see docs/dependencies.md for why each is here).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
# PETSc's pkg-config file lacks the MPI include path.
find_package(MPI REQUIRED COMPONENTS C)
# The Open MPI flavour of HDF5, the one PETSc itself links; never the serial one.
pkg_check_modules(HDF5_OPENMPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---- Reliability options (docs/reliability.md) ---------------------------------------------
# DELASSUS_SANITIZE: AddressSanitizer and UndefinedBehaviorSanitizer on every target, compile
# and link; any undefined behaviour aborts (no recovery), so ctest fails on it. Four checks are
# off: with GCC 12 each of use-after-scope, null, alignment and pointer-overflow made the Eigen
# 2x2 kernels of NSGS 8-10 times slower (63 s against 4.9 s wall for 30 packing steps, all four on
# against all four off), and the suite took 27 min; a null dereference still stops the run (ASan
# reports the SEGV). docs/reliability.md has the measurement.
# DELASSUS_FUZZ: the libFuzzer targets of tests/fuzz (clang only; they carry ASan and UBSan).
option(DELASSUS_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(DELASSUS_FUZZ "Build the libFuzzer targets of tests/fuzz (requires clang)" OFF)
if(DELASSUS_SANITIZE)
  set(DELASSUS_SANITIZER_FLAGS
      -fsanitize=address,undefined -fno-sanitize-address-use-after-scope
      -fno-sanitize=null,alignment,pointer-overflow -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  add_compile_options(${DELASSUS_SANITIZER_FLAGS})
  add_link_options(${DELASSUS_SANITIZER_FLAGS})
endif()
if(DELASSUS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DELASSUS_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()
if(DELASSUS_FUZZ)
  # Coverage instrumentation for every target, so libFuzzer sees the readers' branches; the
  # fuzzer targets themselves (tests/fuzz, linked to the libraries declared below, which CMake
  # resolves when it generates) add -fsanitize=fuzzer for libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_subdirectory(tests/fuzz)
endif()
# ---- end of the reliability options ----------------------------------------------------------

add_library(delassus_warnings INTERFACE)
target_compile_options(delassus_warnings INTERFACE -Wall -Wextra)

# laws/: per-contact interaction laws; Eigen only, nothing of PETSc or bodies.
file(GLOB DELASSUS_LAW_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/laws/*.cpp)
add_library(delassus_laws STATIC ${DELASSUS_LAW_SOURCES})
# Consumers include "laws/…", "solvers/…" from the source tree here and from
# P/include/delassus once installed (the install section below).
target_include_directories(delassus_laws PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/delassus>)
target_link_libraries(delassus_laws PUBLIC Eigen3::Eigen PRIVATE delassus_warnings)

# solvers/: the contact problem, the common error, the solver object; forms/ (the problem
# rewritten as an LCP, a box MCP, dense or block-row copies) and strategies/ (one per -cs_type).
file(GLOB_RECURSE DELASSUS_SOLVER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/solvers/*.cpp)
add_library(delassus_solvers STATIC ${DELASSUS_SOLVER_SOURCES})
target_link_libraries(delassus_solvers
  PUBLIC delassus_laws PkgConfig::PETSC MPI::MPI_C PRIVATE delassus_warnings)

# assembly/: bodies, contacts, the explicit Delassus matrix and the time stepper.
file(GLOB DELASSUS_ASSEMBLY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assembly/*.cpp)
add_library(delassus_assembly STATIC ${DELASSUS_ASSEMBLY_SOURCES})
target_link_libraries(delassus_assembly PUBLIC delassus_solvers PRIVATE delassus_warnings)

# problems/files/: fclib and LCP files, HDF5 helpers, atomic writes; needs solvers/ only.
file(GLOB DELASSUS_FILE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/problems/files/*.cpp)
list(FILTER DELASSUS_FILE_SOURCES EXCLUDE REGEX ".*/hdf5_probe_main\\.cpp$")
add_library(delassus_files STATIC ${DELASSUS_FILE_SOURCES})
target_link_libraries(delassus_files
  PUBLIC delassus_solvers PkgConfig::HDF5_OPENMPI PRIVATE delassus_warnings)
# The child that reads a file with libhdf5 alone before we do (problems/files/hdf5_probe.hpp):
# its own small program, found by the path compiled into the library. It links libhdf5 only
# (PETSc's headers for solvers/error.hpp, not its libraries) and carries no sanitizer or fuzzer
# instrumentation: it runs once per file read, and an instrumented start-up cost the fuzzers
# 30 times their speed; its crashes are what the caller looks for.
add_executable(delassus_hdf5_probe problems/files/hdf5_probe_main.cpp problems/files/hdf5_probe.cpp)
set_property(TARGET delassus_hdf5_probe PROPERTY COMPILE_OPTIONS "")
set_property(TARGET delassus_hdf5_probe PROPERTY LINK_OPTIONS "")
target_include_directories(delassus_hdf5_probe PRIVATE ${PROJECT_SOURCE_DIR}
  $<TARGET_PROPERTY:PkgConfig::PETSC,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:MPI::MPI_C,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(delassus_hdf5_probe PRIVATE PkgConfig::HDF5_OPENMPI delassus_warnings)
target_compile_definitions(delassus_files PRIVATE
  DELASSUS_HDF5_PROBE_PROGRAM="$<TARGET_FILE:delassus_hdf5_probe>")
add_dependencies(delassus_files delassus_hdf5_probe)

# problems/: options/ (readers of the options database), scenes/, output/ (run files,
# checkpoints, dumps) and cli/ (the delassus commands); they wire the other folders together.
file(GLOB_RECURSE DELASSUS_PROBLEM_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/problems/options/*.cpp ${PROJECT_SOURCE_DIR}/problems/scenes/*.cpp
  ${PROJECT_SOURCE_DIR}/problems/output/*.cpp ${PROJECT_SOURCE_DIR}/problems/cli/*.cpp)
list(FILTER DELASSUS_PROBLEM_SOURCES EXCLUDE REGEX ".*/delassus_main\\.cpp$")
add_library(delassus_problems STATIC ${DELASSUS_PROBLEM_SOURCES})
target_link_libraries(delassus_problems PUBLIC delassus_assembly delassus_files PRIVATE delassus_warnings)
# The wear run draws its figures with tools/plot_wear.py (Debian's python3, matplotlib, h5py).
target_compile_definitions(delassus_problems PRIVATE DELASSUS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")

add_executable(delassus problems/cli/delassus_main.cpp)
target_link_libraries(delassus PRIVATE delassus_problems delassus_warnings)
set_target_properties(delassus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# ---- Installation: cmake --install build --prefix P ----------------------------------------
# P/lib: the five static libraries; P/include/delassus: their headers, in the folders the code
# includes them by ("solvers/contact_solver.hpp"); P/bin/delassus; P/libexec/delassus: the
# libhdf5 probe program; P/lib/cmake/Delassus: DelassusConfig.cmake, its version file and the
# exported targets Delassus::laws, solvers, assembly, files, problems. problems/examples/ are
# small projects built against such an installation (find_package(Delassus)), not here.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(DELASSUS_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Delassus)
set(DELASSUS_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/delassus)
set(DELASSUS_INSTALL_PROBE_DIR ${CMAKE_INSTALL_LIBEXECDIR}/delassus)
foreach(part laws solvers assembly files problems)
  set_target_properties(delassus_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
# -Wall -Wextra of our own sources: a private dependency of the static libraries, so it is
# exported too (as a link-only entry it adds nothing to a consumer's compile flags).
set_target_properties(delassus_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS delassus_laws delassus_solvers delassus_assembly delassus_files
                delassus_problems delassus_warnings
        EXPORT DelassusTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS delassus RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS delassus_hdf5_probe RUNTIME DESTINATION ${DELASSUS_INSTALL_PROBE_DIR})
# The wear scene's figure script and the run-file reader it imports; the installed delassus
# looks for them in ../share/delassus/tools beside its own folder (wear_registration.cpp).
install(FILES tools/plot_wear.py tools/wear_run_file.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/delassus/tools)
# The installed delassus finds the probe from its own folder (problems/files/hdf5_probe.cpp),
# by a path relative to the prefix, so whatever --prefix is given.
file(RELATIVE_PATH DELASSUS_PROBE_FROM_PROGRAM_DIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/delassus/delassus_hdf5_probe)
target_compile_definitions(delassus_files PRIVATE
  DELASSUS_PROBE_FROM_PROGRAM_DIR="${DELASSUS_PROBE_FROM_PROGRAM_DIR}")
foreach(folder laws solvers assembly problems/files problems/options problems/scenes
               problems/output)
  install(DIRECTORY ${folder}/ DESTINATION ${DELASSUS_INSTALL_INCLUDE_DIR}/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT DelassusTargets NAMESPACE Delassus:: DESTINATION ${DELASSUS_INSTALL_CMAKE_DIR})
# The probe's path for programs built against the installation. A static library cannot know
# where it was installed (its path to the probe is compiled in when it is built, and
# `--prefix P` is chosen later), so this source, written when the package is installed, with
# P as given to `cmake --install`, is compiled into every program that links Delassus::files
# (DelassusConfig.cmake adds it) and names P's probe; problems/files/hdf5_probe.cpp looks there
# after DELASSUS_HDF5_PROBE and before the build tree's probe.
string(CONFIGURE [[
  set(location "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/@DELASSUS_INSTALL_CMAKE_DIR@/hdf5_probe_location.cpp")
  message(STATUS "Installing: ${location}")
  file(WRITE "${location}"
    "// Written by cmake --install: this installation's libhdf5 probe program\n"
    "// (problems/files/hdf5_probe.cpp). Weak, so that several targets of one project may\n"
    "// each compile it.\n"
    "extern \"C\" __attribute__((weak)) const char delassus_installed_hdf5_probe[] =\n"
    "    \"${CMAKE_INSTALL_PREFIX}/@DELASSUS_INSTALL_PROBE_DIR@/delassus_hdf5_probe\";\n")
]] DELASSUS_WRITE_PROBE_LOCATION @ONLY)
install(CODE "${DELASSUS_WRITE_PROBE_LOCATION}")
# The config finds again what the exported targets link: the same packages and versions as
# the dependencies at the top of this file.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/DelassusConfig.cmake @ONLY CONTENT [[
# Delassus @PROJECT_VERSION@: find_package(Delassus) gives Delassus::laws, Delassus::solvers,
# Delassus::assembly, Delassus::files and Delassus::problems (static libraries; each brings
# the ones it builds on, and PETSc, MPI, HDF5 (Open MPI) and Eigen).
include(CMakeFindDependencyMacro)
find_dependency(PkgConfig)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
find_dependency(MPI COMPONENTS C)
pkg_check_modules(HDF5_OPENMPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_dependency(Eigen3 3.4 NO_MODULE)
# Once per directory (a second find_package there must not add the probe's source again).
if(NOT TARGET Delassus::files)
  include(${CMAKE_CURRENT_LIST_DIR}/DelassusTargets.cmake)
  set_property(TARGET Delassus::files APPEND PROPERTY
    INTERFACE_SOURCES ${CMAKE_CURRENT_LIST_DIR}/hdf5_probe_location.cpp)
endif()
]])
write_basic_package_version_file(${PROJECT_BINARY_DIR}/DelassusConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/DelassusConfig.cmake
              ${PROJECT_BINARY_DIR}/DelassusConfigVersion.cmake
        DESTINATION ${DELASSUS_INSTALL_CMAKE_DIR})
# ---- end of the installation -----------------------------------------------------------------

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(perf)
