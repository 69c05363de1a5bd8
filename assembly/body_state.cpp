#include "assembly/body_state.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <string>

namespace delassus {

int BodyState::add_disc(const Disc& disc, const Eigen::Vector2d& position,
                        const DiscVector& velocity, double angle) {
  rigid_bodies.push_back({disc.mass, disc.moment_of_inertia});
  contactors.push_back({bodies() - 1, disc.radius, Eigen::Vector2d::Zero()});
  positions.push_back(position);
  angles.push_back(angle);
  velocities.push_back(velocity);
  kinds.push_back(kFreeDofs);
  imposed.push_back(DiscVector::Zero());
  return bodies() - 1;
}

int BodyState::add_clump(const std::vector<Disc>& parts,
                         const std::vector<Eigen::Vector2d>& centres) {
  if (parts.empty() || parts.size() != centres.size())
    throw Error("a clump needs one centre per disc and at least one disc; got " +
                std::to_string(parts.size()) + " discs and " + std::to_string(centres.size()) +
                " centres");
  double mass = 0.0;
  Eigen::Vector2d centre_of_mass = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    mass += parts[i].mass;
    centre_of_mass += parts[i].mass * centres[i];
  }
  centre_of_mass /= mass;
  // Parallel axes: I = Σ (I_i + m_i ‖x_i − x_G‖²).
  double inertia = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i)
    inertia +=
        parts[i].moment_of_inertia + parts[i].mass * (centres[i] - centre_of_mass).squaredNorm();
  rigid_bodies.push_back({mass, inertia});
  const int body = bodies() - 1;
  for (std::size_t i = 0; i < parts.size(); ++i)
    contactors.push_back({body, parts[i].radius, centres[i] - centre_of_mass});
  positions.push_back(centre_of_mass);
  angles.push_back(0.0);
  velocities.push_back(DiscVector::Zero());
  kinds.push_back(kFreeDofs);
  imposed.push_back(DiscVector::Zero());
  return body;
}

int BodyState::add_body(const RigidBody& body, const Eigen::Vector2d& position) {
  rigid_bodies.push_back(body);
  positions.push_back(position);
  angles.push_back(0.0);
  velocities.push_back(DiscVector::Zero());
  kinds.push_back(kFreeDofs);
  imposed.push_back(DiscVector::Zero());
  return bodies() - 1;
}

Eigen::Vector2d rotated(const Eigen::Vector2d& vector, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * vector.x() - s * vector.y(), s * vector.x() + c * vector.y()};
}

Eigen::Vector2d BodyState::contactor_centre(int contactor) const {
  const Contactor& part = contactors[contactor];
  if (part.offset.isZero()) return positions[part.body];
  return positions[part.body] + rotated(part.offset, angles[part.body]);
}

bool is_immobile(const BodyState& state, int body) {
  for (const DofKind kind : state.kinds[body])
    if (kind == DofKind::free || kind == DofKind::imposed_force) return false;
  return true;
}

void BodyState::validate() const {
  const std::size_t n = rigid_bodies.size();
  if (positions.size() != n || angles.size() != n || velocities.size() != n || kinds.size() != n ||
      imposed.size() != n)
    throw Error("a body state has " + std::to_string(n) + " bodies but " +
                std::to_string(positions.size()) + " positions, " + std::to_string(angles.size()) +
                " angles, " + std::to_string(velocities.size()) + " velocities, " +
                std::to_string(kinds.size()) + " dof kinds and " + std::to_string(imposed.size()) +
                " imposed values");
  if (!gravity.allFinite()) throw Error("gravity must be finite");
  for (std::size_t c = 0; c < contactors.size(); ++c) {
    const Contactor& part = contactors[c];
    if (part.body < 0 || static_cast<std::size_t>(part.body) >= n)
      throw Error("contactor " + std::to_string(c) + " belongs to body " +
                  std::to_string(part.body) + ", not one of the " + std::to_string(n) + " bodies");
    if (!(part.radius > 0.0) || !std::isfinite(part.radius) || !part.offset.allFinite())
      throw Error("contactor " + std::to_string(c) + " needs a positive finite radius and offset");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const RigidBody& body = rigid_bodies[k];
    if (!(body.mass > 0.0) || !(body.moment_of_inertia > 0.0) ||
        !std::isfinite(body.mass + body.moment_of_inertia))
      throw Error("body " + std::to_string(k) +
                  " needs a positive finite mass and moment of inertia");
    if (!positions[k].allFinite() || !std::isfinite(angles[k]) || !velocities[k].allFinite() ||
        !imposed[k].allFinite())
      throw Error("body " + std::to_string(k) + " has a non-finite position, angle or velocity");
  }
}

DiscVector effective_inverse_mass(const BodyState& state, int body) {
  DiscVector inverse = state.rigid_bodies[body].inverse_mass();
  for (int dof = 0; dof < kDiscDofs; ++dof) {
    const DofKind kind = state.kinds[body][dof];
    if (kind == DofKind::blocked || kind == DofKind::imposed_velocity) inverse[dof] = 0.0;
  }
  return inverse;
}

DiscVector external_force(const BodyState& state, int body) {
  const double mass = state.rigid_bodies[body].mass;
  DiscVector force(mass * state.gravity.x(), mass * state.gravity.y(), 0.0);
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
  const DiscVector inverse = state.rigid_bodies[body].inverse_mass();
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
    momentum += state.rigid_bodies[k].mass * state.velocities[k].head<2>();
  return momentum;
}

}  // namespace delassus
