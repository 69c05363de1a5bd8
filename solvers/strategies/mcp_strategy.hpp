#pragma once
// The common part of the strategies that hand the MCP forms of solvers/forms/box_mcp.hpp to a
// PETSc solver (vi: SNES VI, tao: Tao): the options -cs_<type>_form lcp|box (the form of 2D
// friction; frictionless problems always take the normal form, 3D friction is refused) and
// -cs_<type>_scale, the form of each problem, the set-up of one solve, the callbacks that
// evaluate F and J, and the verdict on why the PETSc solver stopped.

#include "solvers/forms/box_mcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <memory>
#include <string>

namespace delassus {

// One MCP solve: the form in the solver's units (make_scaled_mcp unless scaling is off), its
// unknowns x from the driver's start value, F's vector, the bounds, J(x₀) (some PETSc types use
// the matrix before they first call its routine), and the watch of the framework's error. The
// PETSc callbacks get a pointer to it.
struct McpSolveSetup {
  McpSolveSetup(BoxMcp& problem_mcp, bool scale, Vec driver, SolveContext& context);

  // After the PETSc solve returned `code`: what a callback threw, as an Error prefixed with
  // `solver`, else PETSc's own error, else nothing.
  void check_solve(PetscErrorCode code, const std::string& solver) const;
  // The last iterate into `driver` and its framework error, measured whatever path stopped the
  // solver.
  double finish(Vec driver, PetscInt iterations);

  std::unique_ptr<BoxMcp> scaled;
  BoxMcp& mcp;
  OwnedVec x, f, lower, upper;
  McpErrorWatch watch;
  // Set by a convergence test that stopped the solver because the time budget was spent.
  bool out_of_time = false;
};

// F(x) and J(x) for SNES (SNESSetFunction, SNESSetJacobian) and Tao (constraints routine,
// Jacobian routine); `data` is the McpSolveSetup.
template <typename Solver>
PetscErrorCode mcp_function(Solver, Vec x, Vec f, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  return setup.watch.guarded([&] { setup.mcp.function(x, f); });
}

template <typename Solver>
PetscErrorCode mcp_jacobian(Solver, Vec x, Mat, Mat, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  return setup.watch.guarded([&] { setup.mcp.jacobian(x); });
}

// How the PETSc solver says it stopped, in the terms of the verdict.
struct McpSolverStop {
  bool nan = false;                // its NaN reason
  bool claimed_success = false;    // a converged reason of its own tests
  bool out_of_iterations = false;  // its iteration limit
};

// The strategy's outcome from the framework's error of the last iterate, whether the time
// budget stopped the solver, and the solver's own account `said` (type, form, reason,
// iterations): converged only when the error meets the tolerance; a claimed success above it
// is a false success.
StrategyOutcome mcp_verdict(double error, const SolveContext& context, bool out_of_time,
                            const McpSolverStop& stop, const std::string& said);

class McpStrategy : public SolverStrategy {
 public:
  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override;
  void check_options() const override;

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse, SolveContext& context) override;
  bool solves_lcp() const override { return true; }
  StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns,
                            SolveContext& context) override;

 protected:
  // `form_help` describes -cs_<type>_form in -help; `manual` is the manual page PETSc shows.
  McpStrategy(std::string default_form, const char* form_help, const char* manual)
      : form_(std::move(default_form)), form_help_(form_help), manual_(manual) {}

  // Solves `mcp` from the start value in `driver` (z or r) and leaves its answer there.
  virtual StrategyOutcome run(BoxMcp& mcp, Vec driver, SolveContext& context) = 0;

  const std::string& form() const { return form_; }
  bool scale() const { return scale_; }

 private:
  std::string form_;
  bool scale_ = true;
  const char* form_help_;
  const char* manual_;
};

}  // namespace delassus
