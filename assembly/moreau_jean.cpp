#include "assembly/moreau_jean.hpp"

#include "solvers/error.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace delassus {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A second owner of a PETSc object (PetscObjectReference): the stepper keeps W and q across
// steps while each step's ContactProblem, which takes ownership, holds its own reference.
template <typename Owned>
Owned shared_reference(const Owned& owner) {
  DELASSUS_PETSC(PetscObjectReference(reinterpret_cast<PetscObject>(owner.get())));
  return Owned(owner.get());
}

OwnedVec create_sequential_vector(PetscInt size) {
  OwnedVec vector;
  DELASSUS_PETSC(VecCreate(PETSC_COMM_SELF, vector.receive()));
  DELASSUS_PETSC(VecSetSizes(vector, size, size));
  DELASSUS_PETSC(VecSetBlockSize(vector, 2));
  DELASSUS_PETSC(VecSetType(vector, VECSEQ));
  return vector;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

MoreauJeanStepper::MoreauJeanStepper(BodyState state, std::vector<Wall> walls,
                                     MoreauJeanOptions options)
    : state_(std::move(state)), walls_(std::move(walls)), options_(options) {
  state_.validate();
  // Driven and blocked dofs have their prescribed velocity from the start, so the first step's
  // θ-average (1 − θ) v + θ v⁺ is the prescribed one too.
  for (int k = 0; k < state_.bodies(); ++k)
    for (int dof = 0; dof < kDiscDofs; ++dof) {
      if (state_.kinds[k][dof] == DofKind::blocked) state_.velocities[k][dof] = 0.0;
      if (state_.kinds[k][dof] == DofKind::imposed_velocity)
        state_.velocities[k][dof] = state_.imposed[k][dof];
    }
  const auto finite_at_least = [](double value, double low) {
    return std::isfinite(value) && value >= low;
  };
  if (!(options_.time_step > 0.0) || !std::isfinite(options_.time_step))
    throw Error("time step h = " + number(options_.time_step) + " must be positive and finite");
  if (!(options_.theta >= 0.0 && options_.theta <= 1.0))
    throw Error("theta = " + number(options_.theta) + " must be in [0, 1]");
  if (!finite_at_least(options_.alert_distance, 0.0))
    throw Error("alert distance " + number(options_.alert_distance) + " must be finite and >= 0");
  if (!finite_at_least(options_.friction, 0.0) || !finite_at_least(options_.wall_friction, 0.0))
    throw Error("friction coefficients must be finite and >= 0");
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (!(std::abs(walls_[w].normal.squaredNorm() - 1.0) <= 1e-12) || !walls_[w].point.allFinite())
      throw Error("wall " + std::to_string(w) + " needs a finite point and a unit normal");
}

double MoreauJeanStepper::current_gap(const ContactKey& key) const {
  const Eigen::Vector2d& centre = state_.positions[key.a];
  const double radius = state_.discs[key.a].radius;
  if (key.against_wall) return (centre - walls_[key.b].point).dot(walls_[key.b].normal) - radius;
  Eigen::Vector2d other = state_.positions[key.b];
  if (options_.period) other.x() += key.image * *options_.period;
  return (centre - other).norm() - radius - state_.discs[key.b].radius;
}

void MoreauJeanStepper::detect(StepRecord& record) {
  const int bodies = state_.bodies();
  radii_.resize(bodies);
  for (int k = 0; k < bodies; ++k) radii_[k] = state_.discs[k].radius;
  cell_list_.find_pairs(state_.positions, radii_, options_.alert_distance, options_.period, pairs_);
  keys_.clear();
  for (const DiscPair& pair : pairs_) keys_.push_back({false, pair.a, pair.b, pair.image});
  // Walls are few: every disc against every wall, O(N · walls).
  for (int k = 0; k < bodies; ++k)
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
      const double gap = (state_.positions[k] - walls_[w].point).dot(walls_[w].normal) - radii_[k];
      if (gap <= options_.alert_distance) keys_.push_back({true, k, w, 0});
    }
  const ContactSet::Update update = contacts_.update(keys_);
  record.contacts = contacts_.size();
  record.added = update.added;
  record.removed = update.removed;
  // W's pattern depends only on the sequence of body pairs, which an unchanged set keeps.
  if (update.changed()) pattern_valid_ = false;
}

