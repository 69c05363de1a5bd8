#include "problems/cli/blas_threads.hpp"

#include <dlfcn.h>

#include <cstdlib>

namespace delassus {

bool use_one_blas_thread_unless_asked() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr || std::getenv("OMP_NUM_THREADS") != nullptr)
    return false;
  using SetThreads = void (*)(int);
  void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (symbol == nullptr) return false;  // another BLAS, or OpenBLAS not loaded
  reinterpret_cast<SetThreads>(symbol)(1);
  return true;
}

}  // namespace delassus
