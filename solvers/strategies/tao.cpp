// PETSc Tao on the MCP forms of solvers/forms/box_mcp.hpp, two families chosen by -cs_tao_tao_type:
//  * complementarity (ssils, ssfls, asils, asfls; Munson, Facchinei, Ferris & Fischer's
//    semismooth Fischer–Burmeister methods): F as Tao's "constraints" routine and its
//    Jacobian (TaoSetConstraintsRoutine / TaoSetJacobianRoutine, as the PETSc tutorials
//    complementarity/minsurf1.c and blackscholes.c), bounds by TaoSetVariableBounds.
//    Same forms as the vi strategy: an LCP, a contact problem's normal form (frictionless),
//    2D friction's exact LCP or its (r_n, s) box form (-cs_tao_form, default box: see form_).
//  * bound-constrained minimisation (bqpip, blmvm, tron, gpcg, and Tao's other bound types) of
//    the QP  min ½ xᵀ M x + qᵀ x,  x ≥ 0, whose KKT conditions are LCP(M, q) exactly when M is
//    symmetric: the frictionless contact problem (M = W_nn) and symmetric LCPs. A non-symmetric
//    M (2D friction, most LCPs) or the box form has no such QP: refused with an Error.
//
// Tao's options prefix is "<solver prefix>cs_tao_" (so -cs_tao_tao_type, -cs_tao_tao_monitor,
// -cs_tao_ksp_type …); TaoSetFromOptions is called here. Defaults set before it: type
// ssils; gatol = grtol = 0 (the framework's error is the stopping test; Tao's absolute test
// would stop at once on problems with a tiny q); for complementarity types KSP preonly + LU with
// a nonzero pivot shift. A Tao monitor measures the framework's error of each iterate and a
// convergence test wrapping TaoDefaultConvergenceTest stops once it is ≤ the tolerance; a stop
// on Tao's own test above it is reported as a false success naming TaoConvergedReasons[].
//
// All in the units of make_scaled_mcp (box_mcp.hpp) unless -cs_tao_scale 0.
//
// Options: -cs_tao_form lcp|box, -cs_tao_scale, and Tao's own under -cs_tao_ (-cs_tao_tao_type,
//          -cs_tao_tao_monitor, -cs_tao_ksp_type, -cs_tao_pc_type, -cs_tao_tao_ls_type …).

#include "solvers/direct_solver_defaults.hpp"
#include "solvers/error.hpp"
#include "solvers/forms/box_mcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <petsctao.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

namespace delassus {

namespace {

using OwnedTao = PetscOwner<Tao, TaoDestroy>;

const char* const complementarity_types[] = {TAOSSILS, TAOSSFLS, TAOASILS, TAOASFLS};

bool is_complementarity_type(const std::string& type) {
  for (const char* name : complementarity_types)
    if (type == name) return true;
  return false;
}

std::string format_value(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

struct TaoRun {
  BoxMcp& mcp;
  McpErrorWatch& watch;
  bool out_of_time = false;
};

PetscErrorCode form_constraints(Tao, Vec x, Vec f, void* data) {
  auto& run = *static_cast<TaoRun*>(data);
  return run.watch.guarded([&] { run.mcp.function(x, f); });
}

PetscErrorCode form_jacobian(Tao, Vec x, Mat, Mat, void* data) {
  auto& run = *static_cast<TaoRun*>(data);
  return run.watch.guarded([&] { run.mcp.jacobian(x); });
}

// f = ½ xᵀ M x + qᵀ x and g = M x + q, so f = ½ (xᵀ g + qᵀ x).
PetscErrorCode form_objective_gradient(Tao, Vec x, PetscReal* objective, Vec gradient, void* data) {
  auto& run = *static_cast<TaoRun*>(data);
  return run.watch.guarded([&] {
    run.mcp.function(x, gradient);
    PetscScalar xg = 0.0, qx = 0.0;
    DELASSUS_PETSC(VecDot(x, gradient, &xg));
    DELASSUS_PETSC(VecDot(run.mcp.linear_constant(), x, &qx));
    *objective = 0.5 * PetscRealPart(xg + qx);
  });
}

PetscErrorCode form_hessian(Tao, Vec, Mat, Mat, void*) {
  return 0;
}  // M is constant

PetscErrorCode monitor_error(Tao tao, void* data) {
  auto& run = *static_cast<TaoRun*>(data);
  return run.watch.guarded([&] {
    Vec x = nullptr;
    PetscInt iteration = 0;
    DELASSUS_PETSC(TaoGetSolution(tao, &x));
    DELASSUS_PETSC(TaoGetIterationNumber(tao, &iteration));
    run.watch.measure(x, iteration);
  });
}

PetscErrorCode framework_convergence_test(Tao tao, void* data) {
  auto& run = *static_cast<TaoRun*>(data);
  PetscCall(TaoDefaultConvergenceTest(tao, nullptr));
  return run.watch.guarded([&] {
    Vec x = nullptr;
    PetscInt iteration = 0;
    DELASSUS_PETSC(TaoGetSolution(tao, &x));
    DELASSUS_PETSC(TaoGetIterationNumber(tao, &iteration));
    if (run.watch.measure(x, iteration) <= run.watch.context().tolerance()) {
      DELASSUS_PETSC(TaoSetConvergedReason(tao, TAO_CONVERGED_USER));
    } else if (run.watch.context().out_of_time()) {
      run.out_of_time = true;
      DELASSUS_PETSC(TaoSetConvergedReason(tao, TAO_DIVERGED_USER));
    }
  });
}

class TaoStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "tao"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    char form[64];
    std::snprintf(form, sizeof form, "%s", form_.c_str());
    PetscBool flag = PETSC_FALSE;
    PetscCall(PetscOptionsString(option_name("form").c_str(),
                                 "Form of a 2D frictional contact problem for the complementarity "
                                 "types: lcp (3 unknowns per contact) or box (r_n, s)",
                                 "Tao", form, form, sizeof form, &flag));
    form_ = form;
    PetscBool scale = scale_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsBool(option_name("scale").c_str(),
                               "Solve in units where x and F are of order one (PETSc's VI "
                               "thresholds are absolute)",
                               "Tao", scale, &scale, &flag));
    scale_ = scale;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    if (form_ != "lcp" && form_ != "box")
      throw Error("option " + option_name("form") + ": value '" + form_ +
                  "' is not allowed; must be lcp or box");
  }

