#pragma once
// PETSc for the libFuzzer targets: brought up once per process (LLVMFuzzerInitialize), never
// finalised, since libFuzzer exits from inside its loop. Errors are returned, not printed (as
// the delassus program does), so an input that PETSc refuses costs no output; and PETSc's own
// signal handler is off, so a crash reaches AddressSanitizer with its stack.

#include <petscsys.h>

#include <cstdlib>

namespace delassus::fuzz {

inline void initialise_petsc_once() {
  static const bool initialised = [] {
    if (PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr) != 0 ||
        PetscInitializeNoArguments() != 0)
      std::abort();
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    return true;
  }();
  (void)initialised;
}

}  // namespace delassus::fuzz
