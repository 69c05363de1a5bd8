// delassus solve: load an fclib problem (-problem) or a Siconos LCP text file (-lcp), solve it
// with the strategy chosen by -cs_type, print one summary line, optionally write the solution;
// exit 0 only on convergence.

#include "problems/cli/commands.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/files/lcp_file.hpp"
#include "problems/files/lcp_solution_file.hpp"
#include "problems/options/options.hpp"
#include "solvers/common_error.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <petscsys.h>

#include <cstdio>

namespace delassus {

namespace {

// Says why a solve did not converge on stderr; the exit status of an unconverged solve.
int report_no_convergence(const SolveSummary& summary, bool solution_requested) {
  std::fflush(stdout);  // the summary line first, also when both streams go to one pipe
  std::fprintf(stderr, "delassus: the solve did not converge (%s%s%s)%s\n",
               std::string(to_string(summary.reason)).c_str(), summary.message.empty() ? "" : ": ",
               summary.message.c_str(), solution_requested ? "; no solution file written" : "");
  return 2;
}

// -lcp FILE: the same line with unknowns=n in place of contacts=… dim=…; -solution writes
// /solution/z and /solution/w.
int solve_lcp_file(ContactSolver& solver, const std::string& lcp_path,
                   const std::optional<std::string>& solution_path) {
  LcpProblem problem = read_lcp_file(lcp_path);
  OwnedVec unknowns = create_lcp_vector(problem);
  const SolveSummary summary = solver.solve_lcp(problem, unknowns);
  MatInfo info;
  DELASSUS_PETSC(MatGetInfo(problem.matrix(), MAT_LOCAL, &info));
  std::printf("unknowns=%lld nnz=%lld %s\n", static_cast<long long>(problem.size()),
              static_cast<long long>(info.nz_used), summary.brief_report().c_str());
  if (!summary.converged()) return report_no_convergence(summary, solution_path.has_value());
  if (solution_path) {
    OwnedVec slack = create_lcp_vector(problem);
    DELASSUS_PETSC(MatMultAdd(problem.matrix(), unknowns, problem.constant(), slack));
    write_lcp_solution(*solution_path, vector_values(unknowns), vector_values(slack));
  }
  return 0;
}

// -score_solution: the common error of the r stored in the file, as the framework measures any
// solver's answer (e.g. to check a problem dumped by `delassus run -cs_dump_steps`).
int score_stored_solution(const ContactProblem& problem, const std::string& path) {
  const std::optional<FclibSolution> stored = read_fclib_solution(path);
  if (!stored) throw Error("option -score_solution: '" + path + "' has no /solution/r to score");
  OwnedVec impulse = vector_from_values(stored->impulse, problem.dimension());
  OwnedVec velocity = create_impulse_vector(problem);
  const ErrorBreakdown error = common_error(problem, impulse, velocity);
  std::printf("contacts=%lld dim=%d stored_solution error=%.4g\n",
              static_cast<long long>(problem.contacts()), problem.dimension(), error.error);
  return 0;
}

}  // namespace

int run_solve_command() {
  // The solver reads its options first, so that -help lists them even without a problem.
  ContactSolver solver;
  solver.set_from_options();
  const auto problem_path = string_option("-problem");
  const auto lcp_path = string_option("-lcp");
  const auto solution_path = string_option("-solution");
  if (help_requested()) {
    PetscPrintf(PETSC_COMM_WORLD,
                "delassus solve options:\n"
                "  -problem <FILE>: fclib HDF5 file of a local friction-contact problem\n"
                "  -lcp <FILE>: Siconos LCP text file (.dat) instead of -problem\n"
                "  -solution <OUT.hdf5>: write the problem and its solution (only if converged;\n"
                "                        with -lcp: /solution/z and /solution/w)\n"
                "  -score_solution: print the common error of the file's /solution/r, no solve\n");
    return 0;
  }
  if (problem_path && lcp_path)
    throw Error("options -problem and -lcp exclude each other: give one file to solve");
  if (lcp_path) return solve_lcp_file(solver, *lcp_path, solution_path);
  if (!problem_path)
    throw Error("option -problem is required: the fclib HDF5 file to solve (or -lcp FILE)");

  ContactProblem problem = read_fclib_problem(*problem_path);
  if (flag_option("-score_solution")) return score_stored_solution(problem, *problem_path);
  OwnedVec impulse = create_impulse_vector(problem);
  if (problem.has_initial_guess()) DELASSUS_PETSC(VecCopy(problem.initial_guess(), impulse));
  const SolveSummary summary = solver.solve(problem, impulse);

  std::printf("contacts=%lld dim=%d nnz=%lld %s\n", static_cast<long long>(problem.contacts()),
              problem.dimension(), static_cast<long long>(problem.stored_nonzeros()),
              summary.brief_report().c_str());
  if (!summary.converged()) return report_no_convergence(summary, solution_path.has_value());
  if (solution_path) {
    const FclibSolution solution = fclib_solution(problem, impulse);
    write_fclib_problem(*solution_path, problem, &solution);
  }
  return 0;
}

}  // namespace delassus
