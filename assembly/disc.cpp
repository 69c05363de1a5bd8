#include "assembly/disc.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace delassus {

Disc make_disc(double radius, double density, double depth) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!positive(radius) || !positive(density) || !positive(depth))
    throw Error("a disc needs a positive finite radius, density and depth; got R = " +
                std::to_string(radius) + ", rho = " + std::to_string(density) +
                ", t = " + std::to_string(depth));
  Disc disc;
  disc.radius = radius;
  disc.mass = density * std::numbers::pi * radius * radius * depth;
  disc.moment_of_inertia = 0.5 * disc.mass * radius * radius;
  return disc;
}

}  // namespace delassus
