// Extra-gradient (Khobotov 1987; Siconos fc3d_ExtraGradient) for the variational-inequality
// form of the contact problem: find r ∈ K with (F(r), s − r) ≥ 0 for all s ∈ K, where
// F(r) = û(r) = W r + q + μ‖u_t‖ e_n (De Saxcé's shifted velocity). One iteration:
//   r̄ = P_K(r − ρ F(r)),   r ← P_K(r − ρ F(r̄)),
// with the self-adaptive step of Khobotov: ρ shrinks by τ until ρ‖F(r) − F(r̄)‖ ≤ L‖r − r̄‖,
// and grows by 1/τ after an easy step. Whole-vector operations (two products with W per
// iteration), so it contrasts with NSGS's contact-by-contact sweeps.
//
// P_K(r − ρ û) is computed through the laws' natural map alone: the De Saxcé shift is linear in
// the velocity, so r − F_nat(r, ρ u) = P_K(r − ρ(u + μ‖u_t‖ e_n)). Any law therefore works.
//
// Options: -cs_eg_rho (initial step; 0 means 1/max diag W), -cs_eg_shrink τ, -cs_eg_lipschitz L,
//          -cs_eg_error_every k.

#include "solvers/error.hpp"
#include "solvers/solver_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace delassus {

namespace {

// Shrinks of ρ tried in one predictor at most: τ⁶⁰ ≈ 3e-11 for the default τ = 2/3.
constexpr int max_step_reductions = 60;

// One extra-gradient iteration on a problem, with its scratch vectors: velocity holds
// u(r) = W r + q of the current iterate between iterations.
class ExtraGradientStep {
 public:
  explicit ExtraGradientStep(const ContactProblem& problem)
      : velocity(create_impulse_vector(problem)),
        problem_(problem),
        trial_(create_impulse_vector(problem)),
        trial_velocity_(create_impulse_vector(problem)),
        difference_(create_impulse_vector(problem)),
        shifted_(problem.dimension()),
        projected_residual_(problem.dimension()) {}

  void compute_velocity(Vec r, Vec u) const {
    DELASSUS_PETSC(MatMultAdd(problem_.delassus(), r, problem_.free_velocity(), u));
  }

  // Predictor r̄ with the step rule (ρ shrinks by τ until the local Lipschitz test holds), then
  // the corrector from r with the velocity at r̄ into `impulse`. Returns ρ‖u(r) − u(r̄)‖ / ‖r − r̄‖.
  double take(Vec impulse, double& rho, double lipschitz, double shrink) {
    double step_ratio = 0.0;
    for (int attempt = 0; attempt < max_step_reductions; ++attempt) {
      project_step(impulse, velocity, rho, trial_);
      compute_velocity(trial_, trial_velocity_);
      const double moved = distance(impulse, trial_);
      const double changed = distance(velocity, trial_velocity_);
      step_ratio = moved > 0.0 ? rho * changed / moved : 0.0;
      if (step_ratio <= lipschitz) break;
      rho *= shrink;
    }
    project_step(impulse, trial_velocity_, rho, trial_);
    DELASSUS_PETSC(VecCopy(trial_, impulse));
    compute_velocity(impulse, velocity);
    return step_ratio;
  }

  OwnedVec velocity;

 private:
  // out = P_K(from − ρ û(at)), û from the velocity u(at) = W at + q.
  void project_step(Vec from, Vec at_velocity, double step, Vec out) {
    const PetscScalar *r = nullptr, *u = nullptr;
    PetscScalar* result = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(from, &r));
    DELASSUS_PETSC(VecGetArrayRead(at_velocity, &u));
    DELASSUS_PETSC(VecGetArray(out, &result));
    const int d = problem_.dimension();
    const auto friction = problem_.friction();
    for (PetscInt alpha = 0; alpha < problem_.contacts(); ++alpha) {
      for (int k = 0; k < d; ++k) shifted_[k] = step * u[alpha * d + k];
      problem_.law(alpha).natural_map_residual(r + alpha * d, shifted_.data(), friction[alpha],
                                               projected_residual_.data());
      for (int k = 0; k < d; ++k) result[alpha * d + k] = r[alpha * d + k] - projected_residual_[k];
    }
    DELASSUS_PETSC(VecRestoreArray(out, &result));
    DELASSUS_PETSC(VecRestoreArrayRead(at_velocity, &u));
    DELASSUS_PETSC(VecRestoreArrayRead(from, &r));
  }

  // Euclidean distance of two vectors (the step test compares u = W r + q, F without its shift).
  double distance(Vec a, Vec b) {
    PetscReal norm = 0.0;
    DELASSUS_PETSC(VecWAXPY(difference_, -1.0, b, a));
    DELASSUS_PETSC(VecNorm(difference_, NORM_2, &norm));
    return static_cast<double>(norm);
  }

