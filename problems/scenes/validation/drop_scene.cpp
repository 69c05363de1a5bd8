// (a) A disc dropped on a fixed floor (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/scene.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace delassus {

DropResult run_drop_scene(const DropParameters& parameters, ContactSolver& solver,
                          const SceneObserver& observer) {
  scene::check_stepping(parameters.stepping);
  const Disc disc =
      scene::checked_disc("drop", parameters.radius, parameters.density, parameters.depth);
  scene::require(parameters.height >= 0.0 && std::isfinite(parameters.height), "-drop_height",
                 parameters.height, ">= 0 and finite");
  scene::require(parameters.gravity > 0.0 && std::isfinite(parameters.gravity), "-drop_gravity",
                 parameters.gravity, "positive and finite");
  scene::require(parameters.friction >= 0.0 && std::isfinite(parameters.friction), "-drop_friction",
                 parameters.friction, ">= 0 and finite");

  const double h = parameters.stepping.time_step;
  const double g = parameters.gravity;
  BodyState state;
  state.gravity = {0.0, -g};
  state.add_disc(disc, {0.0, parameters.radius + parameters.height});
  const Wall floor{{0.0, 0.0}, {0.0, 1.0}};
  // Twice the largest approach of one step, so the contact enters the set while still open.
  const double alert = 2.0 * h * (std::sqrt(2.0 * g * parameters.height) + g * h);
  MoreauJeanStepper stepper(
      std::move(state), {floor},
      scene::stepper_options(parameters.stepping, alert, parameters.friction));
  observer.start(stepper);

  DropResult result;
  result.analytic_impact_time = std::sqrt(2.0 * parameters.height / g);
  result.weight = disc.mass * g;
  bool impacted = false;
  for (int step = stepper.steps(); step < parameters.stepping.steps; ++step) {
    const double velocity_before = stepper.state().velocities[0][1];
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    observer.step(stepper, record);
    const auto contacts = stepper.contact_set().contacts();
    const double normal_impulse = contacts.empty() ? 0.0 : contacts[0].impulse.x();
    const double gap = stepper.state().positions[0].y() - parameters.radius;
    const double vy = stepper.state().velocities[0][1];
    if (!impacted && normal_impulse > 0.0) {
      impacted = true;
      result.impact_time = stepper.time();
      result.impact_velocity = -velocity_before;
    } else if (impacted) {
      result.max_rebound_velocity = std::max(result.max_rebound_velocity, vy);
    }
    if (impacted) result.max_penetration = std::max(result.max_penetration, -gap);
    result.final_gap = gap;
    result.rest_force = normal_impulse / h;
  }
  result.final_velocity = stepper.state().velocities[0].head<2>().norm();
  return result;
}

namespace {

class DropScene final : public SceneOf<DropParameters, DropResult, run_drop_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options =
        disc_options("disc radius, m", &parameters_.radius, &parameters_.density,
                     &parameters_.depth, &parameters_.friction);
    options.push_back({"height", "initial gap above the floor, m", &parameters_.height});
    options.push_back({"gravity", "gravity, m/s^2", &parameters_.gravity});
    return options;
  }
  void print_summary() const override {
    const DropResult& r = result_;
    std::printf(
        "drop: impact at t = %.6g s (analytic sqrt(2H/g) = %.6g s); at rest r_n/h = %.6g N "
        "(analytic m g = %.6g N); max penetration %.3g m, max rebound velocity %.3g m/s "
        "(analytic 0, 0)\n",
        r.impact_time, r.analytic_impact_time, r.rest_force, r.weight, r.max_penetration,
        r.max_rebound_velocity);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration drop_scene{
    "drop", "a disc dropped on a floor: inelastic impact, then rest", make_scene<DropScene>};

}  // namespace delassus
