// The program runs BLAS on one thread unless the environment asks otherwise
// (problems/cli/blas_threads.hpp): OpenBLAS's own threads made a MUMPS solve 8x slower beside other
// jobs.

#include "problems/cli/blas_threads.hpp"

#include <dlfcn.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

TEST_CASE("BLAS runs on one thread unless OPENBLAS_NUM_THREADS or OMP_NUM_THREADS is set",
          "[blas]") {
  using GetThreads = int (*)();
  void* get = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  if (get == nullptr) {
    WARN("the BLAS loaded here is not OpenBLAS: nothing to set");
    CHECK_FALSE(delassus::use_one_blas_thread_unless_asked());
    return;
  }
  const char* saved_openblas = std::getenv("OPENBLAS_NUM_THREADS");
  const char* saved_omp = std::getenv("OMP_NUM_THREADS");
  const std::string openblas = saved_openblas ? saved_openblas : "";
  const std::string omp = saved_omp ? saved_omp : "";
  unsetenv("OPENBLAS_NUM_THREADS");
  unsetenv("OMP_NUM_THREADS");
  CHECK(delassus::use_one_blas_thread_unless_asked());
  CHECK(reinterpret_cast<GetThreads>(get)() == 1);
  setenv("OPENBLAS_NUM_THREADS", "2", 1);
  CHECK_FALSE(delassus::use_one_blas_thread_unless_asked());
  unsetenv("OPENBLAS_NUM_THREADS");
  setenv("OMP_NUM_THREADS", "2", 1);
  CHECK_FALSE(delassus::use_one_blas_thread_unless_asked());
  unsetenv("OMP_NUM_THREADS");
  if (saved_openblas) setenv("OPENBLAS_NUM_THREADS", openblas.c_str(), 1);
  if (saved_omp) setenv("OMP_NUM_THREADS", omp.c_str(), 1);
}
