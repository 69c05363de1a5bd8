// PETSc SNES variational-inequality solvers (Benson & Munson's reduced-space and semismooth
// Newton methods, SNESVINEWTONRSLS / SNESVINEWTONSSLS) on the box-constrained MCP forms of
// solvers/forms/box_mcp.hpp: an LCP itself (F = M z + q, z ≥ 0, Jacobian M), and a contact problem
// as its normal form (frictionless), its exact LCP or its (r_n, s) box form (2D friction).
//
// The SNES is PETSc's own, with options prefix "<solver prefix>cs_vi_" and SNESSetFromOptions
// called here, so every SNES/KSP/PC/line-search option works: -cs_vi_snes_type vinewtonssls,
// -cs_vi_snes_linesearch_type bt, -cs_vi_ksp_type gmres, -cs_vi_pc_type ilu, -cs_vi_snes_monitor …
// Defaults set before SNESSetFromOptions: vinewtonrsls; KSP preonly + LU with a nonzero pivot
// shift (the 2D friction LCP has zero diagonal entries, and reduced Jacobians of a rank-deficient
// W are singular);
// SNES's relative test off (rtol 0): the framework's error is the stopping test.
//
// Honesty: a SNES monitor maps each iterate onto what the framework judges (z, or r = P z, or
// r(r_n, s)) and measures that error (SolveContext::measure_error); a convergence test wrapping
// SNESConvergedDefault stops as soon as that error is ≤ the tolerance. If SNES stops on its own
// test first, the outcome is a false success naming SNES's reason: PETSc's VI solvers do return
// wrong iterates with a "converged" reason on degenerate LCPs.
//
// The SNES works in the units of make_scaled_mcp (box_mcp.hpp): PETSc's VI active-set test is
// absolute (1e-8), and fc2d_granularflowonwall (impulses ~1e-22) stalls without it.
//
// Options: -cs_vi_form lcp|box (2D friction only, default lcp; frictionless problems always use
//          the normal form, 3D friction is refused), -cs_vi_scale (default true), and the
//          SNES's own under -cs_vi_.

#include "solvers/direct_solver_defaults.hpp"
#include "solvers/error.hpp"
#include "solvers/forms/box_mcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <petscsnes.h>

#include <cmath>
#include <optional>
#include <sstream>

namespace delassus {

namespace {

using OwnedSNES = PetscOwner<SNES, SNESDestroy>;

const char* const form_names[] = {"lcp", "box"};

std::string format_value(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// What the SNES callbacks share during one solve.
struct SnesRun {
  BoxMcp& mcp;
  McpErrorWatch& watch;
  bool out_of_time = false;
};

PetscErrorCode form_function(SNES, Vec x, Vec f, void* data) {
  auto& run = *static_cast<SnesRun*>(data);
  return run.watch.guarded([&] { run.mcp.function(x, f); });
}

PetscErrorCode form_jacobian(SNES, Vec x, Mat, Mat, void* data) {
  auto& run = *static_cast<SnesRun*>(data);
  return run.watch.guarded([&] { run.mcp.jacobian(x); });
}

PetscErrorCode monitor_error(SNES snes, PetscInt iteration, PetscReal, void* data) {
  auto& run = *static_cast<SnesRun*>(data);
  return run.watch.guarded([&] {
    Vec x = nullptr;
    DELASSUS_PETSC(SNESGetSolution(snes, &x));
    run.watch.measure(x, iteration);
  });
}

// SNES's own tests (SNESConvergedDefault), then the framework's: stop once its error is met.
PetscErrorCode framework_convergence_test(SNES snes, PetscInt iteration, PetscReal xnorm,
                                          PetscReal step_norm, PetscReal fnorm,
                                          SNESConvergedReason* reason, void* data) {
  auto& run = *static_cast<SnesRun*>(data);
  PetscCall(SNESConvergedDefault(snes, iteration, xnorm, step_norm, fnorm, reason, nullptr));
  return run.watch.guarded([&] {
    Vec x = nullptr;
    DELASSUS_PETSC(SNESGetSolution(snes, &x));
    if (run.watch.measure(x, iteration) <= run.watch.context().tolerance()) {
      // No SNES_CONVERGED_USER in PETSc 3.18; CONVERGED_ITS is its "a user test stopped it".
      *reason = SNES_CONVERGED_ITS;
    } else if (run.watch.context().out_of_time()) {
      run.out_of_time = true;
      *reason = SNES_DIVERGED_MAX_IT;
    }
  });
}

class ViStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "vi"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    char form[64];
    std::snprintf(form, sizeof form, "%s", form_.c_str());
    PetscBool flag = PETSC_FALSE;
    PetscCall(PetscOptionsString(option_name("form").c_str(),
                                 "Form of a 2D frictional contact problem: lcp (3 unknowns per "
                                 "contact) or box (r_n, s with r_t = mu r_n s)",
                                 "VI", form, form, sizeof form, &flag));
    form_ = form;
    PetscBool scale = scale_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsBool(option_name("scale").c_str(),
                               "Solve in units where x and F are of order one (PETSc's VI "
                               "thresholds are absolute)",
                               "VI", scale, &scale, &flag));
    scale_ = scale;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    if (form_ != form_names[0] && form_ != form_names[1])
      throw Error("option " + option_name("form") + ": value '" + form_ +
                  "' is not allowed; must be lcp or box");
  }

