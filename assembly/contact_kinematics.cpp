#include "assembly/contact_kinematics.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <string>

namespace delassus {

namespace {

// The z component of a × b.
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

ContactJacobianBlock contact_jacobian_block(const Eigen::Vector2d& normal,
                                            const Eigen::Vector2d& lever_arm) {
  // (ω e_z × r)·d = ω (r × d) for a direction d in the plane.
  const Eigen::Vector2d tangent = contact_tangent(normal);
  ContactJacobianBlock block;
  block << normal.x(), normal.y(), cross(lever_arm, normal),  //
      tangent.x(), tangent.y(), cross(lever_arm, tangent);
  return block;
}

ContactKinematics disc_disc_kinematics(const Eigen::Vector2d& centre_a, double radius_a,
                                       const Eigen::Vector2d& centre_b, double radius_b) {
  const Eigen::Vector2d separation = centre_a - centre_b;
  const double distance = separation.norm();
  if (!(distance > 0.0))
    throw Error("two discs with the same centre (" + std::to_string(centre_a.x()) + ", " +
                std::to_string(centre_a.y()) + ") have no contact normal");
  ContactKinematics contact;
  contact.normal = separation / distance;
  contact.tangent = contact_tangent(contact.normal);
  contact.gap = distance - radius_a - radius_b;
  // Midpoint of the surface points x_a − R_a n and x_b + R_b n.
  contact.point = centre_a - (radius_a + 0.5 * contact.gap) * contact.normal;
  contact.block_a = contact_jacobian_block(contact.normal, contact.point - centre_a);
  contact.block_b = contact_jacobian_block(contact.normal, contact.point - centre_b);
  return contact;
}

ContactKinematics disc_wall_kinematics(const Eigen::Vector2d& centre_a, double radius_a,
                                       const Wall& wall) {
  if (!(std::abs(wall.normal.squaredNorm() - 1.0) <= Wall::kUnitNormalTolerance))
    throw Error("a wall's normal must be a unit vector; it has length " +
                std::to_string(wall.normal.norm()));
  ContactKinematics contact;
  contact.normal = wall.normal;
  contact.tangent = contact_tangent(contact.normal);
  contact.gap = (centre_a - wall.point).dot(wall.normal) - radius_a;
  contact.point = centre_a - (radius_a + 0.5 * contact.gap) * contact.normal;
  contact.block_a = contact_jacobian_block(contact.normal, contact.point - centre_a);
  return contact;
}

}  // namespace delassus
