// Proximal point method around semismooth Newton (Acary, Brémond & Huber 2018, "On solving
// contact problems with Coulomb friction: formulations and numerical comparisons"; Siconos
// numerics fc3d_proximal), for the rank-deficient W of dense packings on which plain Newton
// stalls (DESIGN.md, measured lessons). Outer step k solves the regularized contact problem
//   u' = (W + σ I) r + (q − σ r_k),   law(u', r),
// whose W + σI is positive definite, by an inner semismooth Newton (solvers/strategies/nsn.cpp); at
// a fixed point r = r_k, u' = W r + q, so a fixed point solves the original problem. The outer
// iterate is judged by the framework's common error of the ORIGINAL problem.
//   - σ shrinks (σ ← σ · shrink) after each successful inner solve, so the outer contraction
//     σ / (σ + λ) speeds up as the iterate nears the solution, and grows (σ ← σ · grow) after a
//     failed inner solve, whose iterate is discarded (r stays r_k);
//   - the inner solve stops at inner_tolerance_ratio × (current outer error), judged by the
//     common error of the regularized problem, at most max_inner_it Newton steps;
//   - σ₀ = -cs_prox_sigma, or with 0 the mean diagonal entry of W (the scale of W's spectrum).
// Defaults shrink 0.5, max_inner_it 20, inner ratio 0.1, measured on the demo packing (2979
// contacts, 10 s): shrink 0.1 with 50 inner steps reached 2.1e-3, shrink 0.5 with 20 reached
// 4.1e-4 (failed inner solves cost less and fail less often); on the fclib problems 0.1/50
// takes fewer Newton steps (Capsules 26 vs 49, PerioBox 14 vs 24), both converge.
// The time budget is checked between inner solves (SolveContext exposes no remaining time), so
// a solve may overrun -cs_max_time by at most one inner solve of max_inner_it Newton steps.
// The regularized problem is built once per solve: a private copy of W, shifted in place by
// Δσ = σ_new − σ_old (MatShift) when σ changes, and q − σ r_k rewritten into its q. The inner
// Newton keeps its Jacobian pattern and KSP across outer steps (same block pattern).
// Iterations are the TOTAL Newton steps of all inner solves (the work measure comparable with
// nsn); the history has one sample per outer step, at its cumulated Newton count.
// The inner Newton is an nsn strategy with the prefix "<prefix>prox_": its options are
// -cs_prox_nsn_… (-cs_prox_nsn_rho_kind, -cs_prox_nsn_ksp_type, -cs_prox_nsn_pc_type, …).

#include "solvers/error.hpp"
#include "solvers/solver_strategy.hpp"
#include "solvers/strategy_registry.hpp"

#include <algorithm>
#include <cmath>

namespace delassus {

namespace {

// σ never falls below this fraction of σ₀: far below it W + σI is W to rounding.
constexpr double kSmallestSigmaRatio = 1e-14;
// Nor grows above this multiple: an inner Newton that fails on W + σI this regularized is
// failing for another reason than W's rank.
constexpr double kLargestSigmaRatio = 1e8;

class ProximalPointStrategy final : public SolverStrategy {
 public:
  ProximalPointStrategy() : inner_(create_strategy("nsn")) {}

