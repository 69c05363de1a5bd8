#include "assembly/interaction_table.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace delassus {

InteractionTable::InteractionTable(int phases, double depth, PairInteraction default_pair)
    : phases_(phases), depth_(depth) {
  if (phases < 1)
    throw Error("an interaction table needs at least one phase; got " + std::to_string(phases));
  if (!(depth > 0.0) || !std::isfinite(depth))
    throw Error("the depth of an interaction table must be positive and finite; got " +
                std::to_string(depth));
  pairs_.assign(static_cast<std::size_t>(phases) * phases, default_pair);
}

void InteractionTable::set(int phase_a, int phase_b, const PairInteraction& interaction) {
  // snprintf, not operator+ on a literal: GCC 12 warns falsely (-Wrestrict, its bug 105329).
  char pair[64];
  std::snprintf(pair, sizeof pair, "(%d, %d)", phase_a, phase_b);
  if (phase_a < 0 || phase_b < 0 || phase_a >= phases_ || phase_b >= phases_)
    throw Error(std::string("interaction of phases ") + pair + ": phases are 0 to " +
                std::to_string(phases_ - 1));
  try {
    if (!(interaction.friction >= 0.0) || !std::isfinite(interaction.friction))
      throw std::invalid_argument("friction = " + std::to_string(interaction.friction) +
                                  " is not allowed; must be finite and >= 0");
    if (interaction.behaviour) {
      interaction.behaviour->validate();
      if (interaction.behaviour->internal_variables() > kMaxInternalVariables)
        throw std::invalid_argument(std::string(interaction.behaviour->name()) + " needs " +
                                    std::to_string(interaction.behaviour->internal_variables()) +
                                    " internal variables; a contact has " +
                                    std::to_string(kMaxInternalVariables));
    }
  } catch (const std::invalid_argument& refused) {
    throw Error(std::string("interaction of phases ") + pair + ": " + refused.what());
  }
  pairs_[index(phase_a, phase_b)] = interaction;
  pairs_[index(phase_b, phase_a)] = interaction;
}

double InteractionTable::bond_area(double radius_a, double radius_b) const {
  if (radius_b == 0.0) return depth_ * radius_a;
  return depth_ * radius_a * radius_b / (radius_a + radius_b);
}

}  // namespace delassus
