// (e) A periodic packing compacted between two walls
// (problems/scenes/validation/validation_scenes.hpp).

#include "problems/scenes/disc_packing.hpp"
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

// The wall carried by the platen: the second wall of the stepper.
constexpr int kLid = 1;

void check(const PackingSceneParameters& parameters) {
  scene::check_stepping(parameters.stepping);
  const auto positive = [](double value) { return value > 0.0 && std::isfinite(value); };
  // The bound keeps a typo (1e9) from an allocation failure deep in the deposition: 1e6 discs
  // already take hours per step.
  scene::require(parameters.discs >= 2 && parameters.discs <= 1000000, "-packing_discs",
                 parameters.discs, "in [2, 1000000]");
  scene::require(positive(parameters.force), "-packing_force", parameters.force,
                 "positive and finite");
  scene::require(parameters.friction >= 0.0 && std::isfinite(parameters.friction),
                 "-packing_friction", parameters.friction, ">= 0 and finite");
  scene::require(parameters.seed >= 0, "-packing_seed", parameters.seed, ">= 0");
  scene::checked_disc("packing", parameters.mean_radius, parameters.density, parameters.depth);
}

DiscPacking deposited_sample(const PackingSceneParameters& parameters) {
  DiscPackingParameters deposition;
  deposition.discs = parameters.discs;
  deposition.mean_radius = parameters.mean_radius;
  deposition.polydispersity = parameters.polydispersity;
  deposition.density = parameters.density;
  deposition.depth = parameters.depth;
  deposition.friction = parameters.friction;
  deposition.box_width = parameters.width;
  deposition.periodic = true;
  deposition.seed = static_cast<std::uint64_t>(parameters.seed);
  // The deposition's own checks name its fields; say which options they are.
  try {
    return generate_disc_packing(deposition);
  } catch (const Error& error) {
    throw Error(std::string("-scene packing (options -packing_discs, -packing_width, "
                            "-packing_polydispersity): ") +
                error.what());
  }
}

// The sample's discs and the platen above them (the last body), no gravity: the platen's load
// is the only one. The platen weighs as much as the sample and starts touching the highest disc.
BodyState sample_under_platen(const DiscPacking& packing, double force, double* disc_area) {
  const double period = *packing.period;
  BodyState state;
  double top = 0.0, sample_mass = 0.0;
  for (std::size_t k = 0; k < packing.discs.size(); ++k) {
    state.add_disc(packing.discs[k], packing.centres[k]);
    top = std::max(top, packing.centres[k].y() + packing.discs[k].radius);
    sample_mass += packing.discs[k].mass;
    *disc_area += std::numbers::pi * packing.discs[k].radius * packing.discs[k].radius;
  }
  const int platen = state.add_body({sample_mass, sample_mass * period * period}, {0.0, top});
  state.kinds[platen] = {DofKind::blocked, DofKind::imposed_force, DofKind::blocked};
  state.imposed[platen] = DiscVector(0.0, -force, 0.0);
  return state;
}

// The forces on the platen and the floor, the overlap, the granular stress and the inertial
// term of the last step, from its impulses and its frames (predicted configuration).
void measure_last_step(const MoreauJeanStepper& stepper,
                       const std::vector<DiscVector>& previous_velocities, int discs,
                       const PackingSceneParameters& parameters, PackingSceneResult& result) {
  const double h = parameters.stepping.time_step, period = result.period;
  const auto contacts = stepper.contact_set().contacts();
  const BodyState& final_state = stepper.state();
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();  // Σ_p Σ_c f ⊗ (x_c − x_p)
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactKey& key = contacts[alpha].key;
    const ContactKinematics& frame = stepper.kinematics()[alpha];
    const Eigen::Vector2d force =
        (contacts[alpha].impulse.x() * frame.normal + contacts[alpha].impulse.y() * frame.tangent) /
        h;
    const double radius_a = final_state.contactors[key.a].radius;
    result.max_overlap = std::max(result.max_overlap, -frame.gap);
    // x_c − x_a = −(R_a + g/2) n; x_c − x_b = (R_b + g/2) n, with −f on b.
    moment += force * (-(radius_a + 0.5 * frame.gap) * frame.normal).transpose();
    if (key.against_wall) {
      (key.b == kLid ? result.platen_force : result.floor_force) += contacts[alpha].impulse.x() / h;
    } else {
      const double radius_b = final_state.contactors[key.b].radius;
      moment += -force * ((radius_b + 0.5 * frame.gap) * frame.normal).transpose();
    }
  }
  result.height = final_state.positions[discs].y();  // the platen's
  // Σ_p m_p a_p y_p: what the sample's accelerations leave of Σ_c f ⊗ (x_c − x_p) = Σ f ⊗ x_c.
  for (int k = 0; k < discs; ++k)
    result.inertial_force += final_state.rigid_bodies[k].mass *
                             (final_state.velocities[k].y() - previous_velocities[k].y()) / h *
                             final_state.positions[k].y() / result.height;
  const double volume = period * result.height * parameters.depth;
  result.stress = moment / volume;
  result.stress_force = -result.stress(1, 1) * period * parameters.depth;
  for (int k = 0; k < discs; ++k)
    result.max_speed = std::max(result.max_speed, final_state.velocities[k].head<2>().norm());
  result.contacts = static_cast<int>(contacts.size());
}

}  // namespace

