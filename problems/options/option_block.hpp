#pragma once
// Readers of one option inside a PetscOptionsBegin/End block (so that -help lists it), shared
// by the commands' option blocks. PetscOptionsReal/Int expand to calls on
// `PetscOptionsObject`, the block's state, so they take it under that name.

#include <petscsys.h>

#include <cstdio>
#include <string>

namespace delassus {

inline PetscErrorCode real_option(PetscOptionItems* PetscOptionsObject, const char* name,
                                  const char* help, double* value) {
  PetscFunctionBeginUser;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsReal(name, help, "run", *value, value, &set));
  PetscFunctionReturn(0);
}

inline PetscErrorCode int_option(PetscOptionItems* PetscOptionsObject, const char* name,
                                 const char* help, int* value) {
  PetscFunctionBeginUser;
  PetscInt read = *value;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsInt(name, help, "run", read, &read, &set));
  *value = static_cast<int>(read);
  PetscFunctionReturn(0);
}

inline PetscErrorCode bool_option(PetscOptionItems* PetscOptionsObject, const char* name,
                                  const char* help, bool* value) {
  PetscFunctionBeginUser;
  PetscBool read = *value ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool(name, help, "run", read, &read, nullptr));
  *value = read == PETSC_TRUE;
  PetscFunctionReturn(0);
}

// A word-valued option (up to 63 characters); `value` keeps its default when the option is absent.
inline PetscErrorCode string_option(PetscOptionItems* PetscOptionsObject, const char* name,
                                    const char* help, std::string* value) {
  PetscFunctionBeginUser;
  char text[64];
  std::snprintf(text, sizeof text, "%s", value->c_str());
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsString(name, help, "run", text, text, sizeof text, &set));
  *value = text;
  PetscFunctionReturn(0);
}

}  // namespace delassus
