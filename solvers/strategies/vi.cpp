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
#include "solvers/strategies/mcp_strategy.hpp"

#include <petscsnes.h>

#include <cmath>
#include <optional>

namespace delassus {

namespace {

using OwnedSNES = PetscOwner<SNES, SNESDestroy>;

PetscErrorCode monitor_error(SNES snes, PetscInt iteration, PetscReal, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  return setup.watch.guarded([&] {
    Vec x = nullptr;
    DELASSUS_PETSC(SNESGetSolution(snes, &x));
    setup.watch.measure(x, iteration);
  });
}

// SNES's own tests (SNESConvergedDefault), then the framework's: stop once its error is met.
PetscErrorCode framework_convergence_test(SNES snes, PetscInt iteration, PetscReal xnorm,
                                          PetscReal step_norm, PetscReal fnorm,
                                          SNESConvergedReason* reason, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  PetscCall(SNESConvergedDefault(snes, iteration, xnorm, step_norm, fnorm, reason, nullptr));
  return setup.watch.guarded([&] {
    Vec x = nullptr;
    DELASSUS_PETSC(SNESGetSolution(snes, &x));
    if (setup.watch.measure(x, iteration) <= setup.watch.context().tolerance()) {
      // No SNES_CONVERGED_USER in PETSc 3.18; CONVERGED_ITS is its "a user test stopped it".
      *reason = SNES_CONVERGED_ITS;
    } else if (setup.watch.context().out_of_time()) {
      setup.out_of_time = true;
      *reason = SNES_DIVERGED_MAX_IT;
    }
  });
}

class ViStrategy final : public McpStrategy {
 public:
  ViStrategy()
      : McpStrategy("lcp",
                    "Form of a 2D frictional contact problem: lcp (3 unknowns per contact) or box "
                    "(r_n, s with r_t = mu r_n s)",
                    "VI") {}

  std::string_view type() const override { return "vi"; }

  void list_nested_options() const override {
    OwnedSNES snes;
    DELASSUS_PETSC(SNESCreate(PETSC_COMM_SELF, snes.receive()));
    DELASSUS_PETSC(SNESSetOptionsPrefix(snes, snes_prefix().c_str()));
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
                           form().c_str());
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

 private:
  std::string snes_prefix() const { return options_prefix() + "vi_"; }

  StrategyOutcome run(BoxMcp& problem_mcp, Vec driver, SolveContext& context) override {
    McpSolveSetup setup(problem_mcp, scale(), driver, context);
    last_form_ = std::string(setup.mcp.form()) + (scale() ? ", scaled" : "");
    create_snes(setup, context);

    setup.check_solve(SNESSolve(snes_, nullptr, setup.x), "SNES VI");

    SNESConvergedReason snes_reason = SNES_CONVERGED_ITERATING;
    PetscInt iterations = 0;
    DELASSUS_PETSC(SNESGetConvergedReason(snes_, &snes_reason));
    DELASSUS_PETSC(SNESGetIterationNumber(snes_, &iterations));
    const double error = setup.finish(driver, iterations);

    SNESType snes_type = nullptr;
    DELASSUS_PETSC(SNESGetType(snes_, &snes_type));
    const std::string said = std::string("SNES ") + snes_type + " (form " + *last_form_ +
                             ") stopped with " + SNESConvergedReasons[snes_reason] + " after " +
                             std::to_string(iterations) + " iterations";
    McpSolverStop stop;
    stop.nan = snes_reason == SNES_DIVERGED_FNORM_NAN;
    stop.claimed_success = snes_reason > 0 && snes_reason != SNES_CONVERGED_ITS;
    stop.out_of_iterations =
        snes_reason == SNES_DIVERGED_MAX_IT || snes_reason == SNES_CONVERGED_ITS;
    StrategyOutcome outcome = mcp_verdict(error, context, setup.out_of_time, stop, said);
    outcome.iterations = static_cast<int>(iterations);
    return outcome;
  }

  // A new SNES on `setup`'s MCP: vinewtonrsls, KSP preonly + LU with a nonzero pivot shift,
  // SNES's relative test off, the framework's monitor and test, then the user's options.
  void create_snes(McpSolveSetup& setup, const SolveContext& context) {
    snes_.reset();
    DELASSUS_PETSC(SNESCreate(PETSC_COMM_SELF, snes_.receive()));
    DELASSUS_PETSC(SNESSetOptionsPrefix(snes_, snes_prefix().c_str()));
    DELASSUS_PETSC(SNESSetType(snes_, SNESVINEWTONRSLS));
    DELASSUS_PETSC(SNESSetFunction(snes_, setup.f, mcp_function<SNES>, &setup));
    Mat jacobian = setup.mcp.jacobian_matrix();
    DELASSUS_PETSC(SNESSetJacobian(snes_, jacobian, jacobian, mcp_jacobian<SNES>, &setup));
    DELASSUS_PETSC(SNESVISetVariableBounds(snes_, setup.lower, setup.upper));
    DELASSUS_PETSC(SNESSetTolerances(snes_, PETSC_DEFAULT, 0.0, PETSC_DEFAULT,
                                     context.max_iterations(), PETSC_MAX_INT));
    KSP ksp = nullptr;
    DELASSUS_PETSC(SNESGetKSP(snes_, &ksp));
    set_direct_solver_defaults(ksp);
    DELASSUS_PETSC(SNESMonitorSet(snes_, monitor_error, &setup, nullptr));
    DELASSUS_PETSC(SNESSetConvergenceTest(snes_, framework_convergence_test, &setup, nullptr));
    DELASSUS_PETSC(SNESSetFromOptions(snes_));
  }

  std::optional<std::string> last_form_;
  OwnedSNES snes_;  // kept after a solve so that -cs_view shows what ran
};

}  // namespace

extern const StrategyRegistration vi_strategy = {
    "vi", "PETSc SNES VI (vinewtonrsls, vinewtonssls) on the LCP / box MCP forms",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<ViStrategy>()); }};

}  // namespace delassus
