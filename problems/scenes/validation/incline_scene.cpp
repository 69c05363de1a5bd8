// (b) A disc on an incline with friction (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/scene.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace delassus {

InclineResult run_incline_scene(const InclineParameters& parameters, ContactSolver& solver,
                                const SceneObserver& observer) {
  scene::check_stepping(parameters.stepping);
  const Disc disc =
      scene::checked_disc("incline", parameters.radius, parameters.density, parameters.depth);
  scene::require(parameters.angle_degrees > 0.0 && parameters.angle_degrees < 90.0,
                 "-incline_angle", parameters.angle_degrees, "in (0, 90) degrees");
  scene::require(parameters.friction >= 0.0 && std::isfinite(parameters.friction),
                 "-incline_friction", parameters.friction, ">= 0 and finite");
  scene::require(parameters.gravity > 0.0 && std::isfinite(parameters.gravity), "-incline_gravity",
                 parameters.gravity, "positive and finite");

  const double alpha = parameters.angle_degrees * std::numbers::pi / 180.0;
  const double g = parameters.gravity;
  const double mu = parameters.friction;
  const double radius = parameters.radius;
  // The incline is a wall through the origin; gravity stays vertical, so the frame of the
  // contact is genuinely tilted. Its tangent t = (−n_y, n_x) = (−cos α, −sin α) points downhill.
  const Eigen::Vector2d normal(-std::sin(alpha), std::cos(alpha));
  const Eigen::Vector2d downhill = contact_tangent(normal);
  BodyState state;
  state.gravity = {0.0, -g};
  state.add_disc(disc, radius * normal);  // touching the incline, at rest
  MoreauJeanStepper stepper(
      std::move(state), {Wall{Eigen::Vector2d::Zero(), normal}},
      scene::stepper_options(parameters.stepping, scene::kRestingAlertRatio * radius, mu));
  observer.start(stepper);

  InclineResult result;
  result.rolls = mu >= std::tan(alpha) / 3.0;
  if (result.rolls) {
    result.analytic_acceleration = 2.0 / 3.0 * g * std::sin(alpha);
    result.analytic_angular_acceleration = result.analytic_acceleration / radius;
  } else {
    result.analytic_acceleration = g * (std::sin(alpha) - mu * std::cos(alpha));
    result.analytic_angular_acceleration = 2.0 * mu * g * std::cos(alpha) / radius;
  }
  for (int step = stepper.steps(); step < parameters.stepping.steps; ++step) {
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    observer.step(stepper, record);
    const double gap = stepper.state().positions[0].dot(normal) - radius;
    result.max_gap = std::max(result.max_gap, std::abs(gap));
  }
  // From rest under constant forces, v(T) = a T exactly (up to the solver's error).
  const DiscVector& velocity = stepper.state().velocities[0];
  const double speed = velocity.head<2>().dot(downhill);
  result.acceleration = speed / stepper.time();
  result.angular_acceleration = velocity[2] / stepper.time();
  // u_t = v·t + ω (−R n) × t = v·t − ω R.
  result.slip_velocity = speed - velocity[2] * radius;
  return result;
}

namespace {

class InclineScene final : public SceneOf<InclineParameters, InclineResult, run_incline_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options =
        disc_options("disc radius, m", &parameters_.radius, &parameters_.density,
                     &parameters_.depth, &parameters_.friction);
    options.push_back({"angle", "slope angle, degrees in (0, 90)", &parameters_.angle_degrees});
    options.push_back({"gravity", "gravity, m/s^2", &parameters_.gravity});
    return options;
  }
  void print_summary() const override {
    const InclineResult& r = result_;
    std::printf(
        "incline: %s; a = %.9g m/s^2 (analytic %.9g), angular acceleration %.9g rad/s^2 "
        "(analytic %.9g); slip velocity %.3g m/s, max |gap| %.3g m\n",
        r.rolls ? "rolls (mu >= tan(alpha)/3)" : "slides (mu < tan(alpha)/3)", r.acceleration,
        r.analytic_acceleration, r.angular_acceleration, r.analytic_angular_acceleration,
        r.slip_velocity, r.max_gap);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration incline_scene{
    "incline", "a disc on a slope with friction: rolls or slides", make_scene<InclineScene>};

}  // namespace delassus
