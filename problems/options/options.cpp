#include "problems/options/options.hpp"

#include "solvers/error.hpp"

#include <petscsys.h>

#include <sstream>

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

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

bool help_requested() {
  PetscBool help = PETSC_FALSE, short_help = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, "-help", &help));
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, "-h", &short_help));
  return help || short_help;
}

}  // namespace delassus
