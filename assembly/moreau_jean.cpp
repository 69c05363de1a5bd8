#include "assembly/moreau_jean.hpp"

#include "solvers/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>

namespace delassus {

namespace {

using Clock = std::chrono::steady_clock;

// Every problem of the stepper is 2D: (normal, tangent) per contact.
constexpr int kProblemDimension = 2;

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
  DELASSUS_PETSC(VecSetBlockSize(vector, kProblemDimension));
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
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    if (!(std::abs(wall.normal.squaredNorm() - 1.0) <= Wall::kUnitNormalTolerance) ||
        !wall.point.allFinite())
      throw Error("wall " + std::to_string(w) + " needs a finite point and a unit normal");
    if (wall.body < -1 || wall.body >= state_.bodies())
      throw Error("wall " + std::to_string(w) + " is carried by body " + std::to_string(wall.body) +
                  ", not one of the " + std::to_string(state_.bodies()) + " bodies (or -1: fixed)");
    if (wall.body >= 0 && state_.kinds[wall.body][2] != DofKind::blocked)
      throw Error("wall " + std::to_string(w) + " is carried by body " + std::to_string(wall.body) +
                  " whose rotation is not blocked; a carried wall only translates");
  }
}

Wall MoreauJeanStepper::wall_at(int index, std::span<const Eigen::Vector2d> body_positions) const {
  Wall wall = walls_[index];
  if (wall.body >= 0) wall.point += body_positions[wall.body];
  return wall;
}

double MoreauJeanStepper::current_gap(const ContactKey& key) const {
  const Eigen::Vector2d centre = state_.contactor_centre(key.a);
  const double radius = state_.contactors[key.a].radius;
  if (key.against_wall) {
    const Wall wall = wall_at(key.b, state_.positions);
    return (centre - wall.point).dot(wall.normal) - radius;
  }
  Eigen::Vector2d other = state_.contactor_centre(key.b);
  if (options_.period) other.x() += key.image * *options_.period;
  return (centre - other).norm() - radius - state_.contactors[key.b].radius;
}

void MoreauJeanStepper::update_contactor_geometry() {
  const std::size_t contactors = state_.contactors.size();
  radii_.resize(contactors);
  centres_.resize(contactors);
  for (std::size_t c = 0; c < contactors; ++c) {
    radii_[c] = state_.contactors[c].radius;
    centres_[c] = state_.contactor_centre(static_cast<int>(c));
  }
}

void MoreauJeanStepper::detect(StepRecord& record) {
  const auto contactors = static_cast<int>(state_.contactors.size());
  update_contactor_geometry();
  immobile_.resize(state_.bodies());
  for (int k = 0; k < state_.bodies(); ++k) immobile_[k] = is_immobile(state_, k);
  cell_list_.find_pairs(centres_, radii_, options_.alert_distance, options_.period, pairs_);
  keys_.clear();
  // Discs of one clump never touch each other, and two immobile bodies exchange no impulse
  // (their relative motion is prescribed), so neither makes a contact.
  const auto contact_possible = [&](int body_a, int body_b) {
    return body_a != body_b && !(immobile_[body_a] && immobile_[body_b]);
  };
  for (const DiscPair& pair : pairs_)
    if (contact_possible(state_.contactors[pair.a].body, state_.contactors[pair.b].body))
      keys_.push_back({false, pair.a, pair.b, pair.image});
  // Walls are few: every contactor against every wall, O(N · walls).
  current_walls_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w)
    current_walls_[w] = wall_at(static_cast<int>(w), state_.positions);
  for (int c = 0; c < contactors; ++c) {
    const bool body_immobile = immobile_[state_.contactors[c].body];
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
      const Wall& wall = current_walls_[w];
      if (body_immobile && (wall.body < 0 || immobile_[wall.body])) continue;
      const double gap = (centres_[c] - wall.point).dot(wall.normal) - radii_[c];
      if (gap <= options_.alert_distance) keys_.push_back({true, c, w, 0});
    }
  }
  // Bonded pairs stay contacts at any distance until the bond breaks.
  bonded_keys_.clear();
  for (const PersistentContact& contact : contacts_.contacts())
    if (const PairBehaviour* behaviour = behaviour_of(contact.key);
        behaviour && behaviour->bonded(contact.internal))
      bonded_keys_.push_back(contact.key);
  if (!bonded_keys_.empty()) {
    std::vector<ContactKey> merged;
    merged.reserve(keys_.size() + bonded_keys_.size());
    std::set_union(keys_.begin(), keys_.end(), bonded_keys_.begin(), bonded_keys_.end(),
                   std::back_inserter(merged));
    keys_.swap(merged);
  }
  const ContactSet::Update update = contacts_.update(keys_);
  record.contacts = contacts_.size();
  record.added = update.added;
  record.removed = update.removed;
  // W's pattern depends only on the sequence of body pairs, which an unchanged set keeps.
  if (update.changed()) pattern_valid_ = false;
}

