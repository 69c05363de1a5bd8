// (d) A chain of touching discs hit at one end (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/scene.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace delassus {

ChainResult run_chain_scene(const ChainParameters& parameters, ContactSolver& solver,
                            const SceneObserver& observer) {
  scene::check_stepping(parameters.stepping);
  const Disc disc =
      scene::checked_disc("chain", parameters.radius, parameters.density, parameters.depth);
  scene::require(parameters.discs >= 1, "-chain_discs", parameters.discs, ">= 1");
  scene::require(parameters.velocity > 0.0 && std::isfinite(parameters.velocity), "-chain_velocity",
                 parameters.velocity, "positive and finite");
  scene::require(parameters.friction >= 0.0 && std::isfinite(parameters.friction),
                 "-chain_friction", parameters.friction, ">= 0 and finite");

  const double h = parameters.stepping.time_step;
  const double speed = parameters.velocity;
  const double radius = parameters.radius;
  const int bodies = parameters.discs + 1;
  BodyState state;  // no gravity
  // The striker, disc 0, 2.5 h V short of disc 1, then the chain touching from x = 2R on.
  state.add_disc(disc, {-2.5 * h * speed, 0.0}, DiscVector(speed, 0.0, 0.0));
  for (int k = 1; k < bodies; ++k) state.add_disc(disc, {2.0 * radius * k, 0.0});
  MoreauJeanStepper stepper(
      std::move(state), {},
      scene::stepper_options(parameters.stepping, 4.0 * h * speed, parameters.friction));
  observer.start(stepper);

  ChainResult result;
  result.analytic_velocity = speed / bodies;
  result.momentum_before = linear_momentum(stepper.state()).x();
  for (int step = stepper.steps(); step < parameters.stepping.steps; ++step) {
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    observer.step(stepper, record);
    for (const PersistentContact& contact : stepper.contact_set().contacts()) {
      if (result.impact_step == 0 && contact.impulse.x() > 0.0) result.impact_step = record.step;
    }
    const auto& positions = stepper.state().positions;
    for (int k = 0; k + 1 < bodies; ++k) {
      const double gap = (positions[k + 1] - positions[k]).norm() - 2.0 * radius;
      result.max_penetration = std::max(result.max_penetration, -gap);
    }
  }
  result.momentum_after = linear_momentum(stepper.state()).x();
  double sum = 0.0;
  for (const DiscVector& velocity : stepper.state().velocities) {
    sum += velocity[0];
    result.max_velocity_deviation =
        std::max({result.max_velocity_deviation, std::abs(velocity[0] - result.analytic_velocity),
                  std::abs(velocity[1]), std::abs(velocity[2] * radius)});
  }
  result.common_velocity = sum / bodies;
  return result;
}

namespace {

class ChainScene final : public SceneOf<ChainParameters, ChainResult, run_chain_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options =
        disc_options("disc radius, m", &parameters_.radius, &parameters_.density,
                     &parameters_.depth, &parameters_.friction);
    options.push_back({"discs", "discs at rest (the striker is one more)", &parameters_.discs});
    options.push_back({"velocity", "striker velocity, m/s", &parameters_.velocity});
    return options;
  }
  void print_summary() const override {
    const ChainResult& r = result_;
    std::printf(
        "chain: common velocity %.9g m/s (analytic V/(n+1) = %.9g m/s), max deviation %.3g m/s; "
        "momentum %.9g -> %.9g N s; impact at step %d, max penetration %.3g m\n",
        r.common_velocity, r.analytic_velocity, r.max_velocity_deviation, r.momentum_before,
        r.momentum_after, r.impact_step, r.max_penetration);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration chain_scene{
    "chain", "a striker hits a chain of touching discs: they move on as one",
    make_scene<ChainScene>};

}  // namespace delassus