  const ContactProblem& problem_;
  OwnedVec trial_, trial_velocity_, difference_;
  std::vector<double> shifted_, projected_residual_;
};

class ExtraGradientStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "eg"; }
  bool reads_delassus_entries() const override { return false; }  // products and diagonal only

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscInt every = error_every_;
    PetscCall(PetscOptionsReal(option_name("rho").c_str(),
                               "Initial step rho (0: 1 / max diagonal entry of W)", "EG", rho_,
                               &rho_, &flag));
    PetscCall(PetscOptionsReal(option_name("shrink").c_str(),
                               "Step reduction factor tau in (0,1) of the self-adaptive rule", "EG",
                               shrink_, &shrink_, &flag));
    PetscCall(PetscOptionsReal(option_name("lipschitz").c_str(),
                               "L in (0,1): accept rho when rho |F(r)-F(rbar)| <= L |r-rbar|", "EG",
                               lipschitz_, &lipschitz_, &flag));
    PetscCall(PetscOptionsInt(option_name("error_every").c_str(),
                              "Measure the common error every k iterations", "EG", every, &every,
                              &flag));
    error_every_ = every;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    auto refuse = [this](const char* name, double value, const char* allowed) {
      throw Error("option " + option_name(name) + ": value " + std::to_string(value) +
                  " is not allowed; must be " + allowed);
    };
    if (!(rho_ >= 0.0) || !std::isfinite(rho_)) refuse("rho", rho_, ">= 0");
    if (!(shrink_ > 0.0 && shrink_ < 1.0)) refuse("shrink", shrink_, "in (0, 1)");
    if (!(lipschitz_ > 0.0 && lipschitz_ < 1.0)) refuse("lipschitz", lipschitz_, "in (0, 1)");
    if (error_every_ < 1) refuse("error_every", error_every_, ">= 1");
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "EG: initial rho %g (0 = 1/max diag W), shrink %g, L %g, common "
                           "error every %d iterations\n",
                           rho_, shrink_, lipschitz_, error_every_);
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    ExtraGradientStep steps(problem);
    double rho = initial_rho(problem);
    StrategyOutcome outcome;
    outcome.reason = ConvergedReason::diverged_max_it;
    steps.compute_velocity(impulse, steps.velocity);
    for (int iteration = 1; iteration <= context.max_iterations(); ++iteration) {
      const double step_ratio = steps.take(impulse, rho, lipschitz_, shrink_);
      outcome.iterations = iteration;
      if (step_ratio < easy_step_fraction * lipschitz_) rho /= shrink_;

      PetscReal norm = 0.0;
      DELASSUS_PETSC(VecNorm(impulse, NORM_2, &norm));
      if (!std::isfinite(norm)) {
        outcome.reason = ConvergedReason::diverged_nan;
        outcome.message = "NaN or Inf in the impulse at iteration " + std::to_string(iteration);
        break;
      }
      const bool last = iteration == context.max_iterations() || context.out_of_time();
      if (iteration % error_every_ != 0 && !last) continue;
      if (context.measure_error(impulse, iteration) <= context.tolerance()) {
        outcome.reason = ConvergedReason::converged_error_tol;
        break;
      }
      if (context.out_of_time()) {
        outcome.reason = ConvergedReason::diverged_max_time;
        outcome.message = "time budget spent after " + std::to_string(iteration) + " iterations";
        break;
      }
    }
    if (outcome.reason == ConvergedReason::diverged_max_it)
      outcome.message = "no convergence in " + std::to_string(outcome.iterations) + " iterations";
    return outcome;
  }

 private:
  // A step ratio below this fraction of L makes the next step longer (ρ ← ρ / τ).
  static constexpr double easy_step_fraction = 0.5;

  // -cs_eg_rho, or with 0 the inverse of W's largest diagonal entry (1 if W's diagonal is 0).
  double initial_rho(const ContactProblem& problem) const {
    if (rho_ != 0.0) return rho_;
    OwnedVec diagonal = create_impulse_vector(problem);
    DELASSUS_PETSC(MatGetDiagonal(problem.delassus(), diagonal));
    PetscReal largest = 0.0;
    DELASSUS_PETSC(VecNorm(diagonal, NORM_INFINITY, &largest));
    return largest > 0.0 ? 1.0 / largest : 1.0;
  }

  double rho_ = 0.0;
  double shrink_ = 2.0 / 3.0;
  double lipschitz_ = 0.9;
  int error_every_ = 10;
};

}  // namespace

extern const StrategyRegistration eg_strategy = {
    "eg", "extra-gradient with Khobotov's self-adaptive step on the VI form",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<ExtraGradientStrategy>()); }};

}  // namespace delassus
