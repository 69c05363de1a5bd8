#pragma once
// Small typed readers of the PETSc options database for commands (not for solver objects,
// which read theirs inside PetscOptionsBegin/End so that -help lists them).

#include <optional>
#include <string>
#include <vector>

namespace delassus {

// The value of a string option such as -problem, or std::nullopt when it is not given.
// Throws Error if it is given without a value.
std::optional<std::string> string_option(const char* name);

// True when the flag option `name` is given (PetscOptionsHasName).
bool flag_option(const char* name);

// The non-empty items of a comma-separated list ("nsgs,prox" -> {"nsgs", "prox"}).
std::vector<std::string> split_list(const std::string& text);

// True when -help (or -h) is on the command line or in an options file.
bool help_requested();

}  // namespace delassus
