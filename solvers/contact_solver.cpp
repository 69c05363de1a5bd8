#include "solvers/contact_solver.hpp"

#include "solvers/error.hpp"
#include "solvers/strategy_registry.hpp"

#include <cmath>
#include <cstdio>

namespace delassus {

namespace {

// Logging events shown by -log_view.
struct LogEvents {
  PetscLogEvent solve = 0;
  PetscLogEvent check = 0;
  LogEvents() {
    PetscClassId class_id = 0;
    DELASSUS_PETSC(PetscClassIdRegister("Contact Solver", &class_id));
    DELASSUS_PETSC(PetscLogEventRegister("CSSolve", class_id, &solve));
    DELASSUS_PETSC(PetscLogEventRegister("CSCommonError", class_id, &check));
  }
};

const LogEvents& log_events() {
  static const LogEvents events;
  return events;
}

// Runs the option queries of `read` inside one PetscOptionsBegin/End block. A PetscCall in
// the block that fails (a bad value: -cs_tol abc) returns before PetscOptionsEnd, which is what
// frees the block's copies of its title and prefix (32 bytes leak per refused value); so the
// queries run in `read` and the block is closed whether or not they failed, and only then is
// their error passed on.
template <class Read>
PetscErrorCode read_options_block(const std::string& prefix, const char* title, Read&& read) {
  PetscFunctionBeginUser;
  PetscErrorCode read_error = 0;
  PetscOptionsBegin(PETSC_COMM_WORLD, prefix.empty() ? nullptr : prefix.c_str(), title,
                    "ContactSolver");
  read_error = read(PetscOptionsObject);
  if (read_error != 0) {
    PetscCall(PetscOptionsEnd_Private(PetscOptionsObject));
    break;  // out of the block's loop, already closed
  }
  PetscOptionsEnd();
  PetscCall(read_error);
  PetscFunctionReturn(0);
}

}  // namespace

ContactSolver::ContactSolver() : strategy_(create_strategy(type_)) {
  strategy_->set_options_prefix(prefix_ + "cs_");
}

void ContactSolver::set_options_prefix(const std::string& prefix) {
  prefix_ = prefix;
  strategy_->set_options_prefix(prefix_ + "cs_");
}

void ContactSolver::set_type(const std::string& type) {
  if (type == type_ && strategy_) return;
  strategy_ = create_strategy(type, "-" + prefix_ + "cs_type");
  strategy_->set_options_prefix(prefix_ + "cs_");
  type_ = type;
}

void ContactSolver::set_strategy(std::unique_ptr<SolverStrategy> strategy) {
  if (!strategy) throw Error("ContactSolver::set_strategy: no strategy given");
  strategy_ = std::move(strategy);
  strategy_->set_options_prefix(prefix_ + "cs_");
  type_ = std::string(strategy_->type());
}

void ContactSolver::set_tolerance(double tolerance) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw Error("option -" + prefix_ + "cs_tol: value " + format_value(tolerance) +
                " is not allowed; must be a finite number > 0");
  tolerance_ = tolerance;
}

void ContactSolver::set_max_iterations(int max_iterations) {
  if (max_iterations < 1)
    throw Error("option -" + prefix_ + "cs_max_it: value " + std::to_string(max_iterations) +
                " is not allowed; must be an integer >= 1");
  max_iterations_ = max_iterations;
}

void ContactSolver::set_max_time(double seconds) {
  if (!(seconds > 0.0))
    throw Error("option -" + prefix_ + "cs_max_time: value " + format_value(seconds) +
                " is not allowed; must be > 0 (seconds)");
  max_seconds_ = seconds;
}

