// NSGS: nonsmooth (block) Gauss–Seidel over contacts on the explicit W (Moreau, Jean 1999;
// Siconos fc3d_nsgs, LMGC90 nlgs). One sweep visits every contact α once, in the chosen order,
// and solves its one-contact problem exactly with the others frozen at their latest values:
//   u_α = W_αα r_α + (q_α + Σ_{β≠α} W_αβ r_β),   law_α(u_α, r_α),
// then relaxes r_α ← ω r_α + (1 − ω) r_α^old. Convergence is decided on the common error,
// measured every `error_every` sweeps, and earlier when the cheap increment test
// ‖Δr‖ ≤ tol · ‖r‖ of a sweep suggests the iterate has settled.
//
// Options: -cs_nsgs_omega, -cs_nsgs_ordering natural|reverse|random, -cs_nsgs_seed,
//          -cs_nsgs_error_every, -cs_nsgs_increment_test.

#include "solvers/block_row_matrix.hpp"
#include "solvers/error.hpp"
#include "solvers/solver_strategy.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace delassus {

namespace {

enum class Ordering { natural, reverse, random };
const char* const ordering_names[] = {"natural", "reverse", "random"};

class NsgsStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "nsgs"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscInt ordering = static_cast<PetscInt>(ordering_);
    PetscInt seed = static_cast<PetscInt>(seed_);
    PetscInt every = error_every_;
    PetscBool increment = increment_test_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsReal(option_name("omega").c_str(),
                               "Relaxation r <- omega r_new + (1 - omega) r_old, 0 < omega <= 1",
                               "NSGS", omega_, &omega_, &flag));
    PetscCall(PetscOptionsEList(option_name("ordering").c_str(), "Order of the contacts in a sweep",
                                "NSGS", ordering_names, 3, ordering_names[ordering], &ordering,
                                &flag));
    PetscCall(PetscOptionsInt(option_name("seed").c_str(),
                              "Seed of the random ordering (a new permutation every sweep)", "NSGS",
                              seed, &seed, &flag));
    PetscCall(PetscOptionsInt(option_name("error_every").c_str(),
                              "Measure the common error every k sweeps", "NSGS", every, &every,
                              &flag));
    PetscCall(PetscOptionsBool(option_name("increment_test").c_str(),
                               "Measure the error early when |dr| <= tol |r| after a sweep", "NSGS",
                               increment, &increment, &flag));
    ordering_ = static_cast<Ordering>(ordering);
    seed_ = seed;
    error_every_ = every;
    increment_test_ = increment;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    if (!(omega_ > 0.0 && omega_ <= 1.0))
      throw Error("option " + option_name("omega") + ": value " + std::to_string(omega_) +
                  " is not allowed; must be in (0, 1] (over-relaxation would leave the cone)");
    if (seed_ < 0)
      throw Error("option " + option_name("seed") + ": value " + std::to_string(seed_) +
                  " is not allowed; must be >= 0");
    if (error_every_ < 1)
      throw Error("option " + option_name("error_every") + ": value " +
                  std::to_string(error_every_) + " is not allowed; must be >= 1");
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "NSGS: omega %.6g, ordering %s (seed %lld), common error every %d "
                           "sweeps, increment test %s\n",
                           omega_, ordering_names[static_cast<int>(ordering_)],
                           static_cast<long long>(seed_), error_every_,
                           increment_test_ ? "on" : "off");
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    return problem.dimension() == 2 ? sweep_until_converged<2>(problem, impulse, context)
                                    : sweep_until_converged<3>(problem, impulse, context);
  }

 private:
  template <int Dim>
  StrategyOutcome sweep_until_converged(const ContactProblem& problem, Vec impulse,
                                        SolveContext& context) const {
    using Block = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;
    using Local = Eigen::Matrix<double, Dim, 1>;
    const BlockRowMatrix delassus(problem.delassus(), Dim);
    const PetscInt contacts = problem.contacts();
    const auto friction = problem.friction();

    std::vector<double> free_velocity(problem.size());
    {
      const PetscScalar* q = nullptr;
      DELASSUS_PETSC(VecGetArrayRead(problem.free_velocity(), &q));
      std::copy(q, q + problem.size(), free_velocity.begin());
      DELASSUS_PETSC(VecRestoreArrayRead(problem.free_velocity(), &q));
    }
    std::vector<const InteractionLaw*> laws(contacts);
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) laws[alpha] = &problem.law(alpha);

    std::vector<PetscInt> order(contacts);
    std::iota(order.begin(), order.end(), PetscInt{0});
    if (ordering_ == Ordering::reverse) std::reverse(order.begin(), order.end());
    std::mt19937_64 generator(static_cast<std::uint64_t>(seed_));

    StrategyOutcome outcome;
    outcome.reason = ConvergedReason::diverged_max_it;
    long long local_failures = 0;
    int next_increment_check = 1;  // back-off so a stagnating increment test stays cheap
    int increment_spacing = 1;
    for (int sweep = 1; sweep <= context.max_iterations(); ++sweep) {
      if (ordering_ == Ordering::random) std::shuffle(order.begin(), order.end(), generator);
      PetscScalar* r = nullptr;
      DELASSUS_PETSC(VecGetArray(impulse, &r));
      double increment_squared = 0.0, impulse_squared = 0.0;
      for (const PetscInt alpha : order) {
        Local coupled = Eigen::Map<const Local>(free_velocity.data() + alpha * Dim);
        for (PetscInt k = delassus.row_begin(alpha); k < delassus.row_end(alpha); ++k)
          coupled.noalias() += Eigen::Map<const Block>(delassus.block(k)) *
                               Eigen::Map<const Local>(r + delassus.block_column(k) * Dim);
        Eigen::Map<Local> r_alpha(r + alpha * Dim);
        const Local previous = r_alpha;
        const LocalSolveResult local = laws[alpha]->solve_local(
            delassus.diagonal_block(alpha), coupled.data(), friction[alpha], r_alpha.data());
        if (!local.converged) ++local_failures;
        if (omega_ != 1.0) r_alpha = omega_ * r_alpha + (1.0 - omega_) * previous;
        increment_squared += (r_alpha - previous).squaredNorm();
        impulse_squared += r_alpha.squaredNorm();
      }
      DELASSUS_PETSC(VecRestoreArray(impulse, &r));
      outcome.iterations = sweep;

      if (!std::isfinite(increment_squared) || !std::isfinite(impulse_squared)) {
        outcome.reason = ConvergedReason::diverged_nan;
        outcome.message = "NaN or Inf in the impulse after sweep " + std::to_string(sweep);
        break;
      }
      const bool settled =
          increment_test_ && sweep >= next_increment_check &&
          std::sqrt(increment_squared) <= context.tolerance() * std::sqrt(impulse_squared);
      const bool last = sweep == context.max_iterations() || context.out_of_time();
      if (sweep % error_every_ != 0 && !settled && !last) continue;
      if (context.measure_error(impulse, sweep) <= context.tolerance()) {
        outcome.reason = ConvergedReason::converged_error_tol;
        break;
      }
      if (context.out_of_time()) {
        outcome.reason = ConvergedReason::diverged_max_time;
        outcome.message = "time budget spent after " + std::to_string(sweep) + " sweeps";
        break;
      }
      if (settled) {
        increment_spacing = std::min(2 * increment_spacing, 1 << 20);
        next_increment_check = sweep + increment_spacing;
      }
    }
    if (outcome.reason == ConvergedReason::diverged_max_it)
      outcome.message = "no convergence in " + std::to_string(outcome.iterations) + " sweeps";
    if (local_failures > 0)
      outcome.message += (outcome.message.empty() ? "" : "; ") + std::to_string(local_failures) +
                         " one-contact solves did not converge";
    return outcome;
  }

  double omega_ = 1.0;
  Ordering ordering_ = Ordering::natural;
  PetscInt seed_ = 0;
  int error_every_ = 10;
  bool increment_test_ = true;
};

}  // namespace

extern const StrategyRegistration nsgs_strategy = {
    "nsgs", "nonsmooth block Gauss-Seidel over contacts on the explicit W",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<NsgsStrategy>()); }};

}  // namespace delassus
