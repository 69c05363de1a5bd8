// Catch2 runner that brings PETSc up once for every test and down at the end.
#define CATCH_CONFIG_RUNNER
#include <petscsys.h>
#include <catch2/catch.hpp>

int main(int argc, char* argv[]) {
  if (PetscInitializeNoArguments() != 0) return 1;
  const int failures = Catch::Session().run(argc, argv);
  PetscFinalize();
  return failures;
}
