// (c) A column of discs at rest on a floor (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/scene.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace delassus {

ColumnResult run_column_scene(const ColumnParameters& parameters, ContactSolver& solver,
                              const SceneObserver& observer) {
  scene::check_stepping(parameters.stepping);
  const Disc disc =
      scene::checked_disc("column", parameters.radius, parameters.density, parameters.depth);
  scene::require(parameters.discs >= 1, "-column_discs", parameters.discs, ">= 1");
  scene::require(parameters.gravity > 0.0 && std::isfinite(parameters.gravity), "-column_gravity",
                 parameters.gravity, "positive and finite");
  scene::require(parameters.friction >= 0.0 && std::isfinite(parameters.friction),
                 "-column_friction", parameters.friction, ">= 0 and finite");

  const int n = parameters.discs;
  const double h = parameters.stepping.time_step;
  const double weight = disc.mass * parameters.gravity;
  BodyState state;
  state.gravity = {0.0, -parameters.gravity};
  for (int k = 0; k < n; ++k) state.add_disc(disc, {0.0, parameters.radius * (1.0 + 2.0 * k)});
  MoreauJeanStepper stepper(
      std::move(state), {Wall{{0.0, 0.0}, {0.0, 1.0}}},
      scene::stepper_options(parameters.stepping, scene::kRestingAlertRatio * parameters.radius,
                             parameters.friction));
  observer.start(stepper);

  ColumnResult result;
  result.column_weight = n * weight;
  for (int step = stepper.steps(); step < parameters.stepping.steps; ++step) {
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    observer.step(stepper, record);
    for (const PersistentContact& contact : stepper.contact_set().contacts()) {
      // The floor carries disc 0 and all above it; the pair (k, k + 1) carries disc k + 1 up.
      const int lowest_carried = contact.key.against_wall ? 0 : contact.key.b;
      const double expected = (n - lowest_carried) * weight;
      result.max_force_deviation =
          std::max(result.max_force_deviation, std::abs(contact.impulse.x() / h - expected));
      result.max_tangential_force =
          std::max(result.max_tangential_force, std::abs(contact.impulse.y() / h));
      if (contact.key.against_wall) result.floor_force = contact.impulse.x() / h;
    }
    for (const DiscVector& velocity : stepper.state().velocities)
      result.max_velocity = std::max(result.max_velocity, velocity.head<2>().norm());
    result.contacts = stepper.contact_set().size();
  }
  return result;
}

namespace {

class ColumnScene final : public SceneOf<ColumnParameters, ColumnResult, run_column_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options =
        disc_options("disc radius, m", &parameters_.radius, &parameters_.density,
                     &parameters_.depth, &parameters_.friction);
    options.push_back({"discs", "number of discs", &parameters_.discs});
    options.push_back({"gravity", "gravity, m/s^2", &parameters_.gravity});
    return options;
  }
  void print_summary() const override {
    const ColumnResult& r = result_;
    std::printf(
        "column: floor force %.9g N (analytic n m g = %.9g N); max |r_n/h - weight above| "
        "%.3g N, max |r_t/h| %.3g N (analytic 0); max speed %.3g m/s; %d contacts\n",
        r.floor_force, r.column_weight, r.max_force_deviation, r.max_tangential_force,
        r.max_velocity, r.contacts);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration column_scene{
    "column", "a column of discs at rest on a floor: each contact carries the weight above",
    make_scene<ColumnScene>};

}  // namespace delassus