void MoreauJeanStepper::assemble(StepRecord& record) {
  predict_bodies();
  contact_frames();
  if (contacts_.size() == 0) return;
  if (options_.interactions) choose_laws();
  fill_problem_operators(record);
}

void MoreauJeanStepper::predict_bodies() {
  const int bodies = state_.bodies();
  const double h = options_.time_step;
  predicted_.resize(bodies);
  predicted_angles_.resize(bodies);
  inverse_masses_.resize(bodies);
  free_velocities_.resize(bodies);
  for (int k = 0; k < bodies; ++k) {
    // q + (1 − θ) h v: the configuration where the θ-method evaluates frames and gaps.
    predicted_[k] =
        state_.positions[k] + (1.0 - options_.theta) * h * state_.velocities[k].head<2>();
    predicted_angles_[k] = state_.angles[k] + (1.0 - options_.theta) * h * state_.velocities[k][2];
    inverse_masses_[k] = effective_inverse_mass(state_, k);
    free_velocities_[k] = free_velocity(state_, k, h);
  }
}

Eigen::Vector2d MoreauJeanStepper::predicted_centre(int contactor) const {
  const Contactor& part = state_.contactors[contactor];
  if (part.offset.isZero()) return predicted_[part.body];
  return predicted_[part.body] + rotated(part.offset, predicted_angles_[part.body]);
}

void MoreauJeanStepper::contact_frames() {
  const auto contacts = contacts_.contacts();
  const std::size_t count = contacts.size();
  kinematics_.resize(count);
  jacobians_.resize(count);
  gaps_.resize(count);
  friction_.resize(count);
  for (std::size_t alpha = 0; alpha < count; ++alpha) {
    const ContactKey& key = contacts[alpha].key;
    const Contactor& part_a = state_.contactors[key.a];
    ContactJacobian& jacobian = jacobians_[alpha];
    jacobian.body_a = part_a.body;
    ContactKinematics& kinematics = kinematics_[alpha];
    if (key.against_wall) {
      const Wall wall = wall_at(key.b, predicted_);
      kinematics = disc_wall_kinematics(predicted_centre(key.a), radii_[key.a], wall);
      jacobian.body_b = kFixedBody;
      if (wall.body >= 0) {
        // The carrier translates the plane: its (v_x, v_y) projected on (n, t), no ω column.
        jacobian.body_b = wall.body;
        kinematics.block_b << wall.normal.x(), wall.normal.y(), 0.0, kinematics.tangent.x(),
            kinematics.tangent.y(), 0.0;
      }
      friction_[alpha] = options_.wall_friction;
    } else {
      // Across the seam b is seen at its image, so n, the contact point and b's lever arm
      // (x_c − x_b at the image) are those of the minimum-image pair.
      const Contactor& part_b = state_.contactors[key.b];
      const double shift = options_.period ? key.image * *options_.period : 0.0;
      const Eigen::Vector2d centre_b = predicted_centre(key.b) + Eigen::Vector2d(shift, 0.0);
      kinematics =
          disc_disc_kinematics(predicted_centre(key.a), radii_[key.a], centre_b, radii_[key.b]);
      jacobian.body_b = part_b.body;
      friction_[alpha] = options_.friction;
      // A clump's contactor turns about the clump's centre of mass, not its own centre.
      if (!part_b.offset.isZero())
        kinematics.block_b =
            contact_jacobian_block(kinematics.normal, kinematics.point - predicted_[part_b.body] -
                                                          Eigen::Vector2d(shift, 0.0));
    }
    if (!part_a.offset.isZero())
      kinematics.block_a =
          contact_jacobian_block(kinematics.normal, kinematics.point - predicted_[part_a.body]);
    jacobian.block_a = kinematics_[alpha].block_a;
    jacobian.block_b = kinematics_[alpha].block_b;
    gaps_[alpha] = kinematics_[alpha].gap;
  }
}

