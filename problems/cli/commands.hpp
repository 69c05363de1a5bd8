#pragma once
// The subcommands of the `delassus` program. Each reads its options from the PETSc options
// database (so -options_file and -help work as in any PETSc program) and returns the exit code.

namespace delassus {

// delassus solve -problem FILE [-solution OUT.hdf5] [-cs_… solver options]
int run_solve_command();

// delassus demo [-demo_… packing options] [-cs_… solver options]: the main job until the wear
// case exists — a generated 2D disc packing solved by several strategies, compared.
int run_demo_command();

// delassus run -scene drop|incline|column|chain [-steps N] [-dt h] [-theta θ] [scene options]
// [-cs_… solver options]: a validation scene of NSCD dynamics, measured vs analytic.
int run_run_command();

}  // namespace delassus
