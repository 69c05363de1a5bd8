// The wear laws in the time stepper (assembly/moreau_jean.hpp with an InteractionTable): bonds
// created at t = 0, kept at any distance while β > 0, damaged by eq. (4) after each step, broken
// at the cut-off; the cohesive contact law on unbonded contacts within d_w. Each against the
// analytic value of laws/cohesive_zone_law.hpp, with the tolerance stated.
//
// Units: a bond of S = t R = 1e-6 m² with C_n = C_t = 1e12 Pa/m and w = 1 J/m², so
// δ_c = √(w/C) = 1 µm and the peak force √(w C) S = 1 N; opened at V = 1 mm/s with h = 1 µs,
// h V = δ_c / 1000 (the law-level tests show the error is first order in h V / δ_c: 1.3e-3).

#include "assembly/moreau_jean.hpp"
#include "cli_runner.hpp"
#include "hdf5_dataset.hpp"
#include "scratch_directory.hpp"
#include "solvers/contact_solver.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

using namespace delassus;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kRadius = 1e-3, kDepth = 1e-3;
constexpr double kStiffness = 1e12, kEnergy = 1.0;
constexpr double kSpeed = 1e-3, kStep = 1e-6;

CohesiveZoneParameters bond_parameters() {
  CohesiveZoneParameters p;
  p.normal_stiffness = kStiffness;
  p.tangential_stiffness = kStiffness;
  p.decohesion_energy = kEnergy;
  p.breaking_adhesion = 1e-3;
  return p;
}

ContactSolver tight_nsgs() {
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(1e-10);
  solver.set_max_iterations(10000);
  return solver;
}

// A disc driven at `velocity` (x, y; rotation blocked), bonded at gap 0 to the fixed floor.
MoreauJeanStepper driven_bond(const Eigen::Vector2d& velocity) {
  BodyState state;
  const int disc = state.add_disc(make_disc(kRadius, 2600.0, kDepth), {0.0, kRadius});
  state.kinds[disc] = {DofKind::imposed_velocity, DofKind::imposed_velocity, DofKind::blocked};
  state.imposed[disc] = DiscVector(velocity.x(), velocity.y(), 0.0);
  auto table = std::make_shared<InteractionTable>(1, kDepth);
  table->set(0, 0, {0.0, cohesive_zone_bond(bond_parameters())});
  MoreauJeanOptions options;
  options.time_step = kStep;
  options.alert_distance = 1e-7;
  options.interactions = table;
  MoreauJeanStepper stepper(std::move(state), {Wall{}}, options);
  REQUIRE(stepper.create_bonds(1e-9) == 1);
  return stepper;
}

struct CurvePoint {
  double jump, traction, adhesion;
};

// Drives the bond until it breaks (or `max_steps`); the traction is −r/(h S) along the driven
// direction (component 0: normal, 1: tangential), the jump that of the contact at the step's end.
std::vector<CurvePoint> open_until_broken(MoreauJeanStepper& stepper, int component,
                                          int max_steps) {
  ContactSolver solver = tight_nsgs();
  const double area = kDepth * kRadius;
  std::vector<CurvePoint> curve{{0.0, 0.0, 1.0}};
  for (int step = 0; step < max_steps; ++step) {
    const StepRecord record = stepper.step(solver);
    const PersistentContact& contact = stepper.contact_set().contacts()[0];
    const double sign = component == 0 ? 1.0 : -1.0;  // t = (−n_y, n_x) = −e_x on the floor
    const double jump = component == 0 ? stepper.current_gap(contact.key) - 0.0
                                       : sign * bond_of(contact).tangential_jump;
    curve.push_back(
        {jump, -sign * contact.impulse[component] / (kStep * area), bond_of(contact).adhesion});
    if (record.broken == 1) break;
  }
  return curve;
}

}  // namespace

TEST_CASE("a bond opened at constant velocity in the stepper: peak, softening and energy w S",
          "[bond_dynamics]") {
  const auto [component, velocity] = GENERATE(table<int, Eigen::Vector2d>({
      {0, Eigen::Vector2d(0.0, kSpeed)},  // pure opening
      {1, Eigen::Vector2d(kSpeed, 0.0)},  // pure shear
  }));
  MoreauJeanStepper stepper = driven_bond(velocity);
  const std::vector<CurvePoint> curve = open_until_broken(stepper, component, 100000);
  REQUIRE(curve.back().adhesion == 0.0);  // broke at the cut-off β = 1e-3: δ = √1000 δ_c
  const double critical = std::sqrt(kEnergy / kStiffness);
  const double peak = std::sqrt(kEnergy * kStiffness);
  std::size_t top = 0;
  double energy = 0.0;
  for (std::size_t k = 1; k < curve.size(); ++k) {
    if (curve[k].traction > curve[top].traction) top = k;
    energy +=
        0.5 * (curve[k].traction + curve[k - 1].traction) * (curve[k].jump - curve[k - 1].jump);
    CHECK(curve[k].adhesion <= curve[k - 1].adhesion);  // never heals
  }
  std::printf(
      "component %d: %zu steps, peak %.6g Pa at %.6g m (analytic %.6g at %.6g); energy "
      "%.6g J/m^2 (w = %.6g, of which the tail beyond the cut-off %.3g)\n",
      component, curve.size() - 1, curve[top].traction, curve[top].jump, peak, critical, energy,
      kEnergy, 0.5e-3 * kEnergy);
  CHECK_THAT(curve[top].traction, WithinRel(peak, 1e-2));
  CHECK_THAT(curve[top].jump, WithinRel(critical, 1e-2));
  // The work to the cut-off misses ½ β_cut w of the tail: w (1 − 5e-4), within 1 %.
  CHECK_THAT(energy, WithinRel(kEnergy * (1.0 - 0.5e-3), 1e-2));
  // Softening w²/(C δ³) from 2 δ_c on, within 1 %.
  for (const CurvePoint& point : curve)
    if (point.jump > 2.0 * critical && point.adhesion > 0.0)
      CHECK_THAT(point.traction,
                 WithinRel(kEnergy * kEnergy / (kStiffness * std::pow(point.jump, 3)), 1e-2));
}