void MoreauJeanStepper::fill_problem_operators(StepRecord& record) {
  const auto size = static_cast<PetscInt>(kProblemDimension * contacts_.size());
  record.pattern_reused = pattern_valid_;
  if (!pattern_valid_) {
    if (!options_.matrix_free_delassus) {
      assembly_ = std::make_unique<DelassusAssembly>(state_.bodies(), jacobians_);
      delassus_ = assembly_->create_matrix();
    }
    free_velocity_ = create_sequential_vector(size);
    impulse_ = create_sequential_vector(size);
    velocity_ = create_sequential_vector(size);
    pattern_valid_ = true;
  }
  factors_ = factored_delassus(inverse_masses_, jacobians_);
  if (options_.matrix_free_delassus)
    delassus_ = create_matrix_free_delassus(factors_);
  else
    assembly_->fill(delassus_, inverse_masses_, jacobians_);
  fill_contact_free_velocity(free_velocity_, jacobians_, gaps_, free_velocities_,
                             options_.time_step);
}

const PairBehaviour* MoreauJeanStepper::behaviour_of(const ContactKey& key) const {
  if (!options_.interactions) return nullptr;
  const auto [phase_a, phase_b] = phase_pair(key);
  return options_.interactions->get(phase_a, phase_b).behaviour.get();
}

std::pair<int, int> MoreauJeanStepper::phase_pair(const ContactKey& key) const {
  const int phase_a = state_.contactors[key.a].phase;
  const int phase_b = key.against_wall ? walls_[key.b].phase : state_.contactors[key.b].phase;
  return {phase_a, phase_b};
}

ContactStep MoreauJeanStepper::contact_step(std::size_t alpha) {
  ContactStep step;
  step.gap = gaps_[alpha];
  step.time_step = options_.time_step;
  step.theta = options_.theta;
  step.jacobian = &jacobians_[alpha];
  step.velocities = state_.velocities;
  return step;
}

void MoreauJeanStepper::choose_laws() {
  const InteractionTable& table = *options_.interactions;
  const auto contacts = contacts_.contacts();
  const std::size_t count = contacts.size();
  laws_.assign(1, ContactProblem::signorini_coulomb(kProblemDimension));
  law_index_.assign(count, 0);
  behaviours_.assign(count, nullptr);
  updates_state_.assign(count, 0);
  const std::size_t pairs = static_cast<std::size_t>(table.phases()) * table.phases();
  pair_laws_.assign(pairs, nullptr);
  pair_law_index_.assign(pairs, -1);
  for (std::size_t alpha = 0; alpha < count; ++alpha) {
    const auto [phase_a, phase_b] = phase_pair(contacts[alpha].key);
    const PairInteraction& pair = table.get(phase_a, phase_b);
    friction_[alpha] = pair.friction;
    behaviours_[alpha] = pair.behaviour.get();
    if (!pair.behaviour) continue;
    const int pair_index = table.index(phase_a, phase_b);
    ContactStep step = contact_step(alpha);
    step.shared = &pair_laws_[pair_index];
    const std::optional<LawChoice> choice = pair.behaviour->choose(step, contacts[alpha].internal);
    if (!choice) continue;
    friction_[alpha] = choice->friction;
    updates_state_[alpha] = choice->updates_state;
    if (!choice->law) continue;
    // The pair's shared law enters the table once per step, any other law once per contact.
    const bool shared = choice->law == pair_laws_[pair_index];
    if (shared && pair_law_index_[pair_index] >= 0) {
      law_index_[alpha] = pair_law_index_[pair_index];
      continue;
    }
    law_index_[alpha] = static_cast<int>(laws_.size());
    if (shared) pair_law_index_[pair_index] = law_index_[alpha];
    laws_.push_back(choice->law);
  }
}