  void list_nested_options() const override {
    OwnedSNES snes;
    DELASSUS_PETSC(SNESCreate(PETSC_COMM_SELF, snes.receive()));
    DELASSUS_PETSC(SNESSetOptionsPrefix(snes, (options_prefix() + "vi_").c_str()));
    DELASSUS_PETSC(SNESSetType(snes, SNESVINEWTONRSLS));
    KSP ksp = nullptr;
    DELASSUS_PETSC(SNESGetKSP(snes, &ksp));
    set_direct_solver_defaults(ksp);
    DELASSUS_PETSC(SNESSetFromOptions(snes));
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "VI: PETSc SNES on the MCP form, 2D friction as %s (frictionless: "
                           "normal form); stops on the framework's error\n",
                           form_.c_str());
    if (last_form_) PetscViewerASCIIPrintf(viewer, "last solve: form %s\n", last_form_->c_str());
    if (snes_) {
      PetscViewerASCIIPushTab(viewer);
      SNESView(snes_, viewer);
      PetscViewerASCIIPopTab(viewer);
    } else {
      PetscViewerASCIIPrintf(viewer, "SNES (prefix -%svi_) is created at the first solve\n",
                             options_prefix().c_str());
    }
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    const auto mcp = make_contact_mcp(
        problem, form_ == "box" ? ContactMcpForm::box : ContactMcpForm::lcp, option_name("form"));
    return run(*mcp, impulse, context);
  }

  bool solves_lcp() const override { return true; }
  StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns,
                            SolveContext& context) override {
    const auto mcp = make_lcp_mcp(problem);
    return run(*mcp, unknowns, context);
  }

 private:
  StrategyOutcome run(BoxMcp& problem_mcp, Vec driver, SolveContext& context) {
    std::unique_ptr<BoxMcp> scaled;
    if (scale_) scaled = make_scaled_mcp(problem_mcp);
    BoxMcp& mcp = scale_ ? *scaled : problem_mcp;
    last_form_ = std::string(mcp.form()) + (scale_ ? ", scaled" : "");
    OwnedVec x = mcp.create_unknowns(), f = mcp.create_unknowns(), lower = mcp.create_unknowns(),
             upper = mcp.create_unknowns();
    mcp.unknowns_from_driver(driver, x);
    mcp.bounds(lower, upper);
    // The Jacobian matrix holds J(x0) before the SNES first asks for it.
    mcp.jacobian(x);
    McpErrorWatch watch(mcp, context, driver);
    SnesRun state{mcp, watch};

    snes_.reset();
    DELASSUS_PETSC(SNESCreate(PETSC_COMM_SELF, snes_.receive()));
    const std::string prefix = options_prefix() + "vi_";
    DELASSUS_PETSC(SNESSetOptionsPrefix(snes_, prefix.c_str()));
    DELASSUS_PETSC(SNESSetType(snes_, SNESVINEWTONRSLS));
    DELASSUS_PETSC(SNESSetFunction(snes_, f, form_function, &state));
    Mat jacobian = mcp.jacobian_matrix();
    DELASSUS_PETSC(SNESSetJacobian(snes_, jacobian, jacobian, form_jacobian, &state));
    DELASSUS_PETSC(SNESVISetVariableBounds(snes_, lower, upper));
    DELASSUS_PETSC(SNESSetTolerances(snes_, PETSC_DEFAULT, 0.0, PETSC_DEFAULT,
                                     context.max_iterations(), PETSC_MAX_INT));
    KSP ksp = nullptr;
    DELASSUS_PETSC(SNESGetKSP(snes_, &ksp));
    set_direct_solver_defaults(ksp);
    DELASSUS_PETSC(SNESMonitorSet(snes_, monitor_error, &state, nullptr));
    DELASSUS_PETSC(SNESSetConvergenceTest(snes_, framework_convergence_test, &state, nullptr));
    DELASSUS_PETSC(SNESSetFromOptions(snes_));

    const PetscErrorCode code = SNESSolve(snes_, nullptr, x);
    if (watch.failure()) throw Error("SNES VI: " + *watch.failure());
    DELASSUS_PETSC(code);

    SNESConvergedReason snes_reason = SNES_CONVERGED_ITERATING;
    PetscInt iterations = 0;
    DELASSUS_PETSC(SNESGetConvergedReason(snes_, &snes_reason));
    DELASSUS_PETSC(SNESGetIterationNumber(snes_, &iterations));
    mcp.driver_from_unknowns(x, driver);
    // The last iterate is always measured, whatever path stopped the SNES.
    const double error = watch.measure(x, iterations, true);

    SNESType snes_type = nullptr;
    DELASSUS_PETSC(SNESGetType(snes_, &snes_type));
    StrategyOutcome outcome;
    outcome.iterations = static_cast<int>(iterations);
    const std::string said = std::string("SNES ") + snes_type + " (form " + *last_form_ +
                             ") stopped with " + SNESConvergedReasons[snes_reason] + " after " +
                             std::to_string(iterations) + " iterations";
    if (error <= context.tolerance()) {
      outcome.reason = ConvergedReason::converged_error_tol;
      outcome.message = "framework error test met; " + said;
    } else if (state.out_of_time) {
      outcome.reason = ConvergedReason::diverged_max_time;
      outcome.message = "time budget spent; " + said;
    } else if (!std::isfinite(error) || snes_reason == SNES_DIVERGED_FNORM_NAN) {
      outcome.reason = ConvergedReason::diverged_nan;
      outcome.message = said;
    } else if (snes_reason > 0 && snes_reason != SNES_CONVERGED_ITS) {
      outcome.reason = ConvergedReason::diverged_false_success;
      outcome.message = said + ", but the framework error " + format_value(error) +
                        " is above the tolerance " + format_value(context.tolerance());
    } else if (snes_reason == SNES_DIVERGED_MAX_IT || snes_reason == SNES_CONVERGED_ITS) {
      outcome.reason = ConvergedReason::diverged_max_it;
      outcome.message = said;
    } else {
      outcome.reason = ConvergedReason::diverged_breakdown;
      outcome.message = said + ", framework error " + format_value(error);
    }
    return outcome;
  }

  std::string form_ = "lcp";
  bool scale_ = true;
  std::optional<std::string> last_form_;
  OwnedSNES snes_;  // kept after a solve so that -cs_view shows what ran
};

}  // namespace

extern const StrategyRegistration vi_strategy = {
    "vi", "PETSc SNES VI (vinewtonrsls, vinewtonssls) on the LCP / box MCP forms",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<ViStrategy>()); }};

}  // namespace delassus
