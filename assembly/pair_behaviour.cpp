#include "assembly/pair_behaviour.hpp"

namespace delassus {

Eigen::Vector2d ContactStep::start_velocity() const {
  Eigen::Vector2d velocity = jacobian->block_a * velocities[jacobian->body_a];
  if (jacobian->body_b != kFixedBody) velocity -= jacobian->block_b * velocities[jacobian->body_b];
  return velocity;
}

void PairBehaviour::update(const ContactStep&, const InteractionLaw&, const Eigen::Vector2d&,
                           std::span<double>) const {}

bool PairBehaviour::bonded(std::span<const double>) const {
  return false;
}

void PairBehaviour::bond(double, double, std::span<double>) const {}

bool PairBehaviour::admissible(std::span<const double>) const {
  return true;
}

}  // namespace delassus
