// PETSc Tao on the MCP forms of solvers/forms/box_mcp.hpp, two families chosen by -cs_tao_tao_type:
//  * complementarity (ssils, ssfls, asils, asfls; Munson, Facchinei, Ferris & Fischer's
//    semismooth Fischer–Burmeister methods): F as Tao's "constraints" routine and its
//    Jacobian (TaoSetConstraintsRoutine / TaoSetJacobianRoutine, as the PETSc tutorials
//    complementarity/minsurf1.c and blackscholes.c), bounds by TaoSetVariableBounds.
//    Same forms as the vi strategy: an LCP, a contact problem's normal form (frictionless),
//    2D friction's exact LCP or its (r_n, s) box form (-cs_tao_form, default box: see TaoStrategy's
//    constructor).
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
#include "solvers/strategies/mcp_strategy.hpp"

#include <petsctao.h>

#include <cmath>
#include <cstring>
#include <optional>

namespace delassus {

namespace {

using OwnedTao = PetscOwner<Tao, TaoDestroy>;

const char* const complementarity_types[] = {TAOSSILS, TAOSSFLS, TAOASILS, TAOASFLS};

bool is_complementarity_type(const std::string& type) {
  for (const char* name : complementarity_types)
    if (type == name) return true;
  return false;
}

// f = ½ xᵀ M x + qᵀ x and g = M x + q, so f = ½ (xᵀ g + qᵀ x).
PetscErrorCode form_objective_gradient(Tao, Vec x, PetscReal* objective, Vec gradient, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  return setup.watch.guarded([&] {
    setup.mcp.function(x, gradient);
    PetscScalar xg = 0.0, qx = 0.0;
    DELASSUS_PETSC(VecDot(x, gradient, &xg));
    DELASSUS_PETSC(VecDot(setup.mcp.linear_constant(), x, &qx));
    *objective = 0.5 * PetscRealPart(xg + qx);
  });
}

PetscErrorCode form_hessian(Tao, Vec, Mat, Mat, void*) {
  return 0;
}  // M is constant

PetscErrorCode monitor_error(Tao tao, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  return setup.watch.guarded([&] {
    Vec x = nullptr;
    PetscInt iteration = 0;
    DELASSUS_PETSC(TaoGetSolution(tao, &x));
    DELASSUS_PETSC(TaoGetIterationNumber(tao, &iteration));
    setup.watch.measure(x, iteration);
  });
}

PetscErrorCode framework_convergence_test(Tao tao, void* data) {
  auto& setup = *static_cast<McpSolveSetup*>(data);
  PetscCall(TaoDefaultConvergenceTest(tao, nullptr));
  return setup.watch.guarded([&] {
    Vec x = nullptr;
    PetscInt iteration = 0;
    DELASSUS_PETSC(TaoGetSolution(tao, &x));
    DELASSUS_PETSC(TaoGetIterationNumber(tao, &iteration));
    if (setup.watch.measure(x, iteration) <= setup.watch.context().tolerance()) {
      DELASSUS_PETSC(TaoSetConvergedReason(tao, TAO_CONVERGED_USER));
    } else if (setup.watch.context().out_of_time()) {
      setup.out_of_time = true;
      DELASSUS_PETSC(TaoSetConvergedReason(tao, TAO_DIVERGED_USER));
    }
  });
}

// M counts as symmetric when |M − Mᵀ| ≤ this × max|M| entry by entry.
constexpr double symmetry_tolerance = 1e-12;

class TaoStrategy final : public McpStrategy {
 public:
  // box by default: on fc2d_granularflowonwall ssils reaches 2.4e-12 in 30 iterations on the
  // box form and stalls near 1e-3 on the 3-unknown LCP (zero diagonal rows, W rank-deficient).
  TaoStrategy()
      : McpStrategy("box",
                    "Form of a 2D frictional contact problem for the complementarity types: lcp (3 "
                    "unknowns per contact) or box (r_n, s)",
                    "Tao") {}

  std::string_view type() const override { return "tao"; }

  void list_nested_options() const override {
    OwnedTao tao;
    DELASSUS_PETSC(TaoCreate(PETSC_COMM_SELF, tao.receive()));
    DELASSUS_PETSC(TaoSetOptionsPrefix(tao, tao_prefix().c_str()));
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
                           form().c_str());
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

 private:
  std::string tao_prefix() const { return options_prefix() + "tao_"; }

  // -<prefix>tao_tao_type as the options database holds it (default ssils): read before
  // TaoSetFromOptions because the routines and KSP defaults depend on the family.
  std::string chosen_type() const {
    char type[64] = TAOSSILS;
    PetscBool set = PETSC_FALSE;
    DELASSUS_PETSC(
        PetscOptionsGetString(nullptr, tao_prefix().c_str(), "-tao_type", type, sizeof type, &set));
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
    DELASSUS_PETSC(MatIsSymmetric(mcp.linear_matrix(), symmetry_tolerance * largest, &symmetric));
    if (!symmetric)
      throw Error(refuse + "this " + std::string(mcp.form()) + " form has a non-symmetric M" +
                  (mcp.form() == "lcp" ? " (e.g. 2D friction, or a non-symmetric LCP)" : "") +
                  instead);
  }

