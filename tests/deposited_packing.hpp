#pragma once
// A stepper on a packing at rest as deposited, in a box (floor and side walls), under gravity:
// the shared set-up of the tests that step a dense packing.

#include "assembly/moreau_jean.hpp"
#include "problems/scenes/disc_packing.hpp"

namespace delassus::testing {

inline MoreauJeanStepper deposited_packing_stepper(const DiscPackingParameters& parameters,
                                                   bool matrix_free_delassus = false) {
  const DiscPacking packing = generate_disc_packing(parameters);
  BodyState state;
  state.gravity = {0.0, -parameters.gravity};
  for (std::size_t k = 0; k < packing.discs.size(); ++k)
    state.add_disc(packing.discs[k], packing.centres[k]);
  MoreauJeanOptions options;
  options.time_step = parameters.time_step;
  options.alert_distance = packing.alert_distance;
  options.friction = options.wall_friction = parameters.friction;
  options.matrix_free_delassus = matrix_free_delassus;
  return MoreauJeanStepper(std::move(state), packing.walls, options);
}

}  // namespace delassus::testing
