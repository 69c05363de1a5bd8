// NSCD dynamics (assembly/moreau_jean.hpp) and its validation scenes
// (problems/scenes/validation/validation_scenes.hpp), each against its analytic value with the
// tolerance stated. The solver is NSGS at a common-error tolerance τ = 1e-10; that error is
// relative to max(‖q‖, ‖r‖, ‖u‖), here ‖q‖ ≈ g h (velocities dominate impulses in SI units for
// these light discs), so a contact's velocity is right to ≈ τ g h and its impulse to ≈ τ g h
// times W⁻¹'s scale; the tolerances below are those levels with a margin stated per test.

#include "assembly/moreau_jean.hpp"
#include "cli_runner.hpp"
#include "deposited_packing.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"
#include "scratch_directory.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

using namespace delassus;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using delassus::testing::CommandResult;
using delassus::testing::count_lines;
using delassus::testing::run_cli;

namespace {

constexpr double kTolerance = 1e-10;  // τ

ContactSolver nsgs_solver(double tolerance = kTolerance, int max_iterations = 200000) {
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(max_iterations);
  return solver;
}

}  // namespace

TEST_CASE("drop: a disc hits the floor inelastically, then rests without bounce or overlap",
          "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  const DropParameters parameters;
  std::vector<StepRecord> records;
  const DropResult result = run_drop_scene(parameters, solver, recording_observer(records));
  const double h = parameters.stepping.time_step;
  const double g = parameters.gravity;
  REQUIRE(result.impact_time > 0.0);
  // The contact acts in the step where the discrete free flight would cross the floor.
  CHECK(std::abs(result.impact_time - result.analytic_impact_time) <= 2.0 * h);
  CHECK_THAT(result.impact_velocity, WithinRel(std::sqrt(2.0 * g * parameters.height), 0.02));
  // No overlap and no bounce beyond the solver's velocity error τ g h per step, × 10.
  const double velocity_level = 10.0 * kTolerance * (result.impact_velocity + g * h);
  CHECK(result.max_penetration <= velocity_level * h * parameters.stepping.steps);
  CHECK(result.max_rebound_velocity <= velocity_level);
  CHECK(std::abs(result.final_gap) <= velocity_level * h * parameters.stepping.steps);
  CHECK(result.final_velocity <= velocity_level);
  // At rest the floor carries the weight: r_n/h = m g to τ g (q's scale) × 10, relative 1e-6.
  CHECK_THAT(result.rest_force, WithinRel(result.weight, 1e-6));
  CHECK(result.totals.max_error <= kTolerance);
  CHECK(records.size() == static_cast<std::size_t>(parameters.stepping.steps));
  CHECK(records.front().reason == "NO_CONTACTS");  // falling from 5 cm: out of reach at first
}

TEST_CASE("drop: no overlap and no bounce for theta in [0.5, 1]", "[dynamics]") {
  for (const double theta : {0.5, 0.75, 1.0}) {
    ContactSolver solver = nsgs_solver();
    DropParameters parameters;
    parameters.stepping.theta = theta;
    parameters.stepping.steps = 150;
    const DropResult result = run_drop_scene(parameters, solver);
    INFO("theta = " << theta);
    const double velocity_level =
        10.0 * kTolerance * (result.impact_velocity + parameters.gravity * 1e-3);
    CHECK(result.impact_time > 0.0);
    CHECK(result.max_penetration <= velocity_level * 1e-3 * 150);
    CHECK(result.max_rebound_velocity <= velocity_level);
    CHECK_THAT(result.rest_force, WithinRel(result.weight, 1e-6));
  }
}

TEST_CASE("incline: rolling without slipping when mu >= tan(alpha)/3", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  InclineParameters parameters;
  parameters.angle_degrees = 30.0;
  parameters.friction = 0.5;  // tan 30° / 3 = 0.192
  const InclineResult result = run_incline_scene(parameters, solver);
  REQUIRE(result.rolls);
  const double g = parameters.gravity, alpha = std::numbers::pi / 6.0;
  CHECK_THAT(result.analytic_acceleration, WithinRel(2.0 / 3.0 * g * std::sin(alpha), 1e-15));
  // Constant accelerations: the discrete velocities are exact to the solver's error; 1e-6.
  CHECK_THAT(result.acceleration, WithinRel(result.analytic_acceleration, 1e-6));
  CHECK_THAT(result.angular_acceleration, WithinRel(result.analytic_angular_acceleration, 1e-6));
  CHECK(std::abs(result.slip_velocity) <= 1e-8);  // m/s, vs v(T) ≈ 0.33 m/s
  CHECK(result.max_gap <= 1e-12);                 // m: it stays on the incline
}

