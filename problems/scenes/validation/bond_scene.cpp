// (f) One cohesive zone bond opened at constant speed
// (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/scene.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace delassus {

namespace {

// With -steps 0 the run ends when the bond breaks or comes back; this bounds it otherwise.
constexpr int kMaxStepsUntilBroken = 10000000;
// The density of the driven disc: its motion is imposed, so it enters no measure.
constexpr double kDiscDensity = 2600.0;

void check(const BondSceneParameters& parameters) {
  const auto positive = [](double value) { return value > 0.0 && std::isfinite(value); };
  scene::require(parameters.stepping.steps >= 0, "-steps", parameters.stepping.steps,
                 ">= 0 (0: until the bond breaks)");
  scene::require(positive(parameters.stepping.time_step), "-dt", parameters.stepping.time_step,
                 "positive and finite");
  scene::require(parameters.stepping.theta >= 0.0 && parameters.stepping.theta <= 1.0, "-theta",
                 parameters.stepping.theta, "in [0, 1]");
  scene::require(positive(parameters.speed), "-bond_speed", parameters.speed,
                 "positive and finite");
  scene::require(parameters.angle_degrees >= 0.0 && parameters.angle_degrees <= 90.0, "-bond_angle",
                 parameters.angle_degrees, "in [0, 90] degrees");
  scene::require(parameters.unload_at == 0.0 || parameters.unload_at > 0.0, "-bond_unload_at",
                 parameters.unload_at, ">= 0");
}

CohesiveZoneParameters bond_law(const BondSceneParameters& parameters) {
  CohesiveZoneParameters bond;
  bond.normal_stiffness = bond.tangential_stiffness = parameters.stiffness;
  bond.decohesion_energy = parameters.energy;
  bond.viscosity = parameters.viscosity;
  bond.breaking_adhesion = parameters.cutoff;
  return bond;
}

std::shared_ptr<InteractionTable> bond_table(const BondSceneParameters& parameters,
                                             const CohesiveZoneParameters& bond) {
  auto table = std::make_shared<InteractionTable>(1, parameters.depth);
  try {
    table->set(0, 0, {0.0, cohesive_zone_bond(bond)});
  } catch (const Error& error) {
    throw Error(std::string("-scene bond (options -bond_stiffness, -bond_energy, "
                            "-bond_viscosity, -bond_cutoff): ") +
                error.what());
  }
  return table;
}

// The disc touches the floor; its motion is imposed, its rotation blocked (the contact point
// is then driven exactly along the path).
BodyState driven_disc(const BondSceneParameters& parameters, const Disc& disc,
                      const Eigen::Vector2d& direction) {
  BodyState state;
  state.add_disc(disc, {0.0, parameters.radius});
  state.kinds[0] = {DofKind::imposed_velocity, DofKind::imposed_velocity, DofKind::blocked};
  state.imposed[0] =
      DiscVector(parameters.speed * direction.x(), parameters.speed * direction.y(), 0.0);
  return state;
}

// The curve's point of a step, and the work, the peak and the softening's deviation so far.
void measure_step(const BondSceneParameters& parameters, const Eigen::Vector2d& jump,
                  const Eigen::Vector2d& traction, const PersistentContact& contact, bool unloading,
                  const Eigen::Vector2d& previous_jump, const Eigen::Vector2d& previous_traction,
                  BondSceneResult& result) {
  const double critical = result.analytic_peak_opening;
  result.opening.push_back(jump.x());
  result.shear.push_back(jump.y());
  result.traction_normal.push_back(traction.x());
  result.traction_shear.push_back(traction.y());
  result.adhesion.push_back(bond_of(contact).adhesion);
  result.energy += 0.5 * (traction + previous_traction).dot(jump - previous_jump);
  const double magnitude = traction.norm(), separation = jump.norm();
  if (!unloading && magnitude > result.peak_traction) {
    result.peak_traction = magnitude;
    result.peak_opening = separation;
  }
  if (!unloading && separation > 1.5 * critical && bond_of(contact).active()) {
    const double softening = parameters.energy * parameters.energy /
                             (parameters.stiffness * separation * separation * separation);
    result.max_softening_deviation =
        std::max(result.max_softening_deviation, std::abs(magnitude - softening) / softening);
  }
}

}  // namespace

