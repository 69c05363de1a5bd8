#pragma once
// The state of a 2D scene of rigid bodies for time stepping (DESIGN.md data flow: "scene state
// (q, v, body kinds)"): per body its mass properties (RigidBody), its configuration
// q = (x, y, φ) with (x, y) its centre of mass, its velocity v = (v_x, v_y, ω), and per dof how
// it is driven:
//   - free:             moves under gravity, contact impulses and nothing else;
//   - blocked:          v = 0 at all times (the dof has infinite mass);
//   - imposed velocity: v = the imposed value at all times (a driver absorbs the reaction);
//   - imposed force:    free, plus the imposed value as an extra constant force (or torque).
// A blocked or driven dof has M⁻¹ = 0 for contacts (effective_inverse_mass), so W and the
// velocity update see it as infinitely heavy, and its free velocity is the prescribed one.
//
// Gravity acts on the translational dofs of every free or force-driven dof, through m g.
//
// Bodies touch through contactors, discs fixed in a body's frame. A disc is a body with one
// contactor at its centre; a clump (the paper's rough first bodies, LMGC90's "clusters") is one
// rigid body with several: its mass and inertia are the sum of its discs' (parallel axes), its
// centre their centre of mass, and each disc a contactor at its offset from that centre. The
// discs of a clump may overlap; they never contact each other.

#include "assembly/disc.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace delassus {

enum class DofKind { free, blocked, imposed_velocity, imposed_force };

using DofKinds = std::array<DofKind, kDiscDofs>;
inline constexpr DofKinds kFreeDofs = {DofKind::free, DofKind::free, DofKind::free};

// Mass properties of one rigid body.
struct RigidBody {
  double mass = 0.0;
  double moment_of_inertia = 0.0;  // about the centre of mass, out-of-plane axis
  DiscVector inverse_mass() const { return {1.0 / mass, 1.0 / mass, 1.0 / moment_of_inertia}; }
};

// A disc of a body's surface: its radius and its centre in the body's frame (the offset from
// the body's centre of mass at φ = 0).
struct Contactor {
  int body = 0;
  double radius = 0.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  int phase = 0;  // selects the interaction laws (assembly/interaction_table.hpp)
};

struct BodyState {
  std::vector<RigidBody> rigid_bodies;
  std::vector<Contactor> contactors;       // detection and contacts index these
  std::vector<Eigen::Vector2d> positions;  // centre (x, y)
  std::vector<double> angles;              // rotation φ about +e_z, radians
  std::vector<DiscVector> velocities;      // (v_x, v_y, ω)
  std::vector<DofKinds> kinds;
  // Per dof: the velocity of an imposed-velocity dof, the force of an imposed-force dof;
  // ignored for free and blocked dofs.
  std::vector<DiscVector> imposed;
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  // acceleration, m/s²

  int bodies() const { return static_cast<int>(rigid_bodies.size()); }

  // Appends a free disc (one body, one contactor at its centre), at rest or moving; returns the
  // body's index. In a scene made only of add_disc calls, contactor k is body k.
  int add_disc(const Disc& disc, const Eigen::Vector2d& position,
               const DiscVector& velocity = DiscVector::Zero(), double angle = 0.0);

  // Appends a free clump of `parts` centred (in the world frame, at φ = 0) at `centres`, at
  // rest; returns the body's index. Its contactors are appended in the order of `parts`.
  // Throws Error when the lists are empty or of different lengths.
  int add_clump(const std::vector<Disc>& parts, const std::vector<Eigen::Vector2d>& centres);

  // Appends a free body without contactors (e.g. the carrier of a wall), at rest; returns its
  // index.
  int add_body(const RigidBody& body, const Eigen::Vector2d& position);

  // Centre of contactor c in the world frame at the body's current position and angle.
  Eigen::Vector2d contactor_centre(int contactor) const;

  // Throws Error naming the first defect: arrays of different lengths, non-finite values,
  // a body without positive mass and inertia, a contactor of no body or without a radius.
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

// Whether every dof of body k is blocked or velocity-driven: no impulse can change its motion.
bool is_immobile(const BodyState& state, int body);

// The rotation by φ of a vector of a body's frame.
Eigen::Vector2d rotated(const Eigen::Vector2d& vector, double angle);

// Total linear momentum Σ m v of the bodies (for momentum checks).
Eigen::Vector2d linear_momentum(const BodyState& state);

}  // namespace delassus
