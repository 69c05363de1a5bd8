#include "solvers/error.hpp"

namespace delassus {

void throw_petsc_error(PetscErrorCode code, const char* expression) {
  const char* generic = nullptr;
  char* specific = nullptr;
  PetscErrorMessage(code, &generic, &specific);
  std::string message = "PETSc error in " + std::string(expression) + ": ";
  message += (specific != nullptr && specific[0] != '\0') ? specific : (generic ? generic : "?");
  throw Error(message);
}

}  // namespace delassus