BondSceneResult run_bond_scene(const BondSceneParameters& parameters, ContactSolver& solver,
                               const SceneObserver& observer) {
  check(parameters);
  const Disc disc = scene::checked_disc("bond", parameters.radius, kDiscDensity, parameters.depth);
  const CohesiveZoneParameters bond = bond_law(parameters);
  const auto table = bond_table(parameters, bond);
  const double angle = parameters.angle_degrees * std::numbers::pi / 180.0;
  const Eigen::Vector2d direction(std::sin(angle), std::cos(angle));  // (x, y): shear, opening
  MoreauJeanOptions options = scene::stepper_options(
      parameters.stepping, scene::kRestingAlertRatio * parameters.radius, 0.0);
  options.interactions = table;
  MoreauJeanStepper stepper(driven_disc(parameters, disc, direction), {Wall{}}, options);
  if (stepper.create_bonds(0.0) != 1) throw Error("-scene bond: the bond was not created");
  observer.start(stepper);

  BondSceneResult result;
  result.area = table->bond_area(parameters.radius, 0.0);
  result.analytic_peak_traction = peak_normal_traction(bond);
  result.analytic_peak_opening = critical_normal_opening(bond);
  result.analytic_energy = parameters.energy * (1.0 - 0.5 * parameters.cutoff);
  const double critical = result.analytic_peak_opening;
  const double h = parameters.stepping.time_step;
  const int max_steps =
      parameters.stepping.steps > 0 ? parameters.stepping.steps : kMaxStepsUntilBroken;
  // On the floor n = e_y, t = (−n_y, n_x) = −e_x: the shear jump along +x is −δ_t.
  const auto jump_of = [&](const PersistentContact& contact) -> Eigen::Vector2d {
    return {stepper.current_gap(contact.key), -bond_of(contact).tangential_jump};
  };
  const auto traction_of = [&](const PersistentContact& contact) -> Eigen::Vector2d {
    return {-contact.impulse.x() / (h * result.area), contact.impulse.y() / (h * result.area)};
  };
  // A stepper restored by the observer (delassus run -restart) carries on from its step: the
  // path's direction says whether it is unloading, its bond what the last step ended at.
  bool unloading = stepper.state().imposed[0].head<2>().dot(direction) < 0.0;
  Eigen::Vector2d previous_jump = Eigen::Vector2d::Zero(),
                  previous_traction = Eigen::Vector2d::Zero();
  if (stepper.steps() > 0 && stepper.contact_set().size() > 0) {
    previous_jump = jump_of(stepper.contact_set().contacts()[0]);
    previous_traction = traction_of(stepper.contact_set().contacts()[0]);
  }
  for (int step = stepper.steps(); step < max_steps; ++step) {
    // Back along the path to the floor once the last step's opening reached unload_at: decided
    // here rather than at the end of that step, so that a run restored from that step's
    // checkpoint (taken by the observer) reverses too.
    if (parameters.unload_at > 0.0 && !unloading &&
        previous_jump.norm() >= parameters.unload_at * critical) {
      unloading = true;
      stepper.state().imposed[0].head<2>() *= -1.0;
      stepper.state().velocities[0].head<2>() *= -1.0;
    }
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    const PersistentContact& contact = stepper.contact_set().contacts()[0];
    const Eigen::Vector2d jump = jump_of(contact);
    const Eigen::Vector2d traction = traction_of(contact);
    observer.step(stepper, record,
                  {{"opening", jump.x()},
                   {"shear", jump.y()},
                   {"traction_normal", traction.x()},
                   {"traction_shear", traction.y()},
                   {"adhesion", bond_of(contact).adhesion}});
    measure_step(parameters, jump, traction, contact, unloading, previous_jump, previous_traction,
                 result);
    previous_jump = jump;
    previous_traction = traction;
    if (record.broken > 0) {
      result.broken = true;
      break;
    }
    // Back near the floor: stop before the driven disc would be pushed into it (two immobile
    // bodies: Signorini could not stop it).
    if (unloading && jump.norm() <= 0.05 * critical) break;
  }
  return result;
}

namespace {

class BondScene final : public SceneOf<BondSceneParameters, BondSceneResult, run_bond_scene> {
 public:
  std::vector<SceneOption> options() override {
    BondSceneParameters& p = parameters_;
    return {
        {"stiffness", "Cn = Ct, Pa/m", &p.stiffness},
        {"energy", "decohesion energy w, J/m^2", &p.energy},
        {"viscosity", "viscosity b, J s/m^2", &p.viscosity},
        {"cutoff", "adhesion below which it breaks", &p.cutoff},
        {"speed", "driving speed V, m/s", &p.speed},
        {"angle", "path angle from the normal, degrees (0 opening, 90 shear)", &p.angle_degrees},
        {"unload_at", "reverse at this opening in units of sqrt(w/C) (0: never)", &p.unload_at},
        {"radius", "disc radius, m", &p.radius},
        {"depth", "out-of-plane depth, m", &p.depth}};
  }
  void print_summary() const override {
    const BondSceneResult& r = result_;
    std::printf(
        "bond: %s after %d steps; peak traction %.6g Pa at |delta| = %.6g m (analytic sqrt(w C) = "
        "%.6g Pa at sqrt(w/C) = %.6g m); work %.6g J/m^2 (analytic w (1 - cutoff/2) = %.6g); "
        "softening w^2/(C delta^3) within %.3g past 1.5 sqrt(w/C)\n",
        r.broken ? "broken" : "not broken", r.totals.steps, r.peak_traction, r.peak_opening,
        r.analytic_peak_traction, r.analytic_peak_opening, r.energy, r.analytic_energy,
        r.max_softening_deviation);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration bond_scene{
    "bond", "one cohesive-zone bond opened at constant speed until it breaks",
    make_scene<BondScene>};

}  // namespace delassus