PetscErrorCode ContactSolver::read_options(bool* list_all_strategies) {
  PetscFunctionBeginUser;
  char type_name[256];
  std::snprintf(type_name, sizeof type_name, "%s", type_.c_str());
  PetscBool type_set = PETSC_FALSE, flag = PETSC_FALSE;
  PetscReal tolerance = tolerance_;
  PetscInt max_iterations = max_iterations_;
  PetscReal max_seconds = max_seconds_;
  PetscBool monitor = monitor_ ? PETSC_TRUE : PETSC_FALSE;
  PetscBool reason = converged_reason_ ? PETSC_TRUE : PETSC_FALSE;
  PetscBool view = view_after_solve_ ? PETSC_TRUE : PETSC_FALSE;
  PetscBool nonzero = initial_guess_nonzero_ ? PETSC_TRUE : PETSC_FALSE;
  char fallback_name[256] = "";
  std::snprintf(fallback_name, sizeof fallback_name, "%s", fallback_type_.c_str());
  PetscBool fallback_set = PETSC_FALSE;

  std::string types_list;
  for (const auto& registration : registered_strategies())
    types_list += std::string(types_list.empty() ? "" : ", ") + registration.type;
  const std::string type_help = "Contact solver strategy (one of: " + types_list + ")";

  const auto read = [&](PetscOptionItems* PetscOptionsObject) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PetscOptionsString("-cs_type", type_help.c_str(), "ContactSolver::set_type",
                                 type_name, type_name, sizeof type_name, &type_set));
    PetscCall(PetscOptionsReal("-cs_tol", "Tolerance on the common error", "ContactSolver",
                               tolerance, &tolerance, &flag));
    PetscCall(PetscOptionsInt("-cs_max_it", "Maximum number of iterations", "ContactSolver",
                              max_iterations, &max_iterations, &flag));
    PetscCall(PetscOptionsReal("-cs_max_time", "Wall-clock budget of one solve, seconds",
                               "ContactSolver", max_seconds, &max_seconds, &flag));
    PetscCall(PetscOptionsBool("-cs_monitor", "Print the common error at each check",
                               "ContactSolver", monitor, &monitor, &flag));
    PetscCall(PetscOptionsBool("-cs_converged_reason", "Print why the solve stopped",
                               "ContactSolver", reason, &reason, &flag));
    PetscCall(PetscOptionsBool("-cs_view", "View the solver after each solve", "ContactSolver",
                               view, &view, &flag));
    PetscCall(PetscOptionsBool("-cs_initial_guess_nonzero",
                               "Start from the given impulse (warm start) instead of zero",
                               "ContactSolver", nonzero, &nonzero, &flag));
    PetscCall(PetscOptionsString(
        "-cs_fallback",
        "Strategy that re-solves from the failed iterate of a failed solve (none: no fallback)",
        "ContactSolver", fallback_name, fallback_name, sizeof fallback_name, &fallback_set));
    *list_all_strategies = PetscOptionsObject->printhelp == PETSC_TRUE;
    PetscFunctionReturn(0);
  };
  PetscCall(read_options_block(prefix_, "Contact solver (cs) options", read));

  // Validated here, in C++, after the options block is closed.
  type_ = type_name;
  tolerance_ = tolerance;
  max_iterations_ = static_cast<int>(max_iterations);
  max_seconds_ = max_seconds;
  monitor_ = monitor;
  converged_reason_ = reason;
  view_after_solve_ = view;
  initial_guess_nonzero_ = nonzero;
  // "none" removes a fallback set by the program (set_fallback_type).
  if (fallback_set) fallback_type_ = std::string(fallback_name) == "none" ? "" : fallback_name;
  PetscFunctionReturn(0);
}

void ContactSolver::set_from_options() {
  const std::string previous_type = type_;
  bool list_all = false;
  DELASSUS_PETSC(read_options(&list_all));
  const std::string chosen = type_;
  type_ = previous_type;
  set_type(chosen);
  set_tolerance(tolerance_);
  set_max_iterations(max_iterations_);
  set_max_time(max_seconds_);

  // The strategy's own options; with -help every registered strategy's, so all are listed.
  auto read_strategy = [](SolverStrategy& strategy) -> PetscErrorCode {
    const std::string title =
        "Contact solver strategy " + std::string(strategy.type()) + " options";
    // No block prefix: the strategy's option names already carry it (SolverStrategy::
    // option_name: -<prefix>cs_<type>_…); a block prefix too would double it.
    return read_options_block("", title.c_str(), [&](PetscOptionItems* PetscOptionsObject) {
      return strategy.set_from_options(PetscOptionsObject);
    });
  };
  DELASSUS_PETSC(read_strategy(*strategy_));
  strategy_->check_options();
  fallback_.reset();
  if (!fallback_type_.empty()) {
    if (fallback_type_ == type_)
      throw Error("option -" + prefix_ + "cs_fallback: value '" + fallback_type_ +
                  "' is the strategy itself; name another strategy");
    fallback_ = create_strategy(fallback_type_, "-" + prefix_ + "cs_fallback");
    fallback_->set_options_prefix(prefix_ + "cs_");
    DELASSUS_PETSC(read_strategy(*fallback_));
    fallback_->check_options();
  }
  if (list_all) {
    strategy_->list_nested_options();
    for (const auto& registration : registered_strategies()) {
      if (type_ == registration.type) continue;
      auto other = registration.create();
      other->set_options_prefix(prefix_ + "cs_");
      DELASSUS_PETSC(read_strategy(*other));
      other->list_nested_options();
    }
  }
}