void MoreauJeanStepper::update_internal_variables(StepRecord& record) {
  const auto contacts = contacts_.contacts();
  if (std::find(updates_state_.begin(), updates_state_.end(), 1) == updates_state_.end()) return;
  DELASSUS_PETSC(MatMultAdd(delassus_, impulse_, free_velocity_, velocity_));
  const PetscScalar* u = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(velocity_, &u));
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    if (!updates_state_[alpha]) continue;
    const PairBehaviour& behaviour = *behaviours_[alpha];
    InternalVariables& state = contacts[alpha].internal;
    const bool was_bonded = behaviour.bonded(state);
    behaviour.update(contact_step(alpha), *laws_[law_index_[alpha]],
                     {u[kProblemDimension * alpha], u[kProblemDimension * alpha + 1]}, state);
    if (was_bonded && !behaviour.bonded(state)) ++record.broken;
  }
  DELASSUS_PETSC(VecRestoreArrayRead(velocity_, &u));
}

std::vector<ContactKey> MoreauJeanStepper::bond_candidates(double bonding_distance) {
  const InteractionTable& table = *options_.interactions;
  const auto forms_bonds = [&](int phase_a, int phase_b) {
    const PairBehaviour* behaviour = table.get(phase_a, phase_b).behaviour.get();
    return behaviour && behaviour->forms_bonds();
  };
  update_contactor_geometry();
  cell_list_.find_pairs(centres_, radii_, bonding_distance, options_.period, pairs_);
  std::vector<ContactKey> bond_keys;
  for (const DiscPair& pair : pairs_) {
    const Contactor& a = state_.contactors[pair.a];
    const Contactor& b = state_.contactors[pair.b];
    if (a.body != b.body && forms_bonds(a.phase, b.phase))
      bond_keys.push_back({false, pair.a, pair.b, pair.image});
  }
  const auto contactors = static_cast<int>(state_.contactors.size());
  for (int c = 0; c < contactors; ++c)
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
      const Wall wall = wall_at(w, state_.positions);
      if (wall.body == state_.contactors[c].body) continue;
      const double gap = (centres_[c] - wall.point).dot(wall.normal) - radii_[c];
      if (gap <= bonding_distance && forms_bonds(state_.contactors[c].phase, wall.phase))
        bond_keys.push_back({true, c, w, 0});
    }
  return bond_keys;
}

int MoreauJeanStepper::create_bonds(double bonding_distance) {
  if (!options_.interactions)
    throw Error("bonds need an interaction table (MoreauJeanOptions::interactions)");
  if (!(bonding_distance >= 0.0) || !std::isfinite(bonding_distance))
    throw Error("bonding distance " + number(bonding_distance) + " must be finite and >= 0");
  const std::vector<ContactKey> bond_keys = bond_candidates(bonding_distance);
  // Keep the present contacts, add the bonded pairs, then give each new bond its state.
  std::vector<ContactKey> keys;
  for (const PersistentContact& contact : contacts_.contacts()) keys.push_back(contact.key);
  std::vector<ContactKey> merged;
  std::set_union(keys.begin(), keys.end(), bond_keys.begin(), bond_keys.end(),
                 std::back_inserter(merged));
  contacts_.update(merged);
  pattern_valid_ = false;
  int created = 0;
  for (PersistentContact& contact : contacts_.contacts()) {
    const PairBehaviour* behaviour = behaviour_of(contact.key);
    if (!behaviour || behaviour->bonded(contact.internal) ||
        !std::binary_search(bond_keys.begin(), bond_keys.end(), contact.key))
      continue;
    const ContactKey& key = contact.key;
    const double area = options_.interactions->bond_area(
        state_.contactors[key.a].radius, key.against_wall ? 0.0 : state_.contactors[key.b].radius);
    behaviour->bond(current_gap(key), area, contact.internal);
    ++created;
  }
  return created;
}

