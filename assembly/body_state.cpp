#include "assembly/body_state.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <string>

namespace delassus {

int BodyState::add_disc(const Disc& disc, const Eigen::Vector2d& position,
                        const DiscVector& velocity, double angle) {
  discs.push_back(disc);
  positions.push_back(position);
  angles.push_back(angle);
  velocities.push_back(velocity);
  kinds.push_back(kFreeDofs);
  imposed.push_back(DiscVector::Zero());
  return bodies() - 1;
}

void BodyState::validate() const {
  const std::size_t n = discs.size();
  if (positions.size() != n || angles.size() != n || velocities.size() != n || kinds.size() != n ||
      imposed.size() != n)
    throw Error("a body state has " + std::to_string(n) + " discs but " +
                std::to_string(positions.size()) + " positions, " + std::to_string(angles.size()) +
                " angles, " + std::to_string(velocities.size()) + " velocities, " +
                std::to_string(kinds.size()) + " dof kinds and " + std::to_string(imposed.size()) +
                " imposed values");
  if (!gravity.allFinite()) throw Error("gravity must be finite");
  for (std::size_t k = 0; k < n; ++k) {
    const Disc& disc = discs[k];
    if (!(disc.radius > 0.0) || !(disc.mass > 0.0) || !(disc.moment_of_inertia > 0.0) ||
        !std::isfinite(disc.radius + disc.mass + disc.moment_of_inertia))
      throw Error("body " + std::to_string(k) +
                  " needs a positive finite radius, mass and moment of inertia");
    if (!positions[k].allFinite() || !std::isfinite(angles[k]) || !velocities[k].allFinite() ||
        !imposed[k].allFinite())
      throw Error("body " + std::to_string(k) + " has a non-finite position, angle or velocity");
  }
}

DiscVector effective_inverse_mass(const BodyState& state, int body) {
  DiscVector inverse = state.discs[body].inverse_mass();
  for (int dof = 0; dof < kDiscDofs; ++dof) {
    const DofKind kind = state.kinds[body][dof];
    if (kind == DofKind::blocked || kind == DofKind::imposed_velocity) inverse[dof] = 0.0;
  }
  return inverse;
}

DiscVector external_force(const BodyState& state, int body) {
  const Disc& disc = state.discs[body];
  DiscVector force(disc.mass * state.gravity.x(), disc.mass * state.gravity.y(), 0.0);
  for (int dof = 0; dof < kDiscDofs; ++dof) {
    switch (state.kinds[body][dof]) {
      case DofKind::free:
        break;
      case DofKind::imposed_force:
        force[dof] += state.imposed[body][dof];
        break;
      case DofKind::blocked:
      case DofKind::imposed_velocity:
        force[dof] = 0.0;
        break;
    }
  }
  return force;
}

DiscVector free_velocity(const BodyState& state, int body, double time_step) {
  const DiscVector inverse = state.discs[body].inverse_mass();
  const DiscVector force = external_force(state, body);
  DiscVector velocity;
  for (int dof = 0; dof < kDiscDofs; ++dof) {
    switch (state.kinds[body][dof]) {
      case DofKind::free:
      case DofKind::imposed_force:
        velocity[dof] = state.velocities[body][dof] + time_step * inverse[dof] * force[dof];
        break;
      case DofKind::blocked:
        velocity[dof] = 0.0;
        break;
      case DofKind::imposed_velocity:
        velocity[dof] = state.imposed[body][dof];
        break;
    }
  }
  return velocity;
}

Eigen::Vector2d linear_momentum(const BodyState& state) {
  Eigen::Vector2d momentum = Eigen::Vector2d::Zero();
  for (int k = 0; k < state.bodies(); ++k)
    momentum += state.discs[k].mass * state.velocities[k].head<2>();
  return momentum;
}

}  // namespace delassus