SolveSummary ContactSolver::solve(const ContactProblem& problem, Vec impulse) {
  PetscInt length = 0;
  DELASSUS_PETSC(VecGetSize(impulse, &length));
  if (length != problem.size())
    throw Error("impulse vector has length " + std::to_string(length) + "; the problem has " +
                std::to_string(problem.size()) + " unknowns");
  if (problem.matrix_free()) {
    const auto refuse = [&](const SolverStrategy& strategy, const char* option) {
      if (strategy.reads_delassus_entries())
        throw Error("option -" + prefix_ + option + ": strategy " + std::string(strategy.type()) +
                    " reads W's entries, and this problem's W is matrix-free "
                    "(-delassus_matrix_free): use nsgs with -" +
                    prefix_ + "cs_nsgs_storage velocity, or eg, or assemble W");
    };
    refuse(*strategy_, "cs_type");
    if (fallback_) refuse(*fallback_, "cs_fallback");
  }
  OwnedVec velocity = create_impulse_vector(problem);
  const auto error_of = [&](Vec r) {
    const ErrorBreakdown error = common_error(problem, r, velocity);
    return FinalError{error.error, error.finite};
  };
  return run_with_fallback(impulse, error_of, [&](SolverStrategy& strategy, SolveContext& context) {
    return strategy.solve(problem, impulse, context);
  });
}

SolveSummary ContactSolver::solve_lcp(const LcpProblem& problem, Vec unknowns) {
  if (!strategy_->solves_lcp()) {
    std::string able;
    for (const auto& registration : registered_strategies())
      if (registration.create()->solves_lcp())
        able += (able.empty() ? "" : ", ") + std::string(registration.type);
    throw Error("option -" + prefix_ + "cs_type: strategy " + type_ +
                " cannot solve an LCP; strategies that can: " + (able.empty() ? "none" : able));
  }
  if (fallback_ && !fallback_->solves_lcp())
    throw Error("option -" + prefix_ + "cs_fallback: strategy " + fallback_type_ +
                " cannot solve an LCP");
  PetscInt length = 0;
  DELASSUS_PETSC(VecGetSize(unknowns, &length));
  if (length != problem.size())
    throw Error("LCP unknown vector has length " + std::to_string(length) + "; the LCP has " +
                std::to_string(problem.size()));
  OwnedVec slack = create_lcp_vector(problem);
  const auto error_of = [&](Vec z) {
    const LcpErrorBreakdown error = lcp_error(problem, z, slack);
    return FinalError{error.error, error.finite};
  };
  return run_with_fallback(unknowns, error_of,
                           [&](SolverStrategy& strategy, SolveContext& context) {
                             return strategy.solve_lcp(problem, unknowns, context);
                           });
}

SolveSummary ContactSolver::run_with_fallback(Vec iterate,
                                              const std::function<FinalError(Vec)>& error_of,
                                              const Attempt& attempt) {
  SolveSummary first = run(iterate, error_of, *strategy_, attempt, !initial_guess_nonzero_);
  if (first.converged() || !fallback_) return first;
  if (first.reason == ConvergedReason::diverged_nan) DELASSUS_PETSC(VecSet(iterate, 0.0));
  SolveSummary second = run(iterate, error_of, *fallback_, attempt, false);
  second.attempts = {
      first.brief_report() + " (" + first.message + ")",
      second.brief_report() + (second.message.empty() ? "" : " (" + second.message + ")")};
  second.message = "first attempt " + first.strategy + " " + std::string(to_string(first.reason)) +
                   " at error " + format_value(first.error) + ", then fallback " + second.strategy +
                   " from its iterate" + (second.message.empty() ? "" : ": " + second.message);
  second.strategy = first.strategy + "->" + second.strategy;
  second.seconds += first.seconds;
  return second;
}

