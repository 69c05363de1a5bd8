#pragma once
// The state of a 2D scene of rigid discs for time stepping (DESIGN.md data flow: "scene state
// (q, v, body kinds)"): per body its constants (Disc), its configuration q = (x, y, φ), its
// velocity v = (v_x, v_y, ω), and per dof how it is driven:
//   - free:             moves under gravity, contact impulses and nothing else;
//   - blocked:          v = 0 at all times (the dof has infinite mass);
//   - imposed velocity: v = the imposed value at all times (a driver absorbs the reaction);
//   - imposed force:    free, plus the imposed value as an extra constant force (or torque).
// A blocked or driven dof has M⁻¹ = 0 for contacts (effective_inverse_mass), so W and the
// velocity update see it as infinitely heavy, and its free velocity is the prescribed one.
//
// Gravity acts on the translational dofs of every free or force-driven dof, through m g.

#include "assembly/disc.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace delassus {

enum class DofKind { free, blocked, imposed_velocity, imposed_force };

using DofKinds = std::array<DofKind, kDiscDofs>;
inline constexpr DofKinds kFreeDofs = {DofKind::free, DofKind::free, DofKind::free};

struct BodyState {
  std::vector<Disc> discs;
  std::vector<Eigen::Vector2d> positions;  // centre (x, y)
  std::vector<double> angles;              // rotation φ about +e_z, radians
  std::vector<DiscVector> velocities;      // (v_x, v_y, ω)
  std::vector<DofKinds> kinds;
  // Per dof: the velocity of an imposed-velocity dof, the force of an imposed-force dof;
  // ignored for free and blocked dofs.
  std::vector<DiscVector> imposed;
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  // acceleration, m/s²

  int bodies() const { return static_cast<int>(discs.size()); }

  // Appends a free disc at rest or moving; returns its index.
  int add_disc(const Disc& disc, const Eigen::Vector2d& position,
               const DiscVector& velocity = DiscVector::Zero(), double angle = 0.0);

  // Throws Error naming the first defect: arrays of different lengths, non-finite values,
  // a disc without positive mass.
  void validate() const;
};

// Diagonal of M⁻¹ of body k with the driven and blocked dofs at 0.
DiscVector effective_inverse_mass(const BodyState& state, int body);

// External force on body k: gravity on its free and force-driven translational dofs, plus the
// imposed forces; zero on blocked and velocity-driven dofs.
DiscVector external_force(const BodyState& state, int body);

// v_free = v + h M⁻¹ F_ext on free and force-driven dofs; the imposed value on velocity-driven
// dofs; 0 on blocked dofs (the "free velocity" of the θ-method, F_ext constant over a step).
DiscVector free_velocity(const BodyState& state, int body, double time_step);

// Total linear momentum Σ m v of the bodies (for momentum checks).
Eigen::Vector2d linear_momentum(const BodyState& state);

}  // namespace delassus