  StrategyOutcome run(BoxMcp& problem_mcp, Vec driver, SolveContext& context) override {
    const std::string type = chosen_type();
    const bool complementarity = is_complementarity_type(type);
    if (!complementarity) require_symmetric_qp(problem_mcp, type);
    McpSolveSetup setup(problem_mcp, scale(), driver, context);
    last_form_ = std::string(complementarity ? "complementarity on the " : "QP of the ") +
                 std::string(setup.mcp.form()) + " form" + (scale() ? ", scaled" : "");
    create_tao(setup, type, complementarity, context);

    setup.check_solve(TaoSolve(tao_), "Tao");

    TaoConvergedReason tao_reason = TAO_CONTINUE_ITERATING;
    PetscInt iterations = 0;
    DELASSUS_PETSC(TaoGetConvergedReason(tao_, &tao_reason));
    DELASSUS_PETSC(TaoGetIterationNumber(tao_, &iterations));
    const double error = setup.finish(driver, iterations);

    const std::string said = "Tao " + type + " (" + *last_form_ + ") stopped with " +
                             TaoConvergedReasons[tao_reason] + " after " +
                             std::to_string(iterations) + " iterations";
    McpSolverStop stop;
    stop.nan = tao_reason == TAO_DIVERGED_NAN;
    stop.claimed_success = tao_reason > 0;
    stop.out_of_iterations = tao_reason == TAO_DIVERGED_MAXITS;
    StrategyOutcome outcome = mcp_verdict(error, context, setup.out_of_time, stop, said);
    outcome.iterations = static_cast<int>(iterations);
    return outcome;
  }

  // A new Tao of `type` on `setup`'s MCP (complementarity: F and J; else the QP's objective,
  // gradient and Hessian), Tao's own tolerances off, the framework's monitor and test, then
  // the user's options.
  void create_tao(McpSolveSetup& setup, const std::string& type, bool complementarity,
                  const SolveContext& context) {
    tao_.reset();
    DELASSUS_PETSC(TaoCreate(PETSC_COMM_SELF, tao_.receive()));
    DELASSUS_PETSC(TaoSetOptionsPrefix(tao_, tao_prefix().c_str()));
    DELASSUS_PETSC(TaoSetType(tao_, type.c_str()));
    DELASSUS_PETSC(TaoSetSolution(tao_, setup.x));
    DELASSUS_PETSC(TaoSetVariableBounds(tao_, setup.lower, setup.upper));
    Mat jacobian = setup.mcp.jacobian_matrix();
    if (complementarity) {
      DELASSUS_PETSC(TaoSetConstraintsRoutine(tao_, setup.f, mcp_function<Tao>, &setup));
      DELASSUS_PETSC(TaoSetJacobianRoutine(tao_, jacobian, jacobian, mcp_jacobian<Tao>, &setup));
      KSP ksp = nullptr;
      DELASSUS_PETSC(TaoGetKSP(tao_, &ksp));
      if (ksp) set_direct_solver_defaults(ksp);
      // The merit ½‖Φ‖² is ≥ 0 and 0 only at solutions: no "small enough" minimum (some types
      // set a positive one, then stop with CONVERGED_MINF on an inexact iterate).
      DELASSUS_PETSC(TaoSetFunctionLowerBound(tao_, 0.0));
    } else {
      DELASSUS_PETSC(TaoSetObjectiveAndGradient(tao_, nullptr, form_objective_gradient, &setup));
      DELASSUS_PETSC(TaoSetHessian(tao_, jacobian, jacobian, form_hessian, &setup));
    }
    DELASSUS_PETSC(TaoSetTolerances(tao_, 0.0, 0.0, PETSC_DEFAULT));
    DELASSUS_PETSC(TaoSetMaximumIterations(tao_, context.max_iterations()));
    DELASSUS_PETSC(TaoSetMaximumFunctionEvaluations(tao_, PETSC_MAX_INT));
    DELASSUS_PETSC(TaoSetMonitor(tao_, monitor_error, &setup, nullptr));
    DELASSUS_PETSC(TaoSetConvergenceTest(tao_, framework_convergence_test, &setup));
    DELASSUS_PETSC(TaoSetFromOptions(tao_));
  }

  std::optional<std::string> last_form_;
  OwnedTao tao_;  // kept after a solve so that -cs_view shows what ran
};

}  // namespace

extern const StrategyRegistration tao_strategy = {
    "tao", "PETSc Tao: complementarity (ssils, ...) on the LCP / box MCP, bound QP (bqpip, ...)",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<TaoStrategy>()); }};

}  // namespace delassus
