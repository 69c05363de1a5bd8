#pragma once
// A rigid disc of the 2D model: in the plane it is a disc of radius R, out of the plane a
// cylinder of depth t (DESIGN.md, "Units of the wear case"), so its mass and inertia are those
// of the 3D body and impulses are in N·s. Its velocity has 3 dofs, (v_x, v_y, ω) with ω about
// +e_z; in a scene, disc k owns the dofs kDiscDofs·k + {0, 1, 2}.
//
// Only the constants of a body live here; its position and velocity are scene state, passed
// separately, so the same Disc serves every time step.

#include <Eigen/Core>

namespace delassus {

inline constexpr int kDiscDofs = 3;
// A vector on the dofs of one disc: a velocity (v_x, v_y, ω) or a force (F_x, F_y, torque).
using DiscVector = Eigen::Matrix<double, kDiscDofs, 1>;

struct Disc {
  double radius = 0.0;
  double mass = 0.0;               // m = ρ π R² t
  double moment_of_inertia = 0.0;  // I = m R² / 2, about the centre, out-of-plane axis

  // The diagonal of M⁻¹ on (v_x, v_y, ω).
  DiscVector inverse_mass() const { return {1.0 / mass, 1.0 / mass, 1.0 / moment_of_inertia}; }
};

// A homogeneous disc. Throws Error unless radius, density and depth are positive and finite.
Disc make_disc(double radius, double density, double depth);

}  // namespace delassus