TEST_CASE("incline: sliding with the Coulomb accelerations when mu < tan(alpha)/3", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  InclineParameters parameters;
  parameters.angle_degrees = 40.0;
  parameters.friction = 0.1;  // tan 40° / 3 = 0.280
  const InclineResult result = run_incline_scene(parameters, solver);
  REQUIRE_FALSE(result.rolls);
  const double g = parameters.gravity, alpha = 40.0 * std::numbers::pi / 180.0;
  CHECK_THAT(result.analytic_acceleration,
             WithinRel(g * (std::sin(alpha) - 0.1 * std::cos(alpha)), 1e-15));
  CHECK_THAT(result.acceleration, WithinRel(result.analytic_acceleration, 1e-6));
  CHECK_THAT(result.angular_acceleration,
             WithinRel(2.0 * 0.1 * g * std::cos(alpha) / parameters.radius, 1e-6));
  CHECK(result.slip_velocity > 0.1);  // it really slides
  CHECK(result.max_gap <= 1e-12);
}

TEST_CASE("incline at the rolling threshold rolls; a hair below it slides", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  InclineParameters parameters;
  parameters.stepping.steps = 20;
  const double threshold = std::tan(parameters.angle_degrees * std::numbers::pi / 180.0) / 3.0;
  parameters.friction = threshold * 1.01;
  CHECK(run_incline_scene(parameters, solver).rolls);
  parameters.friction = threshold * 0.9;
  const InclineResult sliding = run_incline_scene(parameters, solver);
  CHECK_FALSE(sliding.rolls);
  CHECK_THAT(sliding.acceleration, WithinRel(sliding.analytic_acceleration, 1e-6));
}

TEST_CASE("column: each contact carries the weight above it", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  ColumnParameters parameters;
  std::vector<StepRecord> records;
  const ColumnResult result = run_column_scene(parameters, solver, recording_observer(records));
  const double disc_weight = result.column_weight / parameters.discs;
  CHECK(result.contacts == parameters.discs);  // floor + n − 1 pairs
  CHECK_THAT(result.floor_force, WithinRel(result.column_weight, 1e-6));
  // |r_n/h − weight above| over all steps and contacts ≤ 1e-6 m g (solver error τ times
  // W⁻¹'s scale ~ n² for a column, with margin); r_t = 0 likewise.
  CHECK(result.max_force_deviation <= 1e-6 * disc_weight);
  CHECK(result.max_tangential_force <= 1e-6 * disc_weight);
  CHECK(result.max_velocity <= 1e-9);  // m/s: it stays at rest
  // The contact set never changes, so W's pattern is built once and refilled.
  REQUIRE(records.size() == 20);
  CHECK_FALSE(records[0].pattern_reused);
  for (std::size_t k = 1; k < records.size(); ++k) {
    CHECK(records[k].pattern_reused);
    CHECK(records[k].added == 0);
  }
  // Warm start: after the first step the previous r already solves the problem.
  CHECK(records.back().iterations < records.front().iterations);
}

TEST_CASE("chain: a struck chain moves as one, momentum conserved", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  ChainParameters parameters;
  const ChainResult result = run_chain_scene(parameters, solver);
  CHECK(result.impact_step == 3);  // from 2.5 h V: two free steps, then the impact
  CHECK_THAT(result.analytic_velocity, WithinRel(parameters.velocity / 6.0, 1e-15));
  // Internal impulses cancel exactly in Hᵀ r: momentum to rounding.
  CHECK_THAT(result.momentum_after, WithinRel(result.momentum_before, 1e-12));
  CHECK_THAT(result.common_velocity, WithinRel(result.analytic_velocity, 1e-8));
  CHECK(result.max_velocity_deviation <= 1e-8 * parameters.velocity);
  CHECK(result.max_penetration <= 1e-12);  // m
}

