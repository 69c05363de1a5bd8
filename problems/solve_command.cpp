// delassus solve: load an fclib problem, solve it with the strategy chosen by -cs_type, print
// one summary line, optionally write the problem with its solution; exit 0 only on convergence.

#include "problems/commands.hpp"
#include "problems/options.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/fclib_file.hpp"
#include "solvers/vector_values.hpp"

#include <petscsys.h>

#include <cstdio>

namespace delassus {

namespace {}  // namespace

int run_solve_command() {
  // The solver reads its options first, so that -help lists them even without a problem.
  ContactSolver solver;
  solver.set_from_options();
  const auto problem_path = string_option("-problem");
  const auto solution_path = string_option("-solution");
  if (help_requested()) {
    PetscPrintf(PETSC_COMM_WORLD,
                "delassus solve options:\n"
                "  -problem <FILE>: fclib HDF5 file of a local friction-contact problem\n"
                "  -solution <OUT.hdf5>: write the problem and its solution (only if converged)\n");
    return 0;
  }
  if (!problem_path) throw Error("option -problem is required: the fclib HDF5 file to solve");

  ContactProblem problem = read_fclib_problem(*problem_path);
  OwnedVec impulse = create_impulse_vector(problem);
  if (problem.has_initial_guess()) DELASSUS_PETSC(VecCopy(problem.initial_guess(), impulse));
  const SolveSummary summary = solver.solve(problem, impulse);

  std::printf("contacts=%lld dim=%d nnz=%lld %s\n", static_cast<long long>(problem.contacts()),
              problem.dimension(), static_cast<long long>(problem.stored_nonzeros()),
              summary.brief_report().c_str());
  if (!summary.converged()) {
    std::fprintf(stderr, "delassus: the solve did not converge (%s%s%s)%s\n",
                 std::string(to_string(summary.reason)).c_str(),
                 summary.message.empty() ? "" : ": ", summary.message.c_str(),
                 solution_path ? "; no solution file written" : "");
    return 2;
  }
  if (solution_path) {
    OwnedVec velocity = create_impulse_vector(problem);
    DELASSUS_PETSC(MatMultAdd(problem.delassus(), impulse, problem.free_velocity(), velocity));
    const FclibSolution solution{vector_values(impulse), vector_values(velocity)};
    write_fclib_problem(*solution_path, problem, &solution);
  }
  return 0;
}

}  // namespace delassus