SolveSummary ContactSolver::run(Vec iterate, const std::function<FinalError(Vec)>& error_of,
                                SolverStrategy& strategy, const Attempt& attempt, bool zero_start) {
  if (zero_start) DELASSUS_PETSC(VecSet(iterate, 0.0));
  DELASSUS_PETSC(PetscLogEventBegin(log_events().solve, 0, 0, 0, 0));
  std::function<void(int, double)> monitor;
  if (monitor_ || monitor_callback_)
    monitor = [this](int iteration, double error) {
      if (monitor_) PetscPrintf(PETSC_COMM_WORLD, "%6d CS error %.6e\n", iteration, error);
      if (monitor_callback_) monitor_callback_(iteration, error);
    };
  SolveContext context([&](Vec x) { return error_of(x).error; }, tolerance_, max_iterations_,
                       max_seconds_, monitor);
  const StrategyOutcome outcome = attempt(strategy, context);

  SolveSummary summary;
  summary.strategy = std::string(strategy.type());
  summary.tolerance = tolerance_;
  summary.iterations = outcome.iterations;
  summary.message = outcome.message;
  DELASSUS_PETSC(PetscLogEventBegin(log_events().check, 0, 0, 0, 0));
  const FinalError final_error = error_of(iterate);
  DELASSUS_PETSC(PetscLogEventEnd(log_events().check, 0, 0, 0, 0));
  summary.seconds = context.seconds();
  summary.error = final_error.error;
  summary.history = context.history();

  // The framework's verdict: only its own error decides.
  if (!final_error.finite) {
    summary.reason = ConvergedReason::diverged_nan;
    if (summary.message.empty()) summary.message = "the iterate holds NaN or Inf";
  } else if (summary.error <= tolerance_) {
    summary.reason = ConvergedReason::converged_error_tol;
  } else if (is_converged(outcome.reason)) {
    summary.reason = ConvergedReason::diverged_false_success;
    summary.message = "strategy " + summary.strategy + " reported convergence but the error " +
                      format_value(summary.error) + " is above the tolerance " +
                      format_value(tolerance_);
  } else {
    summary.reason = outcome.reason;
  }
  DELASSUS_PETSC(PetscLogEventEnd(log_events().solve, 0, 0, 0, 0));

  if (converged_reason_) {
    PetscPrintf(PETSC_COMM_WORLD, "Contact solve (%s) %s %s iterations %d error %.6e%s%s\n",
                summary.strategy.c_str(),
                summary.converged() ? "converged due to" : "did not converge due to",
                std::string(to_string(summary.reason)).c_str(), summary.iterations, summary.error,
                summary.message.empty() ? "" : ": ", summary.message.c_str());
  }
  if (view_after_solve_) view(PETSC_VIEWER_STDOUT_WORLD);
  return summary;
}

void ContactSolver::view(PetscViewer viewer) const {
  if (prefix_.empty())
    PetscViewerASCIIPrintf(viewer, "ContactSolver Object: type %s\n", type_.c_str());
  else
    PetscViewerASCIIPrintf(viewer, "ContactSolver Object: (%s) type %s\n", prefix_.c_str(),
                           type_.c_str());
  PetscViewerASCIIPushTab(viewer);
  PetscViewerASCIIPrintf(viewer, "tolerance on the common error %g, maximum iterations %d\n",
                         tolerance_, max_iterations_);
  if (max_seconds_ < no_time_budget)
    PetscViewerASCIIPrintf(viewer, "time budget %g s\n", max_seconds_);
  PetscViewerASCIIPrintf(viewer, "initial guess %s\n",
                         initial_guess_nonzero_ ? "nonzero (warm start)" : "zero");
  strategy_->view(viewer);
  PetscViewerASCIIPopTab(viewer);
}

}  // namespace delassus
