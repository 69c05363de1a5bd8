#pragma once
// A solver strategy: one way of solving a ContactProblem (NSGS, Newton, SNES VI, …), driven by
// a ContactSolver that owns the tolerance, the iteration budget, monitoring and the final,
// independent check of the common error. A strategy is one file: the class and its
// registration record; solvers/strategies/register_strategies.cpp adds one line for it.

#include "solvers/common_error.hpp"
#include "solvers/contact_problem.hpp"
#include "solvers/lcp_problem.hpp"
#include "solvers/solve_summary.hpp"

#include <petscviewer.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

namespace delassus {

// The time budget of a solve that has none (ContactSolver's default, inner solves of prox):
// larger than any wall-clock time, and still finite so that it prints as a number.
inline constexpr double no_time_budget = 1e300;

// What the driver hands a strategy during a solve.
class SolveContext {
 public:
  // `error_measure` is the framework's error of an iterate: the common error for contact
  // problems, the LCP error for LCPs.
  SolveContext(std::function<double(Vec)> error_measure, double tolerance, int max_iterations,
               double max_seconds, std::function<void(int, double)> monitor);

  double tolerance() const { return tolerance_; }
  int max_iterations() const { return max_iterations_; }
  double seconds() const;
  // True once the time budget is spent; strategies poll it between iterations.
  bool out_of_time() const { return seconds() > max_seconds_; }

  // The framework's error of `iterate` after `iteration` iterations: recorded in the history
  // and passed to the monitor. Strategies stop on this number, never on their own measure alone.
  double measure_error(Vec iterate, int iteration);
  const std::vector<ErrorSample>& history() const { return history_; }

 private:
  std::function<double(Vec)> error_measure_;
  double tolerance_;
  int max_iterations_;
  double max_seconds_;
  std::function<void(int, double)> monitor_;
  std::chrono::steady_clock::time_point start_;
  std::vector<ErrorSample> history_;
};

// What a strategy claims when it stops; the driver checks the claim.
struct StrategyOutcome {
  ConvergedReason reason = ConvergedReason::diverged_breakdown;
  int iterations = 0;
  std::string message;
};

class SolverStrategy {
 public:
  virtual ~SolverStrategy() = default;
  virtual std::string_view type() const = 0;

  // Reads this strategy's options "-cs_<type>_…" inside the driver's PetscOptionsBegin/End
  // (so they show in -help). The parameter name is the one PETSc's option macros expect.
  virtual PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) = 0;
  // Throws Error naming the option, the value and the allowed range.
  virtual void check_options() const {}
  virtual void view(PetscViewer viewer) const = 0;
  // With -help: let the PETSc objects this strategy nests (KSP, SNES, Tao) print their options
  // too, although they are only created at solve time. Nothing to do by default.
  virtual void list_nested_options() const {}

  // Iterates from the start value in `impulse` (zero or a warm start) and leaves its last
  // iterate there. The options prefix is the driver's ("cs_" by default, as in -cs_nsgs_omega).
  virtual StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                                SolveContext& context) = 0;

  // Whether solve() reads W's entries (MatGetRow, MatDuplicate, …). A matrix-free W
  // (ContactProblem::matrix_free) offers only products and its diagonal; ContactSolver refuses
  // such a problem to a strategy that says true here, naming the strategy.
  virtual bool reads_delassus_entries() const { return true; }

  // Strategies that can take a linear complementarity problem (Lemke, VI, Tao, …) say so and
  // solve it from the start value in `unknowns` (z); the driver judges z by the LCP error.
  virtual bool solves_lcp() const { return false; }
  virtual StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns, SolveContext& context);

  void set_options_prefix(std::string prefix) { options_prefix_ = std::move(prefix); }
  const std::string& options_prefix() const { return options_prefix_; }
  // "-cs_nsgs_omega" for name "omega".
  std::string option_name(const char* name) const;

 private:
  std::string options_prefix_ = "cs_";
};

// The record a strategy file exports to be registered by name.
struct StrategyRegistration {
  const char* type;
  const char* description;
  std::unique_ptr<SolverStrategy> (*create)();
};

}  // namespace delassus