void MoreauJeanStepper::assemble(StepRecord& record) {
  const int bodies = state_.bodies();
  const double h = options_.time_step;
  predicted_.resize(bodies);
  inverse_masses_.resize(bodies);
  free_velocities_.resize(bodies);
  for (int k = 0; k < bodies; ++k) {
    // q + (1 − θ) h v: the configuration where the θ-method evaluates frames and gaps.
    predicted_[k] =
        state_.positions[k] + (1.0 - options_.theta) * h * state_.velocities[k].head<2>();
    inverse_masses_[k] = effective_inverse_mass(state_, k);
    free_velocities_[k] = free_velocity(state_, k, h);
  }
  const auto contacts = contacts_.contacts();
  const std::size_t count = contacts.size();
  kinematics_.resize(count);
  jacobians_.resize(count);
  gaps_.resize(count);
  friction_.resize(count);
  for (std::size_t alpha = 0; alpha < count; ++alpha) {
    const ContactKey& key = contacts[alpha].key;
    ContactJacobian& jacobian = jacobians_[alpha];
    jacobian.body_a = key.a;
    if (key.against_wall) {
      kinematics_[alpha] = disc_wall_kinematics(predicted_[key.a], radii_[key.a], walls_[key.b]);
      jacobian.body_b = kFixedBody;
      friction_[alpha] = options_.wall_friction;
    } else {
      // Across the seam b is seen at its image, so n, the contact point and b's lever arm
      // (x_c − x_b at the image) are those of the minimum-image pair.
      Eigen::Vector2d centre_b = predicted_[key.b];
      if (options_.period) centre_b.x() += key.image * *options_.period;
      kinematics_[alpha] =
          disc_disc_kinematics(predicted_[key.a], radii_[key.a], centre_b, radii_[key.b]);
      jacobian.body_b = key.b;
      friction_[alpha] = options_.friction;
    }
    jacobian.block_a = kinematics_[alpha].block_a;
    jacobian.block_b = kinematics_[alpha].block_b;
    gaps_[alpha] = kinematics_[alpha].gap;
  }
  if (count == 0) return;
  const auto size = static_cast<PetscInt>(2 * count);
  record.pattern_reused = pattern_valid_;
  if (!pattern_valid_) {
    assembly_ = std::make_unique<DelassusAssembly>(bodies, jacobians_);
    delassus_ = assembly_->create_matrix();
    free_velocity_ = create_sequential_vector(size);
    impulse_ = create_sequential_vector(size);
    pattern_valid_ = true;
  }
  assembly_->fill(delassus_, inverse_masses_, jacobians_);
  fill_contact_free_velocity(free_velocity_, jacobians_, gaps_, free_velocities_, h);
}

StepRecord MoreauJeanStepper::step(ContactSolver& solver) {
  StepRecord record;
  record.step = steps_ + 1;
  const double h = options_.time_step;
  const double theta = options_.theta;

  auto start = Clock::now();
  detect(record);
  record.seconds_detect = seconds_since(start);

  start = Clock::now();
  assemble(record);
  record.seconds_assemble = seconds_since(start);

  start = Clock::now();
  const auto contacts = contacts_.contacts();
  if (contacts.empty()) {
    record.reason = "NO_CONTACTS";
  } else {
    ContactProblem problem(2, shared_reference(delassus_), shared_reference(free_velocity_),
                           friction_);
    PetscScalar* guess = nullptr;
    DELASSUS_PETSC(VecGetArray(impulse_, &guess));
    for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
      const Eigen::Vector2d start_impulse =
          options_.warm_start ? contacts[alpha].impulse : Eigen::Vector2d::Zero();
      guess[2 * alpha] = start_impulse.x();
      guess[2 * alpha + 1] = start_impulse.y();
    }
    DELASSUS_PETSC(VecRestoreArray(impulse_, &guess));
    solver.set_initial_guess_nonzero(options_.warm_start);
    const SolveSummary summary = solver.solve(problem, impulse_);
    record.solved = true;
    record.reason = std::string(to_string(summary.reason));
    record.iterations = summary.iterations;
    record.error = summary.error;
    if (!summary.usable())
      throw Error("step " + std::to_string(record.step) + " (t = " + number(time_ + h) + " s, " +
                  std::to_string(record.contacts) + " contacts): the contact solve did not " +
                  "converge: reason " + record.reason + ", error " + number(summary.error) +
                  " > tolerance " + number(summary.tolerance) + " after " +
                  std::to_string(summary.iterations) + " iterations (" + summary.strategy + ")");
  }
  record.seconds_solve = seconds_since(start);

  start = Clock::now();
  const int bodies = state_.bodies();
  // Hᵀ r per body: R_a += H_aᵀ r, R_b −= H_bᵀ r.
  body_impulses_.assign(bodies, DiscVector::Zero());
  if (!contacts.empty()) {
    const PetscScalar* r = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(impulse_, &r));
    for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
      const Eigen::Vector2d impulse(r[2 * alpha], r[2 * alpha + 1]);
      contacts[alpha].impulse = impulse;
      ++contacts[alpha].age;
      const ContactJacobian& jacobian = jacobians_[alpha];
      body_impulses_[jacobian.body_a].noalias() += jacobian.block_a.transpose() * impulse;
      if (jacobian.body_b != kFixedBody)
        body_impulses_[jacobian.body_b].noalias() -= jacobian.block_b.transpose() * impulse;
    }
    DELASSUS_PETSC(VecRestoreArrayRead(impulse_, &r));
  }
  for (int k = 0; k < bodies; ++k) {
    const DiscVector previous = state_.velocities[k];
    const DiscVector next =
        free_velocities_[k] + inverse_masses_[k].cwiseProduct(body_impulses_[k]);
    const DiscVector mean = theta * next + (1.0 - theta) * previous;
    state_.positions[k] += h * mean.head<2>();
    state_.angles[k] += h * mean[2];
    state_.velocities[k] = next;
  }
  time_ += h;
  ++steps_;
  record.time = time_;
  record.seconds_update = seconds_since(start);
  return record;
}

}  // namespace delassus
