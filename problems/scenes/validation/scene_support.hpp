#pragma once
// What the validation scenes share: range checks that name the option of the parameter, and the
// stepper options of a scene's stepping.

#include "assembly/disc.hpp"
#include "assembly/moreau_jean.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <string>

namespace delassus::scene {

// The alert distance of the scenes whose contacts are closed from the start and barely move
// (incline, column, bond), over the disc radius: enough to keep them in the set, too little to
// catch a contact that would not touch within the step.
inline constexpr double kRestingAlertRatio = 1e-3;

// Throws Error "option -NAME: value V is not allowed; must be WHAT" unless `ok`.
void require(bool ok, const std::string& option, double value, const std::string& what);

// -steps ≥ 1, -dt positive and finite, -theta in [0, 1].
void check_stepping(const SceneStepping& stepping);

// A homogeneous disc, its three parameters checked as options -<prefix>_radius, _density, _depth.
Disc checked_disc(const std::string& prefix, double radius, double density, double depth);

MoreauJeanOptions stepper_options(const SceneStepping& stepping, double alert_distance,
                                  double friction);

}  // namespace delassus::scene
