// The wear case (problems/scenes/wear/wear_scene.hpp).

#include "problems/scenes/wear/wear_scene.hpp"

#include "problems/scenes/disc_packing.hpp"
#include "problems/scenes/validation/scene_support.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

namespace delassus {

namespace {

void check(const WearParameters& p) {
  const auto positive = [](double value) { return value > 0.0 && std::isfinite(value); };
  const auto non_negative = [](double value) { return value >= 0.0 && std::isfinite(value); };
  scene::check_stepping(p.stepping);
  scene::require(positive(p.length), "-wear_length", p.length, "positive and finite (µm)");
  scene::require(positive(p.height), "-wear_height", p.height, "positive and finite (µm)");
  scene::require(positive(p.mean_radius) && p.mean_radius < 0.1 * p.height, "-wear_radius",
                 p.mean_radius, "positive and below H/10");
  scene::require(p.polydispersity >= 0.0 && p.polydispersity < 1.0, "-wear_polydispersity",
                 p.polydispersity, "in [0, 1)");
  scene::require(positive(p.density), "-wear_density", p.density, "positive (ng/µm^3)");
  scene::require(positive(p.depth), "-wear_depth", p.depth, "positive (µm)");
  scene::require(p.geometry >= 0 && p.geometry <= 3, "-wear_geometry", p.geometry,
                 "0 (homogeneous), 1 (mixed), 2 (short) or 3 (long)");
  scene::require(p.inclusion_fraction >= 0.0 && p.inclusion_fraction < 0.5,
                 "-wear_inclusion_fraction", p.inclusion_fraction, "in [0, 0.5)");
  scene::require(positive(p.inclusion_width) && p.inclusion_width < p.length,
                 "-wear_inclusion_width", p.inclusion_width, "positive and below L");
  scene::require(positive(p.pressure), "-wear_pressure", p.pressure, "positive (MPa)");
  scene::require(positive(p.speed), "-wear_speed", p.speed, "positive (m/s)");
  for (const auto& [value, name] :
       {std::pair{p.matrix_stiffness, "-wear_matrix_stiffness"},
        std::pair{p.inclusion_stiffness, "-wear_inclusion_stiffness"},
        std::pair{p.interface_stiffness, "-wear_interface_stiffness"},
        std::pair{p.upper_stiffness, "-wear_upper_stiffness"}, std::pair{p.energy, "-wear_energy"}})
    scene::require(positive(value), name, value, "positive and finite");
  scene::require(p.cutoff >= 0.0 && p.cutoff < 1.0, "-wear_cutoff", p.cutoff, "in [0, 1)");
  scene::require(non_negative(p.cohesion), "-wear_cohesion", p.cohesion, ">= 0 (µN)");
  scene::require(non_negative(p.lower_cohesion), "-wear_lower_cohesion", p.lower_cohesion,
                 ">= 0 (µN)");
  // At least three discs across the period (add_rough_row).
  for (const auto& [ratio, name] : {std::pair{p.lower_radius_ratio, "-wear_lower_radius_ratio"},
                                    std::pair{p.upper_radius_ratio, "-wear_upper_radius_ratio"}})
    scene::require(positive(ratio) && ratio * p.mean_radius <= p.length / 6.0, name, ratio,
                   "positive and at most L / (6 R) (three discs across the period)");
  scene::require(non_negative(p.cohesion_distance), "-wear_cohesion_distance", p.cohesion_distance,
                 ">= 0 (µm)");
  scene::require(non_negative(p.friction), "-wear_friction", p.friction, ">= 0 and finite");
  scene::require(non_negative(p.bond_friction), "-wear_bond_friction", p.bond_friction,
                 ">= 0 and finite");
  scene::require(non_negative(p.bonding_distance), "-wear_bonding_distance", p.bonding_distance,
                 ">= 0 (µm)");
  scene::require(p.seed >= 0, "-wear_seed", p.seed, ">= 0");
  scene::require(non_negative(p.speed_ramp), "-wear_speed_ramp", p.speed_ramp, ">= 0 (µs)");
  scene::require(p.settle_steps >= 0, "-wear_settle_steps", p.settle_steps, ">= 0");
  scene::require(positive(p.settle_time_step), "-wear_settle_dt", p.settle_time_step,
                 "positive and finite (µs)");
}

// The parameters with C and w in the scene's units (µm): from "mm", C in MPa/mm is C / 1000 in
// MPa/µm and w in N/mm is 1000 w in J/m².
WearParameters in_scene_units(WearParameters p) {
  if (p.czm_length_unit == "um") return p;
  if (p.czm_length_unit != "mm")
    throw Error("option -wear_czm_length_unit: value '" + p.czm_length_unit +
                "' is not allowed; must be um or mm");
  for (double* stiffness :
       {&p.matrix_stiffness, &p.inclusion_stiffness, &p.interface_stiffness, &p.upper_stiffness})
    *stiffness *= 1e-3;
  p.energy *= 1e3;
  p.czm_length_unit = "um";
  return p;
}

// Inclusion bands (x from, x to, length from y = 0) for a geometry.
struct Band {
  double x0, x1, length;
};

std::vector<Band> inclusion_bands(const WearParameters& p) {
  if (p.geometry == 0 || p.inclusion_fraction == 0.0) return {};
  const double long_band = 0.75 * p.height, short_band = 0.375 * p.height;
  const auto length_of = [&](int k) {
    if (p.geometry == 2) return short_band;
    if (p.geometry == 3) return long_band;
    return k % 2 == 0 ? long_band : short_band;
  };
  // As many bands as give the area fraction, at least one.
  double area = 0.0;
  int count = 0;
  while (area < p.inclusion_fraction * p.length * p.height)
    area += p.inclusion_width * length_of(count++);
  std::vector<Band> bands;
  const double pitch = p.length / count;
  for (int k = 0; k < count; ++k) {
    const double centre = (k + 0.5) * pitch;
    bands.push_back(
        {centre - 0.5 * p.inclusion_width, centre + 0.5 * p.inclusion_width, length_of(k)});
  }
  return bands;
}

// The stepper's options of the scene's two stages (compaction, shear): the alert distance
// (R̄ / 10), the period, the units.
MoreauJeanOptions wear_stepper_options(const SceneStepping& stepping, const WearParameters& p,
                                       double period) {
  MoreauJeanOptions options = scene::stepper_options(stepping, 0.1 * p.mean_radius, 0.0);
  options.period = period;
  options.time_unit = kWearTimeUnit;
  options.unit_system = kWearUnitSystem;
  return options;
}

// A row of n touching discs of radius r centred at height y across the period: a rough wall.
void add_rough_row(BodyState& state, double period, double radius_hint, double y, double density,
                   double depth, int phase) {
  const int n = std::max(3, static_cast<int>(std::lround(period / (2.0 * radius_hint))));
  const double r = period / (2.0 * n);
  std::vector<Disc> parts(n, make_disc(r, density, depth));
  std::vector<Eigen::Vector2d> centres;
  for (int i = 0; i < n; ++i) centres.emplace_back((2 * i + 1) * r, y);
  const std::size_t first = state.contactors.size();
  state.add_clump(parts, centres);
  for (std::size_t c = first; c < state.contactors.size(); ++c) state.contactors[c].phase = phase;
}

// q/p of the symmetric part of a 2D stress tensor (NaN when it carries no pressure).
double deviatoric_ratio(const Eigen::Matrix2d& sum) {
  const Eigen::Matrix2d sigma = 0.5 * (sum + sum.transpose());
  const double centre = 0.5 * sigma.trace();
  const double radius = std::hypot(0.5 * (sigma(0, 0) - sigma(1, 1)), sigma(0, 1));
  // Compression is negative here (f ⊗ l with l towards the contact): p = −centre.
  return -centre > 0.0 ? radius / -centre : std::numeric_limits<double>::quiet_NaN();
}

CohesiveZoneParameters bond_with(double stiffness, const WearParameters& p) {
  CohesiveZoneParameters bond;
  bond.normal_stiffness = bond.tangential_stiffness = stiffness;
  bond.decohesion_energy = p.energy;
  bond.breaking_adhesion = p.cutoff;
  bond.friction = p.bond_friction;
  return bond;
}

// The contactor a contact joins to a part of `body`, or −1 when it does not join that body to
// another one (b is a wall, neither side is a part of `body`, or both are).
int partner_of_body(const BodyState& state, const ContactKey& key, int body) {
  if (key.against_wall) return -1;
  const bool a_in = state.contactors[key.a].body == body;
  const bool b_in = state.contactors[key.b].body == body;
  if (a_in == b_in) return -1;
  return a_in ? key.b : key.a;
}

}  // namespace

double friction_surface_slip(const BodyState& state, std::span<const PersistentContact> contacts,
                             std::span<const ContactKinematics> kinematics, int lower_body,
                             int sample_discs) {
  // x-velocity of body k's material point at height y: v_x − ω (y − y_k), from ω e_z × l.
  const auto point_velocity_x = [&](int body, double y) {
    const DiscVector& v = state.velocities[body];
    return v[0] - v[2] * (y - state.positions[body].y());
  };
  double sum = 0.0;
  int count = 0;
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactKey& key = contacts[alpha].key;
    const int disc = partner_of_body(state, key, lower_body);
    if (disc < 0 || disc >= sample_discs) continue;
    // Periodic images shift x only, and only y enters the lever arm.
    const double y = kinematics[alpha].point.y();
    sum += point_velocity_x(lower_body, y) - point_velocity_x(state.contactors[disc].body, y);
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

namespace {

// The deposition makes discs for this fraction of L H: deposited at a solid fraction near 0.75,
// they make a bed somewhat higher than H, then cut at H.
constexpr double kDepositedAreaFraction = 0.85;
// The settling's contact solves: no accuracy of the shear's is needed (the bed is rearranged,
// not measured), and a rearranging unbonded bed is where NSGS is slow.
constexpr double kSettleTolerance = 1e-5;
constexpr int kSettleMaxIterations = 5000;

DiscPacking deposited_sample(const WearParameters& p) {
  DiscPackingParameters deposition;
  deposition.mean_radius = p.mean_radius;
  deposition.polydispersity = p.polydispersity;
  deposition.density = p.density;
  deposition.depth = p.depth;
  deposition.box_width = p.length / (2.0 * p.mean_radius);
  deposition.periodic = true;
  deposition.seed = static_cast<std::uint64_t>(p.seed);
  const double mean_area = std::numbers::pi * p.mean_radius * p.mean_radius *
                           (1.0 + p.polydispersity * p.polydispersity / 3.0);
  deposition.discs =
      static_cast<int>(std::ceil(kDepositedAreaFraction * p.length * p.height / mean_area));
  try {
    return generate_disc_packing(deposition);
  } catch (const Error& error) {
    throw Error(std::string("-scene wear (options -wear_length, -wear_height, -wear_radius): ") +
                error.what());
  }
}

// The bodies of the scene and where its parts are.
struct WearBodies {
  BodyState state;
  double period = 0.0;
  double top = 0.0;  // of the sample's highest disc, µm
  int lower = 0, upper = 0;
};

// The sample's discs below H, those in an inclusion band of the inclusion phase (counted in
// result.inclusion_discs, result.discs the sample's).
WearBodies sample_with_phases(const DiscPacking& packing, const WearParameters& p,
                              WearResult& result) {
  const std::vector<Band> bands = inclusion_bands(p);
  WearBodies bodies;
  bodies.period = *packing.period;
  for (std::size_t k = 0; k < packing.discs.size(); ++k) {
    const Eigen::Vector2d& centre = packing.centres[k];
    if (centre.y() > p.height) continue;
    bodies.state.add_disc(packing.discs[k], centre);
    bodies.top = std::max(bodies.top, centre.y() + packing.discs[k].radius);
    for (const Band& band : bands)
      if (centre.x() >= band.x0 && centre.x() <= band.x1 && centre.y() <= band.length) {
        bodies.state.contactors.back().phase = kInclusionPhase;
        ++result.inclusion_discs;
      }
  }
  result.discs = bodies.state.bodies();
  return bodies;
}

// Lower body: its discs' tops at the floor y = 0, driven at V; upper body: resting on the
// highest disc, loaded by F.
void add_first_bodies(WearBodies& bodies, const WearParameters& p) {
  BodyState& state = bodies.state;
  bodies.lower = state.bodies();
  const double lower_radius = p.lower_radius_ratio * p.mean_radius;
  add_rough_row(state, bodies.period, lower_radius, -lower_radius, p.density, p.depth, kLowerPhase);
  state.kinds[bodies.lower] = {DofKind::imposed_velocity, DofKind::blocked, DofKind::blocked};
  state.imposed[bodies.lower] = DiscVector(p.speed, 0.0, 0.0);
  bodies.upper = state.bodies();
  const double upper_radius = p.upper_radius_ratio * p.mean_radius;
  add_rough_row(state, bodies.period, upper_radius, bodies.top + upper_radius, p.density, p.depth,
                kUpperPhase);
  state.kinds[bodies.upper] = {DofKind::blocked, DofKind::imposed_force, DofKind::blocked};
  // F = P L t (MPa · µm² = µN): the load scales with the sample, the pressure is Table 1's.
  state.imposed[bodies.upper] = DiscVector(0.0, -p.pressure * bodies.period * p.depth, 0.0);
}

// The laws of every pair of phases: the bonds of the sample among itself and with the upper
// body, the cohesion with the lower body.
std::shared_ptr<InteractionTable> interaction_table(const WearParameters& p) {
  auto table = std::make_shared<InteractionTable>(4, p.depth);
  // μ of the unbonded contacts (-wear_friction) for every pair, Signorini–Coulomb's and the
  // cohesion's; the bonds' Coulomb part has its own (-wear_bond_friction, bond_with).
  const auto cohesion_of = [&](double force) {
    return force > 0.0
               ? std::optional(CohesiveContactParameters{force, p.cohesion_distance, p.friction})
               : std::nullopt;
  };
  const auto bonded = [&](double stiffness) {
    return PairInteraction{
        p.friction,
        cohesive_zone_bond(bond_with(stiffness, p), cohesive_contact(cohesion_of(p.cohesion)))};
  };
  try {
    table->set(kMatrixPhase, kMatrixPhase, bonded(p.matrix_stiffness));
    table->set(kMatrixPhase, kInclusionPhase, bonded(p.interface_stiffness));
    table->set(kInclusionPhase, kInclusionPhase, bonded(p.inclusion_stiffness));
    for (const int phase : {kMatrixPhase, kInclusionPhase}) {
      table->set(phase, kUpperPhase, bonded(p.upper_stiffness));
      table->set(phase, kLowerPhase, {p.friction, cohesive_contact(cohesion_of(p.lower_cohesion))});
    }
  } catch (const Error& error) {
    throw Error(std::string("-scene wear (the -wear_*_stiffness, -wear_energy, -wear_cutoff and "
                            "cohesion options): ") +
                error.what());
  }
  return table;
}

// Settling: the deposited bed is loose (solid fraction ≈ 0.75, every disc on two supports)
// and meets the first bodies at a few points only. Bonding it as deposited would bond a
// sample that the load then crushes dynamically (the upper body lands on a few discs). So,
// as one prepares a DEM sample: compact it under F between the first bodies, lower body at
// rest, no bonds and no friction (Signorini), until it carries the load; bond what then
// touches; start shearing from rest. Rigid contacts without springs allow a longer step here.
void settle(WearBodies& bodies, const WearParameters& p, WearResult& result) {
  BodyState& state = bodies.state;
  state.imposed[bodies.lower] = DiscVector(0.0, 0.0, 0.0);
  SceneStepping settling{p.settle_steps, p.settle_time_step, 1.0};
  MoreauJeanStepper settler(std::move(state), {}, wear_stepper_options(settling, p, bodies.period));
  // Its own solver, options prefixed by wear_settle_ (-wear_settle_cs_tol …).
  ContactSolver settle_solver;
  settle_solver.set_options_prefix("wear_settle_");
  settle_solver.set_tolerance(kSettleTolerance);
  settle_solver.set_max_iterations(kSettleMaxIterations);
  settle_solver.set_fallback_type("prox");
  settle_solver.set_from_options();
  for (int step = 0; step < p.settle_steps; ++step) {
    const StepRecord record = settler.step(settle_solver);
    result.settle_iterations += record.iterations;
  }
  state = settler.state();
  for (const DiscVector& v : state.velocities)
    result.settle_speed = std::max(result.settle_speed, std::hypot(v(0), v(1)));
  for (DiscVector& v : state.velocities) v.setZero();
  state.imposed[bodies.lower] = DiscVector(p.speed, 0.0, 0.0);
  result.settle_descent = bodies.top + p.mean_radius - state.positions[bodies.upper].y();
}

// The pair of sample phases of a contact (0 matrix–matrix, 1 matrix–inclusion, 2 inclusion–
// inclusion: the sum of the two phases), −1 when a side is not a sample disc.
int sample_pair(const BodyState& state, const ContactKey& key) {
  const int phase_a = state.contactors[key.a].phase, phase_b = state.contactors[key.b].phase;
  return phase_a <= kInclusionPhase && phase_b <= kInclusionPhase ? phase_a + phase_b : -1;
}

// What the measures of every step refer to: the bonds made at t = 0.
struct InitialBonds {
  std::vector<int> per_disc;  // n_i⁰ of eq. 7, by contactor = body index of the sample's discs
};

// Initial bonds of each sample disc and n⁰ per class (result.bonds_per_class). Broken bonds that
// leave the contact set still count; counted before the observer may restore a checkpoint,
// whose set has lost them.
InitialBonds count_initial_bonds(const MoreauJeanStepper& stepper, WearResult& result) {
  const BodyState& initial = stepper.state();
  InitialBonds initial_bonds{std::vector<int>(result.discs, 0)};
  std::vector<int>& per_disc = initial_bonds.per_disc;
  std::array<int, 4>& bonds_pair = result.bonds_per_class;  // the sample pairs first
  for (const PersistentContact& contact : stepper.contact_set().contacts())
    if (bond_of(contact).bonded_at_start) {
      if (contact.key.a < result.discs) ++per_disc[contact.key.a];
      if (contact.key.b < result.discs) ++per_disc[contact.key.b];
      if (const int pair = sample_pair(initial, contact.key); pair >= 0) ++bonds_pair[pair];
    }
  bonds_pair[3] = result.bonds - bonds_pair[0] - bonds_pair[1] - bonds_pair[2];  // upper body
  return initial_bonds;
}

// The force of a contact's impulse over the step, in the frame's axes.
Eigen::Vector2d contact_force(const PersistentContact& contact, const ContactKinematics& frame,
                              double h) {
  return (contact.impulse.x() * frame.normal + contact.impulse.y() * frame.tangent) / h;
}

// The damages (eq. 8) and the friction on the lower body (eq. 9) of a step; Σ β_α per sample
// disc into adhesion_sum.
void measure_damage_and_friction(const MoreauJeanStepper& stepper, const WearResult& result,
                                 int lower, double h, std::vector<double>& adhesion_sum,
                                 WearMeasures& m) {
  double beta = 0.0, beta_pair[3] = {0, 0, 0};
  std::fill(adhesion_sum.begin(), adhesion_sum.end(), 0.0);
  Eigen::Vector2d lower_force = Eigen::Vector2d::Zero();
  const auto contacts = stepper.contact_set().contacts();
  const BodyState& now = stepper.state();
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const PersistentContact& contact = contacts[alpha];
    const ContactKey& key = contact.key;
    if (bond_of(contact).bonded_at_start) {
      beta += bond_of(contact).adhesion;
      if (const int pair = sample_pair(now, key); pair >= 0)
        beta_pair[pair] += bond_of(contact).adhesion;
      if (key.a < result.discs) adhesion_sum[key.a] += bond_of(contact).adhesion;
      if (key.b < result.discs) adhesion_sum[key.b] += bond_of(contact).adhesion;
    }
    // The force of the lower body on the sample: the friction surface (eq. 9).
    if (const int partner = partner_of_body(now, key, lower); partner >= 0) {
      Eigen::Vector2d force = contact_force(contact, stepper.kinematics()[alpha], h);
      if (partner == key.b) force = -force;  // a is the lower body: the force on the sample
      lower_force += force;
    }
  }
  m.damage = result.bonds > 0 ? 1.0 - beta / result.bonds : 0.0;
  double* measures[3] = {&m.damage_matrix, &m.damage_interface, &m.damage_inclusion};
  const std::array<int, 4>& bonds_pair = result.bonds_per_class;
  for (int pair = 0; pair < 3; ++pair)
    *measures[pair] = bonds_pair[pair] > 0 ? 1.0 - beta_pair[pair] / bonds_pair[pair] : 0.0;
  m.friction = lower_force.y() != 0.0 ? std::abs(lower_force.x() / lower_force.y()) : 0.0;
}

// The sample discs with all their initial bonds broken (β_i = 0), and their count and area.
std::vector<char> third_body_discs(const BodyState& now, const InitialBonds& initial_bonds,
                                   const std::vector<double>& adhesion_sum, double period,
                                   WearMeasures& m) {
  const int discs = static_cast<int>(initial_bonds.per_disc.size());
  std::vector<char> in_third_body(discs, 0);
  for (int k = 0; k < discs; ++k)
    if (initial_bonds.per_disc[k] > 0 && adhesion_sum[k] == 0.0) {
      in_third_body[k] = 1;
      ++m.third_body;
      const double radius = now.contactors[k].radius;
      m.third_body_area += std::numbers::pi * radius * radius;
    }
  m.third_body_thickness = m.third_body_area / period;
  return in_third_body;
}

// q/p of the first body, the third body and their interface (eq. 10, summed over each set): on
// disc a the force f = (r_n n + r_t t)/h acts at l = −R_a n from its centre, on disc b −f at
// l = +R_b n (n points from b to a).
void measure_stress_ratios(const MoreauJeanStepper& stepper, const std::vector<char>& in_third_body,
                           double h, WearMeasures& m) {
  const int discs = static_cast<int>(in_third_body.size());
  const auto contacts = stepper.contact_set().contacts();
  const BodyState& now = stepper.state();
  Eigen::Matrix2d first_sum = Eigen::Matrix2d::Zero(), third_sum = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d interface_sum = Eigen::Matrix2d::Zero();
  // A side of a contact is third body when it is a sample disc with β_i = 0; walls and the
  // first bodies' parts are first body.
  const auto third = [&](int contactor, bool wall) {
    return !wall && contactor < discs && in_third_body[contactor];
  };
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactKey& key = contacts[alpha].key;
    const ContactKinematics& frame = stepper.kinematics()[alpha];
    const Eigen::Vector2d force = contact_force(contacts[alpha], frame, h);
    const bool across = third(key.a, false) != third(key.b, key.against_wall);
    const auto add = [&](int contactor, const Eigen::Vector2d& f, const Eigen::Vector2d& l) {
      if (contactor >= discs) return;  // a first body's part
      const Eigen::Matrix2d moment = f * l.transpose();
      (in_third_body[contactor] ? third_sum : first_sum) += moment;
      if (across) interface_sum += moment;
    };
    add(key.a, force, -now.contactors[key.a].radius * frame.normal);
    if (!key.against_wall) add(key.b, -force, now.contactors[key.b].radius * frame.normal);
  }
  m.first_body_qp = deviatoric_ratio(first_sum);
  m.third_body_qp = deviatoric_ratio(third_sum);
  m.interface_qp = deviatoric_ratio(interface_sum);
}

// β_i of eq. 7 per contactor for the snapshots (1 for first-body parts and unbonded discs).
std::vector<double> contactor_adhesion(std::size_t contactors, const InitialBonds& initial_bonds,
                                       const std::vector<double>& adhesion_sum) {
  std::vector<double> adhesion(contactors, 1.0);
  for (std::size_t k = 0; k < initial_bonds.per_disc.size(); ++k)
    if (initial_bonds.per_disc[k] > 0) adhesion[k] = adhesion_sum[k] / initial_bonds.per_disc[k];
  return adhesion;
}

// Every measure of a step (paper §2.4).
WearMeasures measure_step(const MoreauJeanStepper& stepper, const StepRecord& record,
                          const WearParameters& p, const WearBodies& bodies,
                          const InitialBonds& initial_bonds, const WearResult& result,
                          std::vector<double>& adhesion_sum) {
  const double h = p.stepping.time_step;
  const BodyState& now = stepper.state();
  WearMeasures m;
  m.time = record.time;
  measure_damage_and_friction(stepper, result, bodies.lower, h, adhesion_sum, m);
  m.friction_surface_slip = friction_surface_slip(now, stepper.contact_set().contacts(),
                                                  stepper.kinematics(), bodies.lower, result.discs);
  const std::vector<char> in_third_body =
      third_body_discs(now, initial_bonds, adhesion_sum, bodies.period, m);
  measure_stress_ratios(stepper, in_third_body, h, m);
  for (const PersistentContact& contact : stepper.contact_set().contacts())
    if (bond_of(contact).bonded_at_start)
      m.decohesion_energy += p.energy * bond_of(contact).area * (1.0 - bond_of(contact).adhesion);
  m.upper_height = now.positions[bodies.upper].y();
  return m;
}

void report_step(const SceneObserver& observer, const MoreauJeanStepper& stepper,
                 const StepRecord& record, const WearMeasures& m) {
  observer.step(stepper, record,
                {{"time", m.time},
                 {"damage", m.damage},
                 {"damage_matrix", m.damage_matrix},
                 {"damage_interface", m.damage_interface},
                 {"damage_inclusion", m.damage_inclusion},
                 {"friction", m.friction},
                 {"friction_surface_slip", m.friction_surface_slip},
                 {"third_body", static_cast<double>(m.third_body)},
                 {"third_body_area", m.third_body_area},
                 {"third_body_thickness", m.third_body_thickness},
                 {"upper_height", m.upper_height},
                 {"first_body_qp", m.first_body_qp},
                 {"third_body_qp", m.third_body_qp},
                 {"interface_qp", m.interface_qp},
                 {"decohesion_energy", m.decohesion_energy}});
}

// The shear: the lower body driven at V (reached over -wear_speed_ramp), the measures of each
// step into result.series and the observer.
void shear(MoreauJeanStepper& stepper, ContactSolver& solver, const SceneObserver& observer,
           const WearParameters& p, const WearBodies& bodies, const InitialBonds& initial_bonds,
           WearResult& result) {
  const double h = p.stepping.time_step;
  std::vector<double> adhesion_sum(result.discs);
  for (int step = stepper.steps(); step < p.stepping.steps; ++step) {
    // A sudden start sends a shear wave of strain V/c through the sample, which breaks brittle
    // bonds (strain at peak traction √(w/C)/2R̄) far from the friction surface.
    const double ramp = p.speed_ramp > 0.0 ? std::min(1.0, (step + 1) * h / p.speed_ramp) : 1.0;
    stepper.state().imposed[bodies.lower] = DiscVector(ramp * p.speed, 0.0, 0.0);
    const StepRecord record = stepper.step(solver);
    accumulate(result.totals, record);
    const WearMeasures m =
        measure_step(stepper, record, p, bodies, initial_bonds, result, adhesion_sum);
    result.series.push_back(m);
    result.contacts = record.contacts;
    observer.field("contactor_adhesion", contactor_adhesion(stepper.state().contactors.size(),
                                                            initial_bonds, adhesion_sum));
    report_step(observer, stepper, record, m);
  }
  const std::vector<double> adhesion =
      contactor_adhesion(result.discs, initial_bonds, adhesion_sum);
  result.particle_adhesion.assign(adhesion.begin(), adhesion.end());
}

}  // namespace

WearResult run_wear_scene(const WearParameters& given, ContactSolver& solver,
                          const SceneObserver& observer) {
  check(given);
  const WearParameters p = in_scene_units(given);
  WearResult result;
  WearBodies bodies = sample_with_phases(deposited_sample(p), p, result);
  add_first_bodies(bodies, p);
  const auto table = interaction_table(p);
  if (p.settle_steps > 0) settle(bodies, p, result);

  MoreauJeanOptions options = wear_stepper_options(p.stepping, p, bodies.period);
  options.interactions = table;
  MoreauJeanStepper stepper(std::move(bodies.state), {}, options);
  result.bonds = stepper.create_bonds(p.bonding_distance);
  const InitialBonds initial_bonds = count_initial_bonds(stepper, result);
  observer.start(stepper);
  shear(stepper, solver, observer, p, bodies, initial_bonds, result);
  return result;
}

}  // namespace delassus