  void list_nested_options() const override {
    OwnedTao tao;
    DELASSUS_PETSC(TaoCreate(PETSC_COMM_SELF, tao.receive()));
    DELASSUS_PETSC(TaoSetOptionsPrefix(tao, (options_prefix() + "tao_").c_str()));
    DELASSUS_PETSC(TaoSetType(tao, TAOSSILS));
    KSP ksp = nullptr;
    DELASSUS_PETSC(TaoGetKSP(tao, &ksp));
    if (ksp) set_direct_solver_defaults(ksp);
    DELASSUS_PETSC(TaoSetFromOptions(tao));
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "Tao: complementarity types on the MCP form (2D friction as %s), "
                           "bound-constrained types on the QP; stops on the framework's error\n",
                           form_.c_str());
    if (last_form_) PetscViewerASCIIPrintf(viewer, "last solve: %s\n", last_form_->c_str());
    if (tao_) {
      PetscViewerASCIIPushTab(viewer);
      TaoView(tao_, viewer);
      PetscViewerASCIIPopTab(viewer);
    } else {
      PetscViewerASCIIPrintf(viewer, "Tao (prefix -%stao_) is created at the first solve\n",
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
  // -<prefix>tao_tao_type as the options database holds it (default ssils): read before
  // TaoSetFromOptions because the routines and KSP defaults depend on the family.
  std::string chosen_type() const {
    char type[64] = TAOSSILS;
    PetscBool set = PETSC_FALSE;
    const std::string prefix = options_prefix() + "tao_";
    DELASSUS_PETSC(
        PetscOptionsGetString(nullptr, prefix.c_str(), "-tao_type", type, sizeof type, &set));
    return type;
  }

  // The QP is the LCP's equivalent only for a linear form with a symmetric M.
  void require_symmetric_qp(BoxMcp& mcp, const std::string& type) const {
    const std::string refuse = "option -" + options_prefix() + "tao_tao_type: " + type +
                               " minimises the QP 1/2 x'Mx + q'x, x >= 0, which is equivalent to "
                               "the complementarity problem only for a symmetric M; ";
    const std::string instead = "; use ssils, ssfls, asils or asfls";
    if (!mcp.is_linear())
      throw Error(refuse + "the box form of 2D friction is not linear" + instead);
    PetscReal largest = 0.0;
    DELASSUS_PETSC(MatNorm(mcp.linear_matrix(), NORM_MAX, &largest));
    PetscBool symmetric = PETSC_FALSE;
    DELASSUS_PETSC(MatIsSymmetric(mcp.linear_matrix(), 1e-12 * largest, &symmetric));
    if (!symmetric)
      throw Error(refuse + "this " + std::string(mcp.form()) + " form has a non-symmetric M" +
                  (mcp.form() == "lcp" ? " (e.g. 2D friction, or a non-symmetric LCP)" : "") +
                  instead);
  }

  StrategyOutcome run(BoxMcp& problem_mcp, Vec driver, SolveContext& context) {
    const std::string type = chosen_type();
    const bool complementarity = is_complementarity_type(type);
    if (!complementarity) require_symmetric_qp(problem_mcp, type);
    std::unique_ptr<BoxMcp> scaled;
    if (scale_) scaled = make_scaled_mcp(problem_mcp);
    BoxMcp& mcp = scale_ ? *scaled : problem_mcp;
    last_form_ = std::string(complementarity ? "complementarity on the " : "QP of the ") +
                 std::string(mcp.form()) + " form" + (scale_ ? ", scaled" : "");

    OwnedVec x = mcp.create_unknowns(), f = mcp.create_unknowns(), lower = mcp.create_unknowns(),
             upper = mcp.create_unknowns();
    mcp.unknowns_from_driver(driver, x);
    mcp.bounds(lower, upper);
    // The Jacobian (Tao's Hessian for the QP) at the start point: some Tao types use the
    // matrix before ever calling its routine.
    mcp.jacobian(x);
    McpErrorWatch watch(mcp, context, driver);
    TaoRun state{mcp, watch};

    tao_.reset();
    DELASSUS_PETSC(TaoCreate(PETSC_COMM_SELF, tao_.receive()));
    const std::string prefix = options_prefix() + "tao_";
    DELASSUS_PETSC(TaoSetOptionsPrefix(tao_, prefix.c_str()));
    DELASSUS_PETSC(TaoSetType(tao_, type.c_str()));
    DELASSUS_PETSC(TaoSetSolution(tao_, x));
    DELASSUS_PETSC(TaoSetVariableBounds(tao_, lower, upper));
    Mat jacobian = mcp.jacobian_matrix();
    if (complementarity) {
      DELASSUS_PETSC(TaoSetConstraintsRoutine(tao_, f, form_constraints, &state));
      DELASSUS_PETSC(TaoSetJacobianRoutine(tao_, jacobian, jacobian, form_jacobian, &state));
      KSP ksp = nullptr;
      DELASSUS_PETSC(TaoGetKSP(tao_, &ksp));
      if (ksp) set_direct_solver_defaults(ksp);
      // The merit ½‖Φ‖² is ≥ 0 and 0 only at solutions: no "small enough" minimum (some types
      // set a positive one, then stop with CONVERGED_MINF on an inexact iterate).
      DELASSUS_PETSC(TaoSetFunctionLowerBound(tao_, 0.0));
    } else {
      DELASSUS_PETSC(TaoSetObjectiveAndGradient(tao_, nullptr, form_objective_gradient, &state));
      DELASSUS_PETSC(TaoSetHessian(tao_, jacobian, jacobian, form_hessian, &state));
    }
    DELASSUS_PETSC(TaoSetTolerances(tao_, 0.0, 0.0, PETSC_DEFAULT));
    DELASSUS_PETSC(TaoSetMaximumIterations(tao_, context.max_iterations()));
    DELASSUS_PETSC(TaoSetMaximumFunctionEvaluations(tao_, PETSC_MAX_INT));
    DELASSUS_PETSC(TaoSetMonitor(tao_, monitor_error, &state, nullptr));
    DELASSUS_PETSC(TaoSetConvergenceTest(tao_, framework_convergence_test, &state));
    DELASSUS_PETSC(TaoSetFromOptions(tao_));

    const PetscErrorCode code = TaoSolve(tao_);
    if (watch.failure()) throw Error("Tao: " + *watch.failure());
    DELASSUS_PETSC(code);

    TaoConvergedReason tao_reason = TAO_CONTINUE_ITERATING;
    PetscInt iterations = 0;
    DELASSUS_PETSC(TaoGetConvergedReason(tao_, &tao_reason));
    DELASSUS_PETSC(TaoGetIterationNumber(tao_, &iterations));
    mcp.driver_from_unknowns(x, driver);
    const double error = watch.measure(x, iterations, true);

    StrategyOutcome outcome;
    outcome.iterations = static_cast<int>(iterations);
    const std::string said = "Tao " + type + " (" + *last_form_ + ") stopped with " +
                             TaoConvergedReasons[tao_reason] + " after " +
                             std::to_string(iterations) + " iterations";
    if (error <= context.tolerance()) {
      outcome.reason = ConvergedReason::converged_error_tol;
      outcome.message = "framework error test met; " + said;
    } else if (state.out_of_time) {
      outcome.reason = ConvergedReason::diverged_max_time;
      outcome.message = "time budget spent; " + said;
    } else if (!std::isfinite(error) || tao_reason == TAO_DIVERGED_NAN) {
      outcome.reason = ConvergedReason::diverged_nan;
      outcome.message = said;
    } else if (tao_reason > 0) {
      outcome.reason = ConvergedReason::diverged_false_success;
      outcome.message = said + ", but the framework error " + format_value(error) +
                        " is above the tolerance " + format_value(context.tolerance());
    } else if (tao_reason == TAO_DIVERGED_MAXITS) {
      outcome.reason = ConvergedReason::diverged_max_it;
      outcome.message = said;
    } else {
      outcome.reason = ConvergedReason::diverged_breakdown;
      outcome.message = said + ", framework error " + format_value(error);
    }
    return outcome;
  }

  // box by default: on fc2d_granularflowonwall ssils reaches 2.4e-12 in 30 iterations on the
  // box form and stalls near 1e-3 on the 3-unknown LCP (zero diagonal rows, W rank-deficient).
  std::string form_ = "box";
  bool scale_ = true;
  std::optional<std::string> last_form_;
  OwnedTao tao_;  // kept after a solve so that -cs_view shows what ran
};

}  // namespace

extern const StrategyRegistration tao_strategy = {
    "tao", "PETSc Tao: complementarity (ssils, ...) on the LCP / box MCP, bound QP (bqpip, ...)",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<TaoStrategy>()); }};

}  // namespace delassus
