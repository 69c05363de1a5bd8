#pragma once
// Frame, gap and velocity map of one 2D contact (DESIGN.md data flow: "local frames, gaps").
//
// Conventions every law and strategy relies on:
//  - body a is a disc; body b is a disc or a fixed wall;
//  - n is the unit normal pointing from b towards a, t = n rotated by +90° = (−n_y, n_x);
//  - the gap g is the distance between the two surfaces along n, ‖x_a − x_b‖ − R_a − R_b for two
//    discs, so g < 0 is an overlap;
//  - u = (u_n, u_t) = H_a v_a − H_b v_b is the velocity of a relative to b at the contact point
//    x_c, so u_n > 0 separates; a material point x of a body moves at v + ω e_z × (x − x_body).
// x_c is the midpoint of the two surface points: a and b play symmetric roles, a touching
// contact (g = 0) has its point on both surfaces, and the lever arms are R_a + g/2, R_b + g/2.
//
// Positions are arguments, not state, so the θ-method can ask for frames at q + (1 − θ) h v.

#include "assembly/disc.hpp"

#include <Eigen/Core>

namespace delassus {

// A plane (a line in 2D). The free side is {x : (x − point)·normal ≥ 0}; `normal` must be a
// unit vector. A fixed wall has no dofs. A wall may instead be carried by a rigid body (a flat
// first body, e.g. a loaded platen): it translates with the body, `point` is then its offset
// from the body's centre, and the body's rotation must be blocked (the plane does not turn).
struct Wall {
  // How far from 1 the squared norm of a unit normal may be.
  static constexpr double kUnitNormalTolerance = 1e-12;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();
  int body = -1;  // the carrying body, or −1 for a fixed wall
  int phase = 0;  // selects the interaction laws (assembly/interaction_table.hpp)
};

// One body's block of H: rows (n, t), columns the body's dofs (v_x, v_y, ω).
using ContactJacobianBlock = Eigen::Matrix<double, 2, kDiscDofs>;

struct ContactKinematics {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();            // n, from b towards a
  Eigen::Vector2d tangent = -Eigen::Vector2d::UnitX();          // t = (−n_y, n_x)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();              // x_c
  double gap = 0.0;                                             // g
  ContactJacobianBlock block_a = ContactJacobianBlock::Zero();  // H_a
  ContactJacobianBlock block_b = ContactJacobianBlock::Zero();  // H_b; zero against a wall
};

// t = n rotated by +90°.
inline Eigen::Vector2d contact_tangent(const Eigen::Vector2d& normal) {
  return {-normal.y(), normal.x()};
}

// The block mapping a body's (v_x, v_y, ω) to the velocity of its material point at x_c,
// projected on (n, t); `lever_arm` is x_c − x_body.
ContactJacobianBlock contact_jacobian_block(const Eigen::Vector2d& normal,
                                            const Eigen::Vector2d& lever_arm);

// Disc a against disc b. Throws Error when the centres coincide (no normal).
ContactKinematics disc_disc_kinematics(const Eigen::Vector2d& centre_a, double radius_a,
                                       const Eigen::Vector2d& centre_b, double radius_b);

// Disc a against a fixed wall (body b, no dofs). Throws Error when the wall's normal is not unit.
ContactKinematics disc_wall_kinematics(const Eigen::Vector2d& centre_a, double radius_a,
                                       const Wall& wall);

}  // namespace delassus
