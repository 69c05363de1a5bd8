#pragma once
// The subcommands of the `delassus` program. Each reads its options from the PETSc options
// database (so -options_file and -help work as in any PETSc program) and returns the exit code.

namespace delassus {

// delassus solve -problem FILE [-solution OUT.hdf5] [-cs_… solver options]
int run_solve_command();

// delassus demo [-demo_… packing options] [-cs_… solver options]: a generated 2D disc packing
// solved by several strategies, compared.
int run_demo_command();

// delassus run -scene NAME [-steps N] [-dt h] [-theta θ] [-NAME_… scene options]
// [-cs_… solver options]: a scene of NSCD dynamics (problems/scenes/scene_registry.hpp).
int run_run_command();

}  // namespace delassus