  std::string_view type() const override { return "prox"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscCall(PetscOptionsReal(option_name("sigma").c_str(),
                               "Initial proximal weight sigma (0: mean diagonal entry of W)",
                               "PROX", sigma_, &sigma_, &flag));
    PetscCall(PetscOptionsReal(option_name("shrink").c_str(),
                               "sigma <- sigma * shrink after a successful inner solve, (0, 1]",
                               "PROX", shrink_, &shrink_, &flag));
    PetscCall(PetscOptionsReal(option_name("grow").c_str(),
                               "sigma <- sigma * grow after a failed inner solve, > 1", "PROX",
                               grow_, &grow_, &flag));
    PetscInt inner = max_inner_iterations_;
    PetscCall(PetscOptionsInt(option_name("max_inner_it").c_str(),
                              "Newton steps per inner solve at most", "PROX", inner, &inner,
                              &flag));
    max_inner_iterations_ = static_cast<int>(inner);
    PetscCall(PetscOptionsReal(option_name("inner_tolerance_ratio").c_str(),
                               "Inner solves stop at this fraction of the outer error, (0, 1]",
                               "PROX", inner_ratio_, &inner_ratio_, &flag));
    sync_inner_prefix();
    PetscCall(inner_->set_from_options(PetscOptionsObject));
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    auto refuse = [this](const char* name, double value, const char* allowed) {
      throw Error("option " + option_name(name) + ": value " + format_value(value) +
                  " is not allowed; must be " + allowed);
    };
    if (!(sigma_ >= 0.0) || !std::isfinite(sigma_)) refuse("sigma", sigma_, "finite and >= 0");
    if (!(shrink_ > 0.0 && shrink_ <= 1.0)) refuse("shrink", shrink_, "in (0, 1]");
    if (!(grow_ > 1.0) || !std::isfinite(grow_)) refuse("grow", grow_, "finite and > 1");
    if (max_inner_iterations_ < 1) refuse("max_inner_it", max_inner_iterations_, "an integer >= 1");
    if (!(inner_ratio_ > 0.0 && inner_ratio_ <= 1.0))
      refuse("inner_tolerance_ratio", inner_ratio_, "in (0, 1]");
    inner_->check_options();
  }

  void list_nested_options() const override { inner_->list_nested_options(); }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "PROX: proximal point, initial sigma %g (0 = mean diag W), shrink %g, "
                           "grow %g, inner solves to %g x outer error in at most %d Newton "
                           "steps; iterations are total Newton steps\n",
                           sigma_, shrink_, grow_, inner_ratio_, max_inner_iterations_);
    if (last_sigma_ > 0.0)
      PetscViewerASCIIPrintf(viewer,
                             "last solve: %d outer steps, %d failed inner solves, final "
                             "sigma %g\n",
                             last_outer_steps_, last_failures_, last_sigma_);
    PetscViewerASCIIPrintf(viewer, "inner solver:\n");
    PetscViewerASCIIPushTab(viewer);
    sync_inner_prefix();
    inner_->view(viewer);
    PetscViewerASCIIPopTab(viewer);
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    sync_inner_prefix();
    ContactProblem regularized = regularized_copy(problem);
    double sigma = initial_sigma(problem);
    const double smallest_sigma = kSmallestSigmaRatio * sigma;
    const double largest_sigma = kLargestSigmaRatio * sigma;
    double applied_shift = 0.0;  // σ currently added to the copy's diagonal

    OwnedVec previous = create_impulse_vector(problem),
             inner_velocity = create_impulse_vector(problem);
    StrategyOutcome outcome;
    outcome.reason = ConvergedReason::diverged_max_it;
    last_outer_steps_ = last_failures_ = 0;
    double error = context.measure_error(impulse, 0);
    int newton_steps = 0;
    std::string last_inner_message;
    while (error > context.tolerance()) {
      if (outer_stop(error, newton_steps, sigma, largest_sigma, last_inner_message, context,
                     outcome))
        break;
      // u' = (W + σI) r + (q − σ r_k).
      DELASSUS_PETSC(MatShift(regularized.delassus(), sigma - applied_shift));
      applied_shift = sigma;
      DELASSUS_PETSC(
          VecWAXPY(regularized.free_velocity(), -sigma, impulse, problem.free_velocity()));
      DELASSUS_PETSC(VecCopy(impulse, previous));

      const double inner_tolerance = inner_ratio_ * std::max(error, context.tolerance());
      const int remaining = context.max_iterations() - newton_steps;
      SolveContext inner_context(
          [&](Vec r) { return common_error(regularized, r, inner_velocity).error; },
          inner_tolerance, std::min(max_inner_iterations_, remaining), no_time_budget, nullptr);
      const StrategyOutcome inner = inner_->solve(regularized, impulse, inner_context);
      newton_steps += inner.iterations;
      ++last_outer_steps_;
      // The inner verdict, like the driver's, is the measured error, not the claim.
      const bool inner_converged = !inner_context.history().empty() &&
                                   inner_context.history().back().error <= inner_tolerance;
      if (!inner_converged) {
        ++last_failures_;
        last_inner_message =
            inner.message.empty() ? std::string(to_string(inner.reason)) : inner.message;
        DELASSUS_PETSC(VecCopy(previous, impulse));
        sigma *= grow_;
        continue;
      }
      sigma = std::max(smallest_sigma, sigma * shrink_);
      error = context.measure_error(impulse, newton_steps);
    }
    if (error <= context.tolerance()) outcome.reason = ConvergedReason::converged_error_tol;
    outcome.iterations = newton_steps;
    last_sigma_ = sigma;
    return outcome;
  }

