#pragma once
// A guard in front of PETSc's options parser. PETSc 3.18 substitutes ${NAME} in the file names
// it is given (-options_file, -options_file_yaml, the viewer of -log_view, …) with
// PetscStrreplace, which writes through a null pointer when a "${" has no "}" after it: the
// program dies of SIGSEGV instead of saying what is wrong. We refuse such text before PETSc sees
// it.

#include <string>
#include <vector>

namespace delassus {

// Throws Error naming `origin` and `token` when `token` holds a "${" with no "}" after it.
void refuse_unclosed_substitution(const std::string& token, const std::string& origin);

// Throws Error naming `origin` at the first of `tokens` (one source's options, in order) that
// PETSc 3.18 cannot read without crashing: a "${" with no "}" after it, or -prefix_push as the
// last token (PetscOptionsInsertString then passes a null prefix to PetscOptionsPrefixPush,
// which dereferences it once a prefix was pushed before: SIGSEGV from PETSC_OPTIONS or an
// options file).
void refuse_crashing_tokens(const std::vector<std::string>& tokens, const std::string& origin);

// Checks every argument PETSc will read: `arguments` (argv without the program name), the
// PETSC_OPTIONS environment variable, the petscrc files PETSc reads by default, and, one file
// after another, the options files all of these name. Throws Error on the first bad token.
void check_petsc_arguments(int count, const char* const* arguments);

}  // namespace delassus
