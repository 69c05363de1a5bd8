#pragma once
// Checks shared by the tests of the 2D laws.

#include "laws/interaction_law.hpp"

#include <Eigen/Dense>

#include <algorithm>

namespace delassus::testing {

// Relative natural-map residual of (r, u = W r + q) for a 2D law, scaled by
// max(‖q‖, ‖r‖, ‖u‖, 1).
inline double relative_residual(const InteractionLaw& law, const Eigen::Matrix2d& w,
                                const Eigen::Vector2d& q, const Eigen::Vector2d& r, double mu) {
  const Eigen::Vector2d u = w * r + q;
  Eigen::Vector2d f;
  law.natural_map_residual(r.data(), u.data(), mu, f.data());
  return f.norm() / std::max({q.norm(), r.norm(), u.norm(), 1.0});
}

}  // namespace delassus::testing
