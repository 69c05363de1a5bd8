#pragma once
// The contact solver object, PETSc style (KSP/SNES): create, set the type and options
// (-cs_type, -cs_tol, -cs_max_it, -cs_monitor, -cs_converged_reason, -cs_view,
// -cs_initial_guess_nonzero, and the strategy's own -cs_<type>_… options), solve, view.
//
// A solve is reported converged only when the common error (solvers/common_error.hpp), computed
// here after the strategy has stopped, is ≤ the tolerance — whatever the strategy claimed.

#include "solvers/solver_strategy.hpp"

#include <functional>
#include <memory>
#include <string>

namespace delassus {

class ContactSolver {
 public:
  ContactSolver();

  // Prepended to every option name, as PETSc's *SetOptionsPrefix: "fb_" gives -fb_cs_tol.
  void set_options_prefix(const std::string& prefix);
  const std::string& options_prefix() const { return prefix_; }

  void set_type(const std::string& type);
  // A strategy that is not registered (a user's own, or a test's), as PETSc's shell types.
  void set_strategy(std::unique_ptr<SolverStrategy> strategy);
  const std::string& type() const { return type_; }
  void set_tolerance(double tolerance);
  void set_max_iterations(int max_iterations);
  // Wall-clock budget of one solve in seconds (default: none).
  void set_max_time(double seconds);
  // The default of -cs_fallback (empty: none); takes effect at set_from_options.
  void set_fallback_type(const std::string& type) { fallback_type_ = type; }
  void set_initial_guess_nonzero(bool nonzero) { initial_guess_nonzero_ = nonzero; }
  void set_monitor(bool monitor) { monitor_ = monitor; }
  // Called with (iteration, error) at every measurement of the framework's error during a solve
  // (where -cs_monitor prints; both may be on), e.g. to record an error history against time
  // (perf/benchmark.cpp). An empty function removes it.
  void set_monitor_callback(std::function<void(int iteration, double error)> callback) {
    monitor_callback_ = std::move(callback);
  }
  double tolerance() const { return tolerance_; }
  int max_iterations() const { return max_iterations_; }
  double max_time() const { return max_seconds_; }

  // Reads the options database; with -help, lists the options of every registered strategy.
  // Throws Error naming the option, the value and what is allowed.
  void set_from_options();

  // Solves `problem`. `impulse` (length m): the start value if the initial guess is nonzero
  // (else zeroed first); on return the last iterate, a solution only if summary.usable().
  SolveSummary solve(const ContactProblem& problem, Vec impulse);

  // Solves LCP(M, q) with a strategy that can (SolverStrategy::solves_lcp; Error otherwise).
  // `unknowns` (z) as `impulse` above; the verdict is the LCP error (solvers/lcp_problem.hpp).
  SolveSummary solve_lcp(const LcpProblem& problem, Vec unknowns);

  void view(PetscViewer viewer) const;
  SolverStrategy& strategy() { return *strategy_; }

 private:
  PetscErrorCode read_options(bool* list_all_strategies);
  // The part of every solve that does not depend on the kind of problem: budgets, monitor,
  // logging, and the verdict on the framework's error of the final iterate.
  struct FinalError {
    double error;
    bool finite;
  };
  using Attempt = std::function<StrategyOutcome(SolverStrategy&, SolveContext&)>;
  SolveSummary run(Vec iterate, const std::function<FinalError(Vec)>& error_of,
                   SolverStrategy& strategy, const Attempt& attempt, bool zero_start);
  // The first attempt, then (if it failed and -cs_fallback names a strategy) the fallback
  // from the failed iterate (from zero if that holds NaN/Inf), both reported.
  SolveSummary run_with_fallback(Vec iterate, const std::function<FinalError(Vec)>& error_of,
                                 const Attempt& attempt);

  std::string prefix_;
  std::string type_ = "nsgs";
  double tolerance_ = 1e-8;
  int max_iterations_ = 10000;
  double max_seconds_ = no_time_budget;
  bool monitor_ = false;
  std::function<void(int, double)> monitor_callback_;
  bool converged_reason_ = false;
  bool view_after_solve_ = false;
  bool initial_guess_nonzero_ = false;
  std::string fallback_type_;
  std::unique_ptr<SolverStrategy> strategy_;
  std::unique_ptr<SolverStrategy> fallback_;  // -cs_fallback, or none
};

}  // namespace delassus
