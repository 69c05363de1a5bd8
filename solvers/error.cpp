#include "solvers/error.hpp"

#include <sstream>

namespace delassus {

void throw_petsc_error(PetscErrorCode code, const char* expression) {
  const char* generic = nullptr;
  char* specific = nullptr;
  PetscErrorMessage(code, &generic, &specific);
  std::string message = "PETSc error in " + std::string(expression) + ": ";
  message += (specific != nullptr && specific[0] != '\0') ? specific : (generic ? generic : "?");
  throw Error(message);
}

std::string format_value(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace delassus
