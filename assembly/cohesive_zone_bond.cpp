#include "assembly/cohesive_zone_bond.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace delassus {

namespace {

// The slots of the internal variables (the header's table).
enum BondVariable : int { kAdhesion, kInitialGap, kTangentialJump, kArea, kBondedAtStart, kCount };

}  // namespace

CohesiveBond bond_of(const PersistentContact& contact) {
  const InternalVariables& state = contact.internal;
  return {state[kAdhesion], state[kInitialGap], state[kTangentialJump], state[kArea],
          state[kBondedAtStart] != 0.0};
}

CohesiveZoneBond::CohesiveZoneBond(const CohesiveZoneParameters& parameters,
                                   std::shared_ptr<const PairBehaviour> unbonded)
    : parameters_(parameters), unbonded_(std::move(unbonded)) {}

int CohesiveZoneBond::internal_variables() const {
  return kCount + (unbonded_ ? unbonded_->internal_variables() : 0);
}

void CohesiveZoneBond::validate() const {
  parameters_.validate();
  if (unbonded_) unbonded_->validate();
}

std::optional<LawChoice> CohesiveZoneBond::choose(const ContactStep& contact,
                                                  std::span<const double> state) const {
  if (!bonded(state))
    return unbonded_ ? unbonded_->choose(contact, state.subspan(kCount)) : std::nullopt;
  const double h = contact.time_step;
  const double theta = contact.theta;
  const double gap = contact.gap;
  const Eigen::Vector2d start_velocity = contact.start_velocity();
  CohesiveBondStep step;
  step.adhesion = state[kAdhesion];
  step.area = state[kArea];
  step.predicted_jump = {gap - state[kInitialGap] - theta * std::max(gap, 0.0),
                         state[kTangentialJump] + (1.0 - theta) * h * start_velocity.y()};
  step.jump_rate = theta * h;
  step.time_step = h;
  return LawChoice{std::make_shared<const CohesiveZoneLaw2D>(parameters_, step),
                   parameters_.friction, true};
}

void CohesiveZoneBond::update(const ContactStep& contact, const InteractionLaw& law,
                              const Eigen::Vector2d& velocity, std::span<double> state) const {
  // The state is still the one choose() saw: bonded, the law is the bond's.
  if (!bonded(state)) {
    if (unbonded_) unbonded_->update(contact, law, velocity, state.subspan(kCount));
    return;
  }
  const auto& bond_law = static_cast<const CohesiveZoneLaw2D&>(law);
  const Eigen::Vector2d jump = bond_law.jump_at_end(velocity);
  state[kTangentialJump] = jump.y();
  state[kAdhesion] =
      updated_adhesion(bond_law.parameters(), state[kAdhesion], jump, contact.time_step);
}

bool CohesiveZoneBond::bonded(std::span<const double> state) const {
  return state[kAdhesion] > 0.0;
}

void CohesiveZoneBond::bond(double gap, double area, std::span<double> state) const {
  state[kAdhesion] = 1.0;
  state[kInitialGap] = gap;
  state[kTangentialJump] = 0.0;
  state[kArea] = area;
  state[kBondedAtStart] = 1.0;
}

bool CohesiveZoneBond::admissible(std::span<const double> state) const {
  const double flag = state[kBondedAtStart];
  return state[kAdhesion] >= 0.0 && state[kAdhesion] <= 1.0 && state[kArea] >= 0.0 &&
         (flag == 0.0 || flag == 1.0) &&
         (!unbonded_ || unbonded_->admissible(state.subspan(kCount)));
}

std::shared_ptr<const PairBehaviour> cohesive_zone_bond(
    const CohesiveZoneParameters& parameters, std::shared_ptr<const PairBehaviour> unbonded) {
  return std::make_shared<const CohesiveZoneBond>(parameters, std::move(unbonded));
}

}  // namespace delassus
