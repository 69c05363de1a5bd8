#include "solvers/strategies/mcp_strategy.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>

namespace delassus {

McpSolveSetup::McpSolveSetup(BoxMcp& problem_mcp, bool scale, Vec driver, SolveContext& context)
    : scaled(scale ? make_scaled_mcp(problem_mcp) : nullptr),
      mcp(scale ? *scaled : problem_mcp),
      x(mcp.create_unknowns()),
      f(mcp.create_unknowns()),
      lower(mcp.create_unknowns()),
      upper(mcp.create_unknowns()),
      watch(mcp, context, driver) {
  mcp.unknowns_from_driver(driver, x);
  mcp.bounds(lower, upper);
  mcp.jacobian(x);
}

void McpSolveSetup::check_solve(PetscErrorCode code, const std::string& solver) const {
  if (watch.failure()) throw Error(solver + ": " + *watch.failure());
  DELASSUS_PETSC(code);
}

double McpSolveSetup::finish(Vec driver, PetscInt iterations) {
  mcp.driver_from_unknowns(x, driver);
  return watch.measure(x, iterations, true);
}

StrategyOutcome mcp_verdict(double error, const SolveContext& context, bool out_of_time,
                            const McpSolverStop& stop, const std::string& said) {
  StrategyOutcome outcome;
  if (error <= context.tolerance()) {
    outcome.reason = ConvergedReason::converged_error_tol;
    outcome.message = "framework error test met; " + said;
  } else if (out_of_time) {
    outcome.reason = ConvergedReason::diverged_max_time;
    outcome.message = "time budget spent; " + said;
  } else if (!std::isfinite(error) || stop.nan) {
    outcome.reason = ConvergedReason::diverged_nan;
    outcome.message = said;
  } else if (stop.claimed_success) {
    outcome.reason = ConvergedReason::diverged_false_success;
    outcome.message = said + ", but the framework error " + format_value(error) +
                      " is above the tolerance " + format_value(context.tolerance());
  } else if (stop.out_of_iterations) {
    outcome.reason = ConvergedReason::diverged_max_it;
    outcome.message = said;
  } else {
    outcome.reason = ConvergedReason::diverged_breakdown;
    outcome.message = said + ", framework error " + format_value(error);
  }
  return outcome;
}

PetscErrorCode McpStrategy::set_from_options(PetscOptionItems* PetscOptionsObject) {
  PetscFunctionBeginUser;
  char form[64];
  std::snprintf(form, sizeof form, "%s", form_.c_str());
  PetscBool flag = PETSC_FALSE;
  PetscCall(PetscOptionsString(option_name("form").c_str(), form_help_, manual_, form, form,
                               sizeof form, &flag));
  form_ = form;
  PetscBool scale = scale_ ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool(option_name("scale").c_str(),
                             "Solve in units where x and F are of order one (PETSc's VI "
                             "thresholds are absolute)",
                             manual_, scale, &scale, &flag));
  scale_ = scale;
  PetscFunctionReturn(0);
}

void McpStrategy::check_options() const {
  if (form_ != "lcp" && form_ != "box")
    throw Error("option " + option_name("form") + ": value '" + form_ +
                "' is not allowed; must be lcp or box");
}

StrategyOutcome McpStrategy::solve(const ContactProblem& problem, Vec impulse,
                                   SolveContext& context) {
  const auto mcp = make_contact_mcp(
      problem, form_ == "box" ? ContactMcpForm::box : ContactMcpForm::lcp, option_name("form"));
  return run(*mcp, impulse, context);
}

StrategyOutcome McpStrategy::solve_lcp(const LcpProblem& problem, Vec unknowns,
                                       SolveContext& context) {
  const auto mcp = make_lcp_mcp(problem);
  return run(*mcp, unknowns, context);
}

}  // namespace delassus