 private:
  // The regularized problem: a private copy of W (shifted in solve) and a q to be rewritten,
  // with the laws of `problem`.
  static ContactProblem regularized_copy(const ContactProblem& problem) {
    OwnedMat shifted;
    DELASSUS_PETSC(MatDuplicate(problem.delassus(), MAT_COPY_VALUES, shifted.receive()));
    OwnedVec regularized_q = create_impulse_vector(problem);
    const auto friction = problem.friction();
    ContactProblem regularized(problem.dimension(), std::move(shifted), std::move(regularized_q),
                               std::vector<double>(friction.begin(), friction.end()));
    regularized.set_laws(problem.laws(),
                         std::vector<int>(problem.law_index().begin(), problem.law_index().end()));
    return regularized;
  }

  // σ₀: -cs_prox_sigma, or with 0 the mean diagonal entry of W (1 if that is not positive).
  double initial_sigma(const ContactProblem& problem) const {
    if (sigma_ != 0.0) return sigma_;
    OwnedVec diagonal = create_impulse_vector(problem);
    DELASSUS_PETSC(MatGetDiagonal(problem.delassus(), diagonal));
    PetscScalar sum = 0.0;
    DELASSUS_PETSC(VecSum(diagonal, &sum));
    double sigma = problem.size() > 0 ? std::abs(sum) / static_cast<double>(problem.size()) : 1.0;
    if (!(sigma > 0.0) || !std::isfinite(sigma)) sigma = 1.0;
    return sigma;
  }

  // Whether the outer loop stops before its next step (NaN, budgets, σ beyond its largest
  // value); if so, the reason and message are in `outcome`.
  bool outer_stop(double error, int newton_steps, double sigma, double largest_sigma,
                  const std::string& last_inner_message, const SolveContext& context,
                  StrategyOutcome& outcome) const {
    if (!std::isfinite(error)) {
      outcome.reason = ConvergedReason::diverged_nan;
      outcome.message =
          "NaN or Inf in the iterate after " + std::to_string(newton_steps) + " Newton steps";
      return true;
    }
    const int remaining = context.max_iterations() - newton_steps;
    // Outer steps are bounded too: an inner solve may spend no Newton step at all.
    if (remaining <= 0 || last_outer_steps_ >= context.max_iterations()) {
      outcome.message = "no convergence in " + std::to_string(newton_steps) + " Newton steps (" +
                        std::to_string(last_outer_steps_) + " outer steps, sigma " +
                        format_value(sigma) + ")";
      return true;
    }
    if (context.out_of_time()) {
      outcome.reason = ConvergedReason::diverged_max_time;
      outcome.message = "time budget spent after " + std::to_string(newton_steps) + " Newton steps";
      return true;
    }
    if (sigma > largest_sigma) {
      outcome.reason = ConvergedReason::diverged_breakdown;
      outcome.message = "inner Newton failed even with sigma " + format_value(sigma) + " after " +
                        std::to_string(newton_steps) +
                        " Newton steps; last inner failure: " + last_inner_message;
      return true;
    }
    return false;
  }

  // The inner Newton's options live under this strategy's: -cs_prox_nsn_….
  void sync_inner_prefix() const {
    inner_->set_options_prefix(options_prefix() + std::string(type()) + "_");
  }

  double sigma_ = 0.0;
  double shrink_ = 0.5;
  double grow_ = 10.0;
  int max_inner_iterations_ = 20;
  double inner_ratio_ = 0.1;
  std::unique_ptr<SolverStrategy> inner_;
  int last_outer_steps_ = 0;
  int last_failures_ = 0;
  double last_sigma_ = 0.0;
};

}  // namespace

extern const StrategyRegistration prox_strategy = {
    "prox", "proximal point (W + sigma I, q - sigma r_k) around semismooth Newton",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<ProximalPointStrategy>()); }};

}  // namespace delassus
