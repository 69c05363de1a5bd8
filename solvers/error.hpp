#pragma once
// One exception type for everything the user can get wrong or the library cannot do.
// PETSc error codes are turned into it at the PETSc boundary (DELASSUS_PETSC), so the rest of
// the code reads as plain C++ and the command line prints one line and exits non-zero.

#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace delassus {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws Error with PETSc's own message for `code` and the expression that failed.
[[noreturn]] void throw_petsc_error(PetscErrorCode code, const char* expression);

// A number as a message shows it: the shortest text an ostream writes ("0.5", "1e-08").
std::string format_value(double value);

}  // namespace delassus

// Calls a PETSc function; a non-zero error code becomes a delassus::Error.
#define DELASSUS_PETSC(expression)                                      \
  do {                                                                  \
    const PetscErrorCode delassus_petsc_code_ = (expression);           \
    if (delassus_petsc_code_ != 0)                                      \
      ::delassus::throw_petsc_error(delassus_petsc_code_, #expression); \
  } while (false)
