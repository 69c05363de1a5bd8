// NSGS: nonsmooth (block) Gauss–Seidel over contacts on the explicit W (Moreau, Jean 1999;
// Siconos fc3d_nsgs, LMGC90 nlgs). One sweep visits every contact α once, in the chosen order,
// and solves its one-contact problem exactly with the others frozen at their latest values:
//   u_α = W_αα r_α + (q_α + Σ_{β≠α} W_αβ r_β),   law_α(u_α, r_α),
// then relaxes r_α ← ω r_α + (1 − ω) r_α^old. Convergence is decided on the common error,
// measured every `error_every` sweeps, and earlier when the cheap increment test
// ‖Δr‖ ≤ tol · ‖r‖ of a sweep suggests the iterate has settled.
//
// Two storage modes, as LMGC90's nlgs has (its "stored Delassus loops" and "exchange
// local-global"), chosen by -cs_nsgs_storage:
//   explicit  the sum over the block row of the explicit W (BlockRowMatrix);
//   velocity  W's factors (ContactProblem::factors, solvers/factored_delassus.hpp): the sum is
//             H_α w with w = M⁻¹ Hᵀ r kept per body and moved by each Δr_α, less W_αα r_α.
//             W need not exist as entries (a matrix-free W works), only the error check
//             multiplies by it. Both visit the contacts in the same order and solve the same
//             one-contact problems; they differ in rounding only.
//
// Options: -cs_nsgs_omega, -cs_nsgs_ordering natural|reverse|random, -cs_nsgs_seed,
//          -cs_nsgs_error_every, -cs_nsgs_increment_test, -cs_nsgs_storage explicit|velocity.

#include "solvers/error.hpp"
#include "solvers/forms/block_row_matrix.hpp"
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
enum class Storage { explicit_delassus, velocity };
const char* const storage_names[] = {"explicit", "velocity"};

// The coupling term q_α + Σ_{β≠α} W_αβ r_β of the explicit mode: one block row of W.
template <int Dim>
class ExplicitCoupling {
 public:
  using Block = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;
  using Local = Eigen::Matrix<double, Dim, 1>;

  explicit ExplicitCoupling(const ContactProblem& problem) : delassus_(problem.delassus(), Dim) {}

  const double* diagonal_block(PetscInt alpha) const { return delassus_.diagonal_block(alpha); }
  void start(const double*) {}
  void add(PetscInt alpha, const double* r, Local& coupled) const {
    for (PetscInt k = delassus_.row_begin(alpha); k < delassus_.row_end(alpha); ++k)
      coupled.noalias() += Eigen::Map<const Block>(delassus_.block(k)) *
                           Eigen::Map<const Local>(r + delassus_.block_column(k) * Dim);
  }
  void moved(PetscInt, const Local&) {}

 private:
  BlockRowMatrix delassus_;
};

// The same through the factors: H_αa w_a + H_αb w_b − W_αα r_α, with w = M⁻¹ Hᵀ r kept up to
// date by moved(α, Δr_α). Two bodies of `Dofs` dofs per contact, whatever its neighbours;
// fixed sizes, so the products unroll as the explicit mode's do.
template <int Dim, int Dofs>
class VelocityCoupling {
 public:
  using Local = Eigen::Matrix<double, Dim, 1>;
  using Block = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;
  using Jacobian = Eigen::Matrix<double, Dim, Dofs, Eigen::RowMajor>;
  using BodyVector = Eigen::Matrix<double, Dofs, 1>;

  explicit VelocityCoupling(const FactoredDelassus& factors)
      : factors_(factors),
        body_velocity_(static_cast<std::size_t>(factors.bodies() * Dofs)),
        diagonal_(static_cast<std::size_t>(factors.contacts() * Dim * Dim)) {
    for (PetscInt alpha = 0; alpha < factors.contacts(); ++alpha)
      factors.diagonal_block(alpha, diagonal_.data() + alpha * Dim * Dim);
  }

  const double* diagonal_block(PetscInt alpha) const {
    return diagonal_.data() + alpha * Dim * Dim;
  }
  void start(const double* r) { factors_.body_velocity(r, body_velocity_.data()); }
  void add(PetscInt alpha, const double* r, Local& coupled) const {
    coupled.noalias() +=
        Eigen::Map<const Jacobian>(factors_.block_a(alpha)) * body_velocity(factors_.body_a(alpha));
    if (const PetscInt b = factors_.body_b(alpha); b != FactoredDelassus::kNoBody)
      coupled.noalias() += Eigen::Map<const Jacobian>(factors_.block_b(alpha)) * body_velocity(b);
    coupled.noalias() -=
        Eigen::Map<const Block>(diagonal_block(alpha)) * Eigen::Map<const Local>(r + alpha * Dim);
  }
  // w_k += M⁻¹_k H_αkᵀ Δr_α for the contact's bodies.
  void moved(PetscInt alpha, const Local& change) {
    spread(factors_.block_a(alpha), factors_.body_a(alpha), change);
    if (const PetscInt b = factors_.body_b(alpha); b != FactoredDelassus::kNoBody)
      spread(factors_.block_b(alpha), b, change);
  }