TEST_CASE("periodic x: two discs collide head-on across the seam", "[dynamics]") {
  const double radius = 0.01, period = 0.1, h = 1e-3, speed = 1.0;
  const Disc disc = make_disc(radius, 1000.0, 0.01);
  BodyState state;
  const double gap = 2.5 * h * 2.0 * speed;
  // Disc 0 at the left edge moving left, disc 1 at the right edge moving right: they meet at
  // x = 0 ≡ L. Without the image shift disc 1 would sit 0.08 m to the right of disc 0.
  state.add_disc(disc, {radius + 0.5 * gap, 0.0}, DiscVector(-speed, 0.0, 0.0));
  state.add_disc(disc, {period - radius - 0.5 * gap, 0.0}, DiscVector(speed, 0.0, 0.0));
  MoreauJeanOptions options;
  options.time_step = h;
  options.alert_distance = 4.0 * h * 2.0 * speed;
  options.period = period;
  MoreauJeanStepper stepper(std::move(state), {}, options);
  ContactSolver solver = nsgs_solver();
  for (int step = 0; step < 8; ++step) stepper.step(solver);
  REQUIRE(stepper.contact_set().size() == 1);
  const PersistentContact& contact = stepper.contact_set().contacts()[0];
  CHECK(contact.key.image == -1);  // b seen at x_b − L
  CHECK(contact.impulse.x() >= 0.0);
  // Equal masses, head-on, inelastic: both stop, and they do not overlap.
  CHECK(std::abs(stepper.state().velocities[0][0]) <= 1e-8);
  CHECK(std::abs(stepper.state().velocities[1][0]) <= 1e-8);
  CHECK(stepper.current_gap(contact.key) >= -1e-12);
  CHECK(stepper.current_gap(contact.key) <= 1e-12);
}

TEST_CASE("dof kinds: blocked, imposed velocity and imposed force", "[dynamics]") {
  const Disc disc = make_disc(0.01, 1000.0, 0.01);
  BodyState state;
  state.gravity = {0.0, -9.81};
  const int blocked = state.add_disc(disc, {0.0, 0.5});
  state.kinds[blocked] = {DofKind::blocked, DofKind::blocked, DofKind::blocked};
  const int driven = state.add_disc(disc, {1.0, 0.01});  // on the floor, dragged along x
  state.kinds[driven] = {DofKind::imposed_velocity, DofKind::free, DofKind::free};
  state.imposed[driven] = DiscVector(0.3, 0.0, 0.0);
  const int pushed = state.add_disc(disc, {2.0, 0.5});  // falls, pushed sideways by 2 N
  state.kinds[pushed] = {DofKind::imposed_force, DofKind::free, DofKind::free};
  state.imposed[pushed] = DiscVector(2.0, 0.0, 0.0);
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-4;
  MoreauJeanStepper stepper(std::move(state), {Wall{{0.0, 0.0}, {0.0, 1.0}}}, options);
  ContactSolver solver = nsgs_solver();
  const int steps = 50;
  for (int step = 0; step < steps; ++step) stepper.step(solver);
  const double time = steps * 1e-3;
  const BodyState& after = stepper.state();
  CHECK(after.positions[blocked] == Eigen::Vector2d(0.0, 0.5));
  CHECK(after.velocities[blocked] == DiscVector::Zero());
  CHECK_THAT(after.positions[driven].x(), WithinRel(1.0 + 0.3 * time, 1e-12));
  CHECK_THAT(after.positions[driven].y(), WithinAbs(0.01, 1e-12));  // rests on the floor
  CHECK_THAT(after.velocities[pushed][0], WithinRel(2.0 / disc.mass * time, 1e-12));
  CHECK_THAT(after.velocities[pushed][1], WithinRel(-9.81 * time, 1e-12));
}

TEST_CASE("a solve that does not converge stops the run, naming step, reason and error",
          "[dynamics]") {
  ContactSolver solver = nsgs_solver(1e-14, 1);
  ColumnParameters parameters;
  try {
    run_column_scene(parameters, solver);
    FAIL("the run went on");
  } catch (const Error& error) {
    const std::string message = error.what();
    CHECK_THAT(message, Catch::Contains("step 1 "));
    CHECK_THAT(message, Catch::Contains("DIVERGED_MAX_IT"));
    CHECK_THAT(message, Catch::Contains("error "));
  }
}

TEST_CASE("scene and stepper parameters out of range are refused by name", "[dynamics]") {
  ContactSolver solver = nsgs_solver();
  InclineParameters incline;
  incline.angle_degrees = 95.0;
  CHECK_THROWS_WITH(run_incline_scene(incline, solver), Catch::Contains("-incline_angle"));
  ColumnParameters column;
  column.stepping.theta = 1.5;
  CHECK_THROWS_WITH(run_column_scene(column, solver), Catch::Contains("-theta"));
  ChainParameters chain;
  chain.discs = 0;
  CHECK_THROWS_WITH(run_chain_scene(chain, solver), Catch::Contains("-chain_discs"));
  DropParameters drop;
  drop.stepping.time_step = -1.0;
  CHECK_THROWS_WITH(run_drop_scene(drop, solver), Catch::Contains("-dt"));
  MoreauJeanOptions options;
  options.theta = -0.1;
  CHECK_THROWS_WITH(MoreauJeanStepper(BodyState{}, {}, options), Catch::Contains("theta"));
}