PackingSceneResult run_packing_scene(const PackingSceneParameters& parameters,
                                     ContactSolver& solver, const SceneObserver& observer) {
  check(parameters);
  const DiscPacking packing = deposited_sample(parameters);
  const double period = *packing.period;
  double disc_area = 0.0;
  BodyState state = sample_under_platen(packing, parameters.force, &disc_area);
  const int discs = state.bodies() - 1, platen = discs;
  const Wall floor{{0.0, 0.0}, {0.0, 1.0}, -1};
  const Wall lid{{0.0, 0.0}, {0.0, -1.0}, platen};
  // The platen and the discs it sets moving approach by up to ~1e-5 m per step at the default
  // load; an alert distance of R̄/2 catches every contact before it closes.
  MoreauJeanOptions options = scene::stepper_options(
      parameters.stepping, 0.5 * parameters.mean_radius, parameters.friction);
  options.period = period;
  MoreauJeanStepper stepper(std::move(state), {floor, lid}, options);
  observer.start(stepper);

  PackingSceneResult result;
  result.discs = discs;
  result.period = period;
  result.wall_force = parameters.force;
  std::vector<DiscVector> previous_velocities;
  for (int step = stepper.steps(); step < parameters.stepping.steps; ++step) {
    previous_velocities = stepper.state().velocities;
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    observer.step(stepper, record);
  }
  measure_last_step(stepper, previous_velocities, discs, parameters, result);
  result.solid_fraction = disc_area / (period * result.height);
  return result;
}

namespace {

class PackingScene final
    : public SceneOf<PackingSceneParameters, PackingSceneResult, run_packing_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options =
        disc_options("mean disc radius, m", &parameters_.mean_radius, &parameters_.density,
                     &parameters_.depth, &parameters_.friction);
    options.push_back({"discs", "number of discs", &parameters_.discs});
    options.push_back({"width", "period L in mean diameters", &parameters_.width});
    options.push_back(
        {"polydispersity", "radii uniform in R (1 -/+ p)", &parameters_.polydispersity});
    options.push_back({"force", "force F on the platen, N", &parameters_.force});
    options.push_back({"seed", "seed of the deposition", &parameters_.seed});
    return options;
  }
  // A dense packing: NSGS stalls near 1e-7 on some steps (rank-deficient W), where the proximal
  // Newton finishes in well under a second (docs/run.md).
  SceneSolverDefaults solver_defaults() const override { return dense_packing_solver_defaults(); }
  void print_summary() const override {
    const PackingSceneResult& r = result_;
    std::printf(
        "packing: %d discs, %d contacts, L = %.4g m, H = %.4g m, solid fraction %.3f; wall force "
        "%.9g N, platen contacts %.9g N, floor contacts %.9g N, -sigma_yy L t = %.9g N "
        "(sigma_xx %.4g Pa, sigma_xy %.3g Pa, sigma_yy %.4g Pa); inertial term %.3g N, max overlap "
        "%.3g m, max disc speed %.3g m/s\n",
        r.discs, r.contacts, r.period, r.height, r.solid_fraction, r.wall_force, r.platen_force,
        r.floor_force, r.stress_force, r.stress(0, 0), r.stress(0, 1), r.stress(1, 1),
        r.inertial_force, r.max_overlap, r.max_speed);
    print_run_totals(r.totals);
  }
};

}  // namespace

extern const SceneRegistration packing_scene{
    "packing", "a periodic dense packing pressed by a platen: three measures of the load agree",
    make_scene<PackingScene>};

}  // namespace delassus