StepperSnapshot MoreauJeanStepper::snapshot() const {
  StepperSnapshot snapshot;
  snapshot.time = time_;
  snapshot.steps = steps_;
  snapshot.positions = state_.positions;
  snapshot.angles = state_.angles;
  snapshot.velocities = state_.velocities;
  snapshot.kinds = state_.kinds;
  snapshot.imposed = state_.imposed;
  snapshot.gravity = state_.gravity;
  const auto contacts = contacts_.contacts();
  snapshot.contacts.assign(contacts.begin(), contacts.end());
  snapshot.next_contact_id = contacts_.next_id();
  return snapshot;
}

void MoreauJeanStepper::check_snapshot(const StepperSnapshot& snapshot) const {
  const auto bodies = static_cast<std::size_t>(state_.bodies());
  const auto fail = [](const std::string& what) {
    throw Error("cannot restore the time stepper: " + what);
  };
  if (snapshot.positions.size() != bodies || snapshot.angles.size() != bodies ||
      snapshot.velocities.size() != bodies || snapshot.kinds.size() != bodies ||
      snapshot.imposed.size() != bodies)
    fail("the snapshot's body arrays do not have one entry per body (" + std::to_string(bodies) +
         ")");
  if (!std::isfinite(snapshot.time) || snapshot.time < 0.0 || snapshot.steps < 0)
    fail("time " + number(snapshot.time) + " and step " + std::to_string(snapshot.steps) +
         " must be finite and >= 0");
  for (std::size_t k = 0; k < bodies; ++k)
    if (!snapshot.positions[k].allFinite() || !std::isfinite(snapshot.angles[k]) ||
        !snapshot.velocities[k].allFinite() || !snapshot.imposed[k].allFinite())
      fail("body " + std::to_string(k) + " has a non-finite value");
  if (!snapshot.gravity.allFinite()) fail("gravity is not finite");
  const auto contactors = static_cast<int>(state_.contactors.size());
  const auto walls = static_cast<int>(walls_.size());
  for (std::size_t alpha = 0; alpha < snapshot.contacts.size(); ++alpha) {
    const PersistentContact& contact = snapshot.contacts[alpha];
    const ContactKey& key = contact.key;
    const bool known =
        key.a >= 0 && key.a < contactors && key.b >= 0 &&
        (key.against_wall ? key.b < walls && key.image == 0 : key.b < contactors && key.a < key.b);
    if (!known) fail("contact " + std::to_string(alpha) + " names no pair of this scene");
    const PairBehaviour* behaviour = behaviour_of(key);
    const bool finite = std::all_of(contact.internal.begin(), contact.internal.end(),
                                    [](double value) { return std::isfinite(value); });
    if (!contact.impulse.allFinite() || contact.age < 0 || !finite ||
        (behaviour && !behaviour->admissible(contact.internal)))
      fail("contact " + std::to_string(alpha) +
           " has a non-finite or out-of-range impulse, age or internal variable");
  }
}

void MoreauJeanStepper::restore(const StepperSnapshot& snapshot) {
  check_snapshot(snapshot);
  contacts_.restore(snapshot.contacts, snapshot.next_contact_id);
  time_ = snapshot.time;
  steps_ = snapshot.steps;
  state_.positions = snapshot.positions;
  state_.angles = snapshot.angles;
  state_.velocities = snapshot.velocities;
  state_.kinds = snapshot.kinds;
  state_.imposed = snapshot.imposed;
  state_.gravity = snapshot.gravity;
  pattern_valid_ = false;
  kinematics_.clear();
  problem_.reset();
}