 private:
  Eigen::Map<const BodyVector> body_velocity(PetscInt body) const {
    return Eigen::Map<const BodyVector>(body_velocity_.data() + body * Dofs);
  }
  void spread(const double* h, PetscInt body, const Local& change) {
    Eigen::Map<BodyVector> w(body_velocity_.data() + body * Dofs);
    w.array() += Eigen::Map<const BodyVector>(factors_.inverse_mass(body)).array() *
                 (Eigen::Map<const Jacobian>(h).transpose() * change).array();
  }

  const FactoredDelassus& factors_;
  std::vector<double> body_velocity_;
  std::vector<double> diagonal_;
};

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
    PetscInt storage = static_cast<PetscInt>(storage_);
    PetscCall(PetscOptionsEList(option_name("storage").c_str(),
                                "Sweep over the explicit W, or over H and M^-1 (velocity form)",
                                "NSGS", storage_names, 2, storage_names[storage], &storage, &flag));
    storage_ = static_cast<Storage>(storage);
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
    PetscViewerASCIIPrintf(
        viewer,
        "NSGS: omega %.6g, ordering %s (seed %lld), common error every %d "
        "sweeps, increment test %s, storage %s\n",
        omega_, ordering_names[static_cast<int>(ordering_)], static_cast<long long>(seed_),
        error_every_, increment_test_ ? "on" : "off", storage_names[static_cast<int>(storage_)]);
  }

  bool reads_delassus_entries() const override { return storage_ == Storage::explicit_delassus; }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    if (storage_ == Storage::velocity) {
      if (!problem.factors())
        throw Error("option " + option_name("storage") +
                    ": value 'velocity' needs W's factors H and M^-1, which this problem does "
                    "not carry (fclib files hold W only); use explicit");
      // Rigid bodies: 3 dofs in the plane, 6 in space.
      const FactoredDelassus& factors = *problem.factors();
      if (problem.dimension() == 2 && factors.body_dofs() == 3) {
        VelocityCoupling<2, 3> coupling(factors);
        return sweep_until_converged<2>(problem, coupling, impulse, context);
      }
      if (problem.dimension() == 3 && factors.body_dofs() == 6) {
        VelocityCoupling<3, 6> coupling(factors);
        return sweep_until_converged<3>(problem, coupling, impulse, context);
      }
      throw Error("option " + option_name("storage") +
                  ": value 'velocity' supports rigid bodies "
                  "(3 dofs in 2D, 6 in 3D); these have " +
                  std::to_string(factors.body_dofs()) + " in dimension " +
                  std::to_string(problem.dimension()));
    }
    if (problem.dimension() == 2) {
      ExplicitCoupling<2> coupling(problem);
      return sweep_until_converged<2>(problem, coupling, impulse, context);
    }
    ExplicitCoupling<3> coupling(problem);
    return sweep_until_converged<3>(problem, coupling, impulse, context);
  }

 private:
  template <int Dim, class Coupling>
  StrategyOutcome sweep_until_converged(const ContactProblem& problem, Coupling& coupling,
                                        Vec impulse, SolveContext& context) const {
    using Local = Eigen::Matrix<double, Dim, 1>;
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
      if (sweep == 1) coupling.start(r);
      double increment_squared = 0.0, impulse_squared = 0.0;
      for (const PetscInt alpha : order) {
        Local coupled = Eigen::Map<const Local>(free_velocity.data() + alpha * Dim);
        coupling.add(alpha, r, coupled);
        Eigen::Map<Local> r_alpha(r + alpha * Dim);
        const Local previous = r_alpha;
        const LocalSolveResult local = laws[alpha]->solve_local(
            coupling.diagonal_block(alpha), coupled.data(), friction[alpha], r_alpha.data());
        if (!local.converged) ++local_failures;
        if (omega_ != 1.0) r_alpha = omega_ * r_alpha + (1.0 - omega_) * previous;
        coupling.moved(alpha, r_alpha - previous);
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
  Storage storage_ = Storage::explicit_delassus;
};

}  // namespace

extern const StrategyRegistration nsgs_strategy = {
    "nsgs", "nonsmooth block Gauss-Seidel over contacts, on the explicit W or on H and M^-1",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<NsgsStrategy>()); }};

}  // namespace delassus
