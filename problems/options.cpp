#include "problems/options.hpp"

#include "solvers/error.hpp"

#include <petscsys.h>

namespace delassus {

std::optional<std::string> string_option(const char* name) {
  char value[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsGetString(nullptr, nullptr, name, value, sizeof value, &set));
  if (!set) return std::nullopt;
  if (value[0] == '\0') throw Error(std::string("option ") + name + " needs a value");
  return std::string(value);
}

bool flag_option(const char* name) {
  PetscBool set = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, name, &set));
  return set;
}

bool help_requested() {
  PetscBool help = PETSC_FALSE, short_help = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, "-help", &help));
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, "-h", &short_help));
  return help || short_help;
}

}  // namespace delassus
