// Catch2 runner that brings PETSc up once for every test and down at the end.
#define CATCH_CONFIG_RUNNER
#include <petscsys.h>
#include <catch2/catch.hpp>

#include "problems/cli/startup_leak_scope.hpp"

int main(int argc, char* argv[]) {
  {
    const delassus::ThirdPartyStartupScope startup;
    if (PetscInitializeNoArguments() != 0) return 1;
  }
  const int failures = Catch::Session().run(argc, argv);
  PetscFinalize();
  return failures;
}