TEST_CASE("a deposited packing stays at rest over warm-started steps on a kept pattern",
          "[dynamics]") {
  DiscPackingParameters parameters;
  parameters.discs = 100;
  parameters.box_width = 8.0;
  parameters.top_load = 0.0;
  const DiscPacking packing = generate_disc_packing(parameters);
  MoreauJeanStepper stepper = delassus::testing::deposited_packing_stepper(parameters);
  // Dense packings are hard for NSGS (DESIGN.md: 1e5-1e6 sweeps for 1e-8); 1e-6 keeps it fast.
  ContactSolver solver = nsgs_solver(1e-6, 200000);
  std::vector<StepRecord> records;
  for (int step = 0; step < 3; ++step) records.push_back(stepper.step(solver));
  CHECK(records[0].contacts == static_cast<int>(packing.contacts.size()));
  CHECK(records[2].pattern_reused);
  CHECK(records[2].iterations < records[0].iterations);  // warm start
  double max_speed = 0.0;
  for (const DiscVector& velocity : stepper.state().velocities)
    max_speed = std::max(max_speed, velocity.head<2>().norm());
  // Free fall in one step would be g h ≈ 1e-2 m/s; the packing holds to the solver's error
  // τ ‖q‖ (‖q‖ ≈ √N g h) times W⁻¹'s amplification, checked at 1e-3 g h.
  CHECK(max_speed <= 1e-3 * parameters.gravity * parameters.time_step);
}

TEST_CASE("delassus run prints measured vs analytic and refuses bad values by name",
          "[dynamics][cli]") {
  CommandResult result = run_cli("run -scene column -column_discs 4 -steps 5 -theta 1");
  CHECK(result.status == 0);
  CHECK_THAT(result.output, Catch::Contains("column: floor force"));
  CHECK_THAT(result.output, Catch::Contains("5 steps"));
  result = run_cli("run -scene incline -incline_angle 0");
  CHECK(result.status == 1);
  CHECK_THAT(result.output, Catch::Contains("option -incline_angle: value 0 is not allowed"));
  result = run_cli("run -scene spiral");
  CHECK(result.status == 1);
  CHECK_THAT(result.output, Catch::Contains("option -scene"));
  // The failed step's problem is written for replay: into a scratch folder, not the cwd.
  const std::string prefix = (delassus::testing::scratch_directory("run_cli") / "column").string();
  result = run_cli("run -scene column -cs_max_it 1 -cs_tol 1e-15 -cs_dump_prefix " + prefix);
  CHECK(result.status == 1);
  CHECK_THAT(result.output, Catch::Contains("step 1 "));
  CHECK(std::filesystem::exists(prefix + "-failed-1.hdf5"));
  result = run_cli("run -help");
  CHECK(result.status == 0);
  CHECK_THAT(result.output, Catch::Contains("-incline_friction"));
  CHECK_THAT(result.output, Catch::Contains("-chain_velocity"));
}

// Not run by default ("[.]"): where a step's time goes on deposited packings of growing size,
// the figures quoted in assembly/moreau_jean.hpp. ./delassus_tests "[dynamics_cost]"
TEST_CASE("cost of one step on deposited packings", "[.][dynamics_cost]") {
  for (const int discs : {1000, 4000}) {
    DiscPackingParameters parameters;
    parameters.discs = discs;
    parameters.box_width = std::sqrt(static_cast<double>(discs));
    MoreauJeanStepper stepper = delassus::testing::deposited_packing_stepper(parameters);
    ContactSolver solver = nsgs_solver(1e-3, 1000000);
    for (int step = 0; step < 3; ++step) {
      const StepRecord r = stepper.step(solver);
      std::printf(
          "%5d discs step %d: %5d contacts, pattern %s, detect %.2f ms, assemble %.2f ms, "
          "solve %.1f ms (%d it), update %.2f ms\n",
          discs, r.step, r.contacts, r.pattern_reused ? "kept " : "built", 1e3 * r.seconds_detect,
          1e3 * r.seconds_assemble, 1e3 * r.seconds_solve, r.iterations, 1e3 * r.seconds_update);
    }
  }
}
