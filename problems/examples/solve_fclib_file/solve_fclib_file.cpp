// Example 1: solve a contact problem from an fclib file with a strategy chosen at run time.
//
// What it shows: the C++ API behind `delassus solve`, in the order a program uses it.
//   1. PETSc is initialised with the command line, which becomes the options database;
//   2. the file named by -problem is read into a ContactProblem (u = W r + q, a law per contact);
//   3. a ContactSolver reads its options (-cs_type, -cs_tol, -cs_max_it, -cs_monitor, …) from
//      that database, PETSc style, so the strategy is chosen by the user, not by this program;
//   4. solve() returns a SolveSummary: why it stopped, whether the answer may be used, the
//      common error the framework measured (the same measure for every strategy);
//   5. the exit status says whether the solve converged (0) or not (2); an error is 1.
//
// Run it (docs/examples.md):
//   ./solve_fclib_file -problem FILE.hdf5 -cs_type nsgs -cs_tol 1e-8 -cs_max_it 100000
//   ./solve_fclib_file -problem FILE.hdf5 -cs_type nsn -cs_monitor
//   ./solve_fclib_file -help           (every strategy's options)

#include "problems/files/fclib_file.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <cstdio>
#include <exception>
#include <string>

namespace {

const char help[] =
    "Solves the fclib problem of -problem FILE with the strategy of -cs_type.\n"
    "  -problem <FILE>: fclib HDF5 file of a local friction-contact problem\n";

constexpr int kConverged = 0;
constexpr int kFailed = 1;
constexpr int kNotConverged = 2;

// The path given with -problem; throws delassus::Error naming the option when it is missing.
std::string problem_path() {
  char path[PETSC_MAX_PATH_LEN] = "";
  PetscBool given = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsGetString(nullptr, nullptr, "-problem", path, sizeof path, &given));
  if (!given) throw delassus::Error("option -problem is required: the fclib HDF5 file to solve");
  return path;
}

int solve_problem_file() {
  // The solver reads its options first, so that -help lists them even without a problem.
  delassus::ContactSolver solver;
  solver.set_from_options();
  PetscBool help_asked = PETSC_FALSE;
  DELASSUS_PETSC(PetscOptionsHasName(nullptr, nullptr, "-help", &help_asked));
  if (help_asked) return kConverged;

  // Throws delassus::Error naming the file and its defect (missing, not fclib, sizes, NaN, …).
  const delassus::ContactProblem problem = delassus::read_fclib_problem(problem_path());
  std::printf("%s: %lld contacts in %dD\n",
              problem.title.empty() ? "problem" : problem.title.c_str(),
              static_cast<long long>(problem.contacts()), problem.dimension());

  // The impulse r: zero here, the start value; on return the last iterate, which is a
  // solution only when the summary says it is usable.
  delassus::OwnedVec impulse = delassus::create_impulse_vector(problem);
  const delassus::SolveSummary summary = solver.solve(problem, impulse);
  std::printf("%s\n", summary.brief_report().c_str());
  if (!summary.usable()) {
    std::printf("not converged: %s\n", summary.message.c_str());
    return kNotConverged;
  }
  return kConverged;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, help) != 0) return kFailed;
  // PETSc's errors come back as codes, which DELASSUS_PETSC turns into delassus::Error: one
  // line of text instead of PETSc's traceback.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  int status = kFailed;
  try {
    status = solve_problem_file();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "solve_fclib_file: error: %s\n", error.what());
  }
  PetscPopErrorHandler();
  PetscFinalize();
  return status;
}