StepRecord MoreauJeanStepper::step(ContactSolver& solver) {
  StepRecord record;
  record.step = steps_ + 1;

  auto start = Clock::now();
  detect(record);
  record.seconds_detect = seconds_since(start);

  start = Clock::now();
  assemble(record);
  record.seconds_assemble = seconds_since(start);

  start = Clock::now();
  if (contacts_.size() == 0) {
    problem_.reset();
    record.reason = "NO_CONTACTS";
  } else {
    solve_contacts(solver, record);
    if (options_.interactions) update_internal_variables(record);
  }
  record.seconds_solve = seconds_since(start);

  start = Clock::now();
  advance_bodies();
  if (options_.interactions && contacts_.size() > 0)
    for (std::size_t alpha = 0; alpha < behaviours_.size(); ++alpha)
      record.bonds += behaviours_[alpha] != nullptr &&
                      behaviours_[alpha]->bonded(contacts_.contacts()[alpha].internal);
  time_ += options_.time_step;
  ++steps_;
  record.time = time_;
  record.seconds_update = seconds_since(start);
  return record;
}

void MoreauJeanStepper::solve_contacts(ContactSolver& solver, StepRecord& record) {
  const auto contacts = contacts_.contacts();
  problem_.emplace(kProblemDimension, shared_reference(delassus_), shared_reference(free_velocity_),
                   friction_);
  ContactProblem& problem = *problem_;
  problem.set_factors(factors_);
  if (options_.interactions) problem.set_laws(laws_, law_index_);
  describe_problem(problem, record.step);
  PetscScalar* guess = nullptr;
  DELASSUS_PETSC(VecGetArray(impulse_, &guess));
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const Eigen::Vector2d start_impulse =
        options_.warm_start ? contacts[alpha].impulse : Eigen::Vector2d::Zero();
    guess[kProblemDimension * alpha] = start_impulse.x();
    guess[kProblemDimension * alpha + 1] = start_impulse.y();
  }
  DELASSUS_PETSC(VecRestoreArray(impulse_, &guess));
  solver.set_initial_guess_nonzero(options_.warm_start);
  const SolveSummary summary = solver.solve(problem, impulse_);
  record.solved = true;
  record.reason = std::string(to_string(summary.reason));
  record.iterations = summary.iterations;
  record.error = summary.error;
  if (!summary.usable()) {
    std::string where;
    if (failure_handler_) where = failure_handler_(problem, record.step);
    throw Error("step " + std::to_string(record.step) +
                " (t = " + number(time_ + options_.time_step) + " " + options_.time_unit + ", " +
                std::to_string(record.contacts) +
                " contacts): the contact solve did not converge: reason " + record.reason +
                ", error " + number(summary.error) + " > tolerance " + number(summary.tolerance) +
                " after " + std::to_string(summary.iterations) + " iterations (" +
                summary.strategy + ")" + (where.empty() ? "" : "; " + where));
  }
}

void MoreauJeanStepper::describe_problem(ContactProblem& problem, int step) const {
  const double h = options_.time_step;
  const std::string& unit = options_.time_unit;
  problem.title = "Moreau-Jean step " + std::to_string(step);
  problem.description = "2D contact problem of step " + std::to_string(step) +
                        " (t = " + number(time_) + " " + unit + " to " + number(time_ + h) + " " +
                        unit + ", h = " + number(h) + " " + unit +
                        ", theta = " + number(options_.theta) + ", " +
                        std::to_string(contacts_.size()) + " contacts), " + options_.unit_system;
}

void MoreauJeanStepper::advance_bodies() {
  const double h = options_.time_step;
  const double theta = options_.theta;
  const auto contacts = contacts_.contacts();
  const int bodies = state_.bodies();
  // Hᵀ r per body: R_a += H_aᵀ r, R_b −= H_bᵀ r.
  body_impulses_.assign(bodies, DiscVector::Zero());
  if (!contacts.empty()) {
    const PetscScalar* r = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(impulse_, &r));
    for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
      const Eigen::Vector2d impulse(r[kProblemDimension * alpha], r[kProblemDimension * alpha + 1]);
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
}

}  // namespace delassus
