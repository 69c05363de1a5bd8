#include "problems/scenes/validation/scene_support.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>

namespace delassus {

SceneObserver recording_observer(std::vector<StepRecord>& records) {
  SceneObserver observer;
  observer.stepped = [&records](const MoreauJeanStepper&, const StepRecord& record) {
    records.push_back(record);
  };
  return observer;
}

void accumulate(RunTotals& totals, const StepRecord& record) {
  ++totals.steps;
  totals.iterations += record.iterations;
  if (record.solved) totals.max_error = std::max(totals.max_error, record.error);
  totals.seconds_detect += record.seconds_detect;
  totals.seconds_assemble += record.seconds_assemble;
  totals.seconds_solve += record.seconds_solve;
  totals.seconds_update += record.seconds_update;
}

namespace scene {

void require(bool ok, const std::string& option, double value, const std::string& what) {
  if (ok) return;
  char text[64];
  std::snprintf(text, sizeof text, "%g", value);
  throw Error("option " + option + ": value " + text + " is not allowed; must be " + what);
}

void check_stepping(const SceneStepping& stepping) {
  require(stepping.steps >= 1, "-steps", stepping.steps, ">= 1");
  require(stepping.time_step > 0.0 && std::isfinite(stepping.time_step), "-dt", stepping.time_step,
          "positive and finite");
  require(stepping.theta >= 0.0 && stepping.theta <= 1.0, "-theta", stepping.theta, "in [0, 1]");
}

Disc checked_disc(const std::string& prefix, double radius, double density, double depth) {
  const auto positive = [](double value) { return value > 0.0 && std::isfinite(value); };
  require(positive(radius), "-" + prefix + "_radius", radius, "positive and finite");
  require(positive(density), "-" + prefix + "_density", density, "positive and finite");
  require(positive(depth), "-" + prefix + "_depth", depth, "positive and finite");
  return make_disc(radius, density, depth);
}

MoreauJeanOptions stepper_options(const SceneStepping& stepping, double alert_distance,
                                  double friction) {
  MoreauJeanOptions options;
  options.time_step = stepping.time_step;
  options.theta = stepping.theta;
  options.matrix_free_delassus = stepping.matrix_free_delassus;
  options.alert_distance = alert_distance;
  options.friction = friction;
  options.wall_friction = friction;
  return options;
}

}  // namespace scene
}  // namespace delassus
