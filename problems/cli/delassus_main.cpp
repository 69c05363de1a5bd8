// The `delassus` program: a PETSc application with subcommands.
//   delassus solve -problem FILE [-solution OUT.hdf5] [solver options]
//   delassus demo  [options]
//   delassus run   -scene NAME [options]   (the scenes of problems/scenes/register_scenes.cpp)
// Errors print one line "delassus: error: …" and exit with status 1; a solve that does not
// converge exits with status 2.

#include "problems/cli/blas_threads.hpp"
#include "problems/cli/commands.hpp"
#include "problems/cli/petsc_argument_check.hpp"
#include "problems/cli/startup_leak_scope.hpp"
#include "problems/scenes/scene_registry.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

// The top-level help, with the scenes of the registry.
std::string usage() {
  return "usage: delassus <command> [options]\n"
         "commands:\n"
         "  solve -problem FILE [-solution OUT.hdf5] [-cs_type TYPE -cs_tol TOL ...]\n"
         "        solve an fclib contact problem and print a summary line\n"
         "  demo  [-demo_discs N ...] [-cs_... options]\n"
         "        generate a 2D disc packing under load and compare solver strategies\n"
         "  run   -scene NAME [-steps N -dt h ...] [-NAME_... options] [-output RUN.h5 ...]\n"
         "        run a scene of NSCD dynamics and print what it measured; the scenes:\n" +
         delassus::scene_catalogue("          ") +
         "Every command takes PETSc options (-options_file FILE, -help, -log_view).\n";
}

// A misspelt option (-cs_tolerance for -cs_tol) is never read, so it would go unnoticed; PETSc
// knows which options nobody queried. Said at the end, not refused at the start: some options
// are read only when their object is created (a SNES's at the first solve), so an early check
// would refuse valid ones.
void warn_of_unused_options() {
  PetscInt count = 0;
  char** names = nullptr;
  char** values = nullptr;
  if (PetscOptionsLeftGet(nullptr, &count, &names, &values) != 0) return;
  std::fflush(stdout);  // after what the command printed
  for (PetscInt k = 0; k < count; ++k)
    std::fprintf(stderr,
                 "delassus: warning: option -%s%s%s was given but never used (misspelt? "
                 "-help lists the options)\n",
                 names[k], values[k] ? " " : "", values[k] ? values[k] : "");
  PetscOptionsLeftRestore(nullptr, &count, &names, &values);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') {
    std::fputs(usage().c_str(), argc < 2 ? stderr : stdout);
    return argc < 2 || (std::strcmp(argv[1], "-help") != 0 && std::strcmp(argv[1], "-h") != 0);
  }
  const std::string command = argv[1];
  // PETSc sees the arguments after the command name.
  int petsc_argc = argc - 1;
  char** petsc_argv = argv + 1;
  try {
    delassus::check_petsc_arguments(argc - 2, argv + 2);
  } catch (const delassus::Error& error) {
    std::fprintf(stderr, "delassus: error: %s\n", error.what());
    return 1;
  }
  delassus::use_one_blas_thread_unless_asked();
  {
    const delassus::ThirdPartyStartupScope startup;
    static const std::string help = usage();  // PETSc may keep the pointer
    if (PetscInitialize(&petsc_argc, &petsc_argv, nullptr, help.c_str()) != 0) return 1;
  }
  // Errors come back to us as codes; we print one line instead of PETSc's traceback.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  int status = 1;
  try {
    if (command == "solve")
      status = delassus::run_solve_command();
    else if (command == "demo")
      status = delassus::run_demo_command();
    else if (command == "run")
      status = delassus::run_run_command();
    else
      throw delassus::Error("unknown command '" + command + "'; known: solve, demo, run");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "delassus: error: %s\n", error.what());
    status = 1;
  }
  // After an error the one line naming it is the whole answer: options it left unread are not news.
  if (status != 1) warn_of_unused_options();
  PetscPopErrorHandler();
  PetscFinalize();
  return status;
}
