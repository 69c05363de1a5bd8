#include "laws/interaction_law.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace delassus {

InteractionLaw::InteractionLaw(int dimension) : dimension_(dimension) {
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("interaction law dimension " + std::to_string(dimension) +
                                " is not allowed; must be 2 or 3");
}

void InteractionLaw::check_friction_coefficient(double mu) const {
  if (!(mu >= 0.0) || !std::isfinite(mu))
    throw std::invalid_argument("friction coefficient mu = " + std::to_string(mu) + " of law " +
                                std::string(name()) + " is not allowed; must be finite and >= 0");
}

void InteractionLaw::check_friction_coefficient_equals(double mu, double parameter) const {
  InteractionLaw::check_friction_coefficient(mu);
  if (mu != parameter)
    throw std::invalid_argument(
        "friction coefficient mu = " + std::to_string(mu) + " of law " + std::string(name()) +
        " is not allowed; must equal the law's parameter friction = " + std::to_string(parameter));
}

}  // namespace delassus