TEST_CASE("unloading a damaged bond is elastic with stiffness beta^2 C and beta does not heal",
          "[bond_dynamics]") {
  MoreauJeanStepper stepper = driven_bond({0.0, kSpeed});
  ContactSolver solver = tight_nsgs();
  const double critical = std::sqrt(kEnergy / kStiffness);
  // Open to 2 δ_c (β = 1/4), then close at the same speed to δ_c.
  while (stepper.current_gap(stepper.contact_set().contacts()[0].key) < 2.0 * critical)
    stepper.step(solver);
  const double damaged = bond_of(stepper.contact_set().contacts()[0]).adhesion;
  CHECK_THAT(damaged, WithinRel(0.25, 2e-3));
  stepper.state().imposed[0].y() = -kSpeed;
  stepper.state().velocities[0].y() = -kSpeed;
  const double area = kDepth * kRadius;
  int checked = 0;
  while (stepper.current_gap(stepper.contact_set().contacts()[0].key) > critical) {
    stepper.step(solver);
    const PersistentContact& contact = stepper.contact_set().contacts()[0];
    const double jump = stepper.current_gap(contact.key);
    CHECK(bond_of(contact).adhesion == damaged);
    // R_coh uses δ at the step's end: the traction is β² C δ to the jump's rounding.
    CHECK_THAT(-contact.impulse.x() / (kStep * area),
               WithinRel(damaged * damaged * kStiffness * jump, 1e-6));
    ++checked;
  }
  CHECK(checked > 900);
}

TEST_CASE("the cohesive contact law holds a disc up to the pull-off force gamma",
          "[bond_dynamics]") {
  // A free disc resting on the floor, without gravity, pulled up by F; γ = 1e-3 N, d_w = 1 µm.
  const double gamma = 1e-3;
  for (const double ratio : {0.5, 0.99, 1.01, 2.0}) {
    BodyState state;
    const Disc disc = make_disc(kRadius, 2600.0, kDepth);
    state.add_disc(disc, {0.0, kRadius});
    state.kinds[0] = {DofKind::free, DofKind::imposed_force, DofKind::free};
    state.imposed[0] = DiscVector(0.0, ratio * gamma, 0.0);
    auto table = std::make_shared<InteractionTable>(1, kDepth);
    table->set(0, 0, {0.3, cohesive_contact(CohesiveContactParameters{gamma, 1e-6, 0.3})});
    MoreauJeanOptions options;
    options.time_step = 1e-4;
    options.alert_distance = 1e-5;
    options.interactions = table;
    MoreauJeanStepper stepper(std::move(state), {Wall{}}, options);
    ContactSolver solver = tight_nsgs();
    stepper.step(solver);
    const double h = options.time_step;
    const double vy = stepper.state().velocities[0].y();
    const double rn = stepper.contact_set().contacts()[0].impulse.x();
    INFO("F / gamma = " << ratio);
    if (ratio < 1.0) {
      CHECK_THAT(vy, WithinAbs(0.0, 1e-12));
      CHECK_THAT(rn / h, WithinRel(-ratio * gamma, 1e-8));
    } else {
      CHECK_THAT(rn / h, WithinRel(-gamma, 1e-8));  // the whole attraction, and it leaves
      CHECK_THAT(vy, WithinRel(h * (ratio - 1.0) * gamma / disc.mass, 1e-8));
    }
  }
}

TEST_CASE("bonds stay contacts beyond the alert distance until they break", "[bond_dynamics]") {
  MoreauJeanStepper stepper = driven_bond({0.0, kSpeed});
  ContactSolver solver = tight_nsgs();
  // The alert distance is 0.1 µm: by 1000 steps (1 µm) the pair is far beyond it.
  for (int step = 0; step < 1000; ++step) REQUIRE(stepper.step(solver).contacts == 1);
  CHECK(stepper.current_gap(stepper.contact_set().contacts()[0].key) > 5 * 1e-7);
  CHECK(bond_of(stepper.contact_set().contacts()[0]).active());
  CHECK_THROWS(MoreauJeanStepper(BodyState{}, {}, MoreauJeanOptions{}).create_bonds(1e-9));
}

TEST_CASE("delassus run -scene bond writes its curve and refuses a bad path",
          "[bond_dynamics][cli]") {
  const auto directory = delassus::testing::scratch_directory("bond_scene");
  const std::string output = (directory / "bond.h5").string();
  const auto run = delassus::testing::run_cli("run -scene bond -dt 1e-5 -output " + output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.output, Catch::Contains("bond: broken after 3163 steps"));
  const auto opening = delassus::testing::read_dataset<double>(output, "/scene/opening");
  const auto traction = delassus::testing::read_dataset<double>(output, "/scene/traction_normal");
  REQUIRE(opening.size() == 3163);
  REQUIRE(traction.size() == 3163);
  // At h V = δ_c / 100 the peak is within 1 % (docs/wear-laws.md, h table).
  CHECK_THAT(*std::max_element(traction.begin(), traction.end()),
             WithinRel(std::sqrt(kEnergy * kStiffness), 1.01e-2));
  const auto bad = delassus::testing::run_cli("run -scene bond -bond_angle 100");
  CHECK(bad.status == 1);
  CHECK_THAT(bad.output, Catch::Contains("option -bond_angle: value 100 is not allowed"));
}
