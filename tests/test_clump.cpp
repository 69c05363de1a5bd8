// Rigid clumps of discs (assembly/body_state.hpp): one body, several contactors. Their mass
// properties, their rigid motion, and their contacts (lever arms about the clump's centre of
// mass, periodic images, no self-contact, no contact between two immobile bodies), each against
// a hand-computed value. Solver tolerance τ = 1e-10 as in test_dynamics.cpp; the force checks
// allow 1e-6 relative, far above what τ leaves and far below any modelling error.

#include "assembly/moreau_jean.hpp"
#include "solvers/contact_solver.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace delassus;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kRadius = 0.01;
constexpr double kGravity = 9.81;

Disc test_disc() {
  return make_disc(kRadius, 1000.0, 0.01);
}

ContactSolver tight_nsgs() {
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(1e-10);
  solver.set_max_iterations(200000);
  return solver;
}

// Σ of the normal impulses of the last step's contacts that satisfy `pick`.
template <typename Pick>
Eigen::Vector2d summed_impulse(const MoreauJeanStepper& stepper, Pick pick) {
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  const auto contacts = stepper.contact_set().contacts();
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    if (!pick(contacts[alpha].key)) continue;
    const ContactKinematics& frame = stepper.kinematics()[alpha];
    total +=
        contacts[alpha].impulse.x() * frame.normal + contacts[alpha].impulse.y() * frame.tangent;
  }
  return total;
}

}  // namespace

TEST_CASE("a clump's mass, centre and inertia are the sums over its discs", "[clump]") {
  BodyState state;
  const Disc disc = test_disc();
  const double d = 0.6 * kRadius;  // the two discs overlap: a clump may do that
  const int body = state.add_clump({disc, disc}, {{1.0 - d, 2.0}, {1.0 + d, 2.0}});
  REQUIRE(state.bodies() == 1);
  REQUIRE(state.contactors.size() == 2);
  CHECK_THAT(state.rigid_bodies[body].mass, WithinRel(2.0 * disc.mass, 1e-15));
  CHECK_THAT(state.positions[body].x(), WithinAbs(1.0, 1e-15));
  CHECK_THAT(state.positions[body].y(), WithinAbs(2.0, 1e-15));
  // Parallel axes: 2 (m R²/2 + m d²).
  CHECK_THAT(state.rigid_bodies[body].moment_of_inertia,
             WithinRel(2.0 * (disc.moment_of_inertia + disc.mass * d * d), 1e-14));
  CHECK_THAT(state.contactors[0].offset.x(), WithinAbs(-d, 1e-15));
  CHECK_THAT(state.contactors[1].offset.x(), WithinAbs(d, 1e-15));
  CHECK_THROWS(state.add_clump({disc}, {}));
}

TEST_CASE("a spinning clump without contacts turns rigidly about its centre of mass", "[clump]") {
  BodyState state;
  const Disc disc = test_disc();
  const double d = 3.0 * kRadius;
  const int body = state.add_clump({disc, disc, disc}, {{-d, 0.0}, {d, 0.0}, {0.0, 2.0 * d}});
  const Eigen::Vector2d centre = state.positions[body];
  const double spin = 3.0;  // rad/s
  state.velocities[body] = DiscVector(0.0, 0.0, spin);
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  MoreauJeanStepper stepper(std::move(state), {}, options);
  ContactSolver solver = tight_nsgs();
  for (int step = 0; step < 200; ++step) CHECK(stepper.step(solver).contacts == 0);
  const double angle = spin * stepper.time();
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector2d expected = centre + rotated(stepper.state().contactors[c].offset, angle);
    CHECK_THAT((stepper.state().contactor_centre(c) - expected).norm(), WithinAbs(0.0, 1e-14));
  }
  CHECK_THAT(stepper.state().angles[body], WithinRel(angle, 1e-14));
}

TEST_CASE("a dumbbell clump resting on the floor carries half its weight on each disc", "[clump]") {
  BodyState state;
  state.gravity = {0.0, -kGravity};
  const Disc disc = test_disc();
  const double d = 0.8 * kRadius;  // overlapping discs: no contact between them
  const int body = state.add_clump({disc, disc}, {{-d, kRadius}, {d, kRadius}});
  const double weight = state.rigid_bodies[body].mass * kGravity;
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-4;
  MoreauJeanStepper stepper(std::move(state), {Wall{}}, options);
  ContactSolver solver = tight_nsgs();
  for (int step = 0; step < 20; ++step) {
    const StepRecord record = stepper.step(solver);
    REQUIRE(record.contacts == 2);  // the floor under each disc, never disc against disc
    // The normal split is fixed by the balance of moments; the tangential impulses are not
    // (two floor contacts may pinch the dumbbell with opposite r_t), only their sum is.
    double tangential = 0.0;
    for (const PersistentContact& contact : stepper.contact_set().contacts()) {
      CHECK(contact.key.against_wall);
      CHECK_THAT(contact.impulse.x() / options.time_step, WithinRel(0.5 * weight, 1e-6));
      tangential += contact.impulse.y();
    }
    CHECK_THAT(tangential, WithinAbs(0.0, 1e-6 * weight * options.time_step));
  }
  CHECK(stepper.state().velocities[body].norm() < 1e-9);
}

TEST_CASE("a force-loaded clump plate presses a disc onto the floor", "[clump]") {
  // A plate of three discs side by side with only its y free, pushed down by F, on one disc on
  // the floor: the plate–disc contact carries F + the plate's weight, the floor that plus the
  // disc's weight. The plate is off-centre on the disc, so its contact has a lever arm about the
  // plate's centre of mass; the blocked rotation takes the torque.
  BodyState state;
  state.gravity = {0.0, -kGravity};
  const Disc disc = test_disc();
  const int free_disc = state.add_disc(disc, {0.0, kRadius});
  const int plate =
      state.add_clump({disc, disc, disc},
                      {{0.0, 3 * kRadius}, {2 * kRadius, 3 * kRadius}, {4 * kRadius, 3 * kRadius}});
  const double load = 0.5;  // N
  state.kinds[plate] = {DofKind::blocked, DofKind::imposed_force, DofKind::blocked};
  state.imposed[plate] = DiscVector(0.0, -load, 0.0);
  const double plate_weight = state.rigid_bodies[plate].mass * kGravity;
  const double disc_weight = state.rigid_bodies[free_disc].mass * kGravity;
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-4;
  MoreauJeanStepper stepper(std::move(state), {Wall{}}, options);
  ContactSolver solver = tight_nsgs();
  for (int step = 0; step < 10; ++step) REQUIRE(stepper.step(solver).contacts == 2);
  const double h = options.time_step;
  const Eigen::Vector2d on_floor =
      summed_impulse(stepper, [](const ContactKey& key) { return key.against_wall; }) / h;
  const Eigen::Vector2d from_plate =
      summed_impulse(stepper, [](const ContactKey& key) { return !key.against_wall; }) / h;
  CHECK_THAT(on_floor.y(), WithinRel(load + plate_weight + disc_weight, 1e-6));
  // n points from b to a; of the pair (disc 0, plate contactor 1) a is the free disc, pushed down.
  CHECK_THAT(-from_plate.y(), WithinRel(load + plate_weight, 1e-6));
  CHECK(stepper.state().velocities[plate].norm() < 1e-9);
  CHECK(stepper.state().velocities[free_disc].norm() < 1e-9);
}

TEST_CASE("a disc rests in a pocket of a periodic clump across the seam", "[clump]") {
  // A blocked rough floor made of n touching discs spanning the period L = 2 n R; a free disc at
  // x = 0 sits between the floor's first disc (x = R) and its last one (x = L − R, seen at its
  // image −R): each contact carries half the weight vertically, at 30° from the vertical.
  // With friction the split would be statically indeterminate; the total is checked too.
  constexpr int n = 6;
  const double period = 2.0 * n * kRadius;
  BodyState state;
  state.gravity = {0.0, -kGravity};
  const Disc disc = test_disc();
  std::vector<Disc> parts(n, disc);
  std::vector<Eigen::Vector2d> centres;
  for (int i = 0; i < n; ++i) centres.emplace_back((2 * i + 1) * kRadius, kRadius);
  const int floor = state.add_clump(parts, centres);
  state.kinds[floor] = {DofKind::blocked, DofKind::blocked, DofKind::blocked};
  const int free_disc = state.add_disc(disc, {0.0, kRadius + std::sqrt(3.0) * kRadius});
  const double weight = state.rigid_bodies[free_disc].mass * kGravity;
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-4;
  options.period = period;
  options.friction = 0.0;  // frictionless: the two normal impulses are then unique
  MoreauJeanStepper stepper(std::move(state), {}, options);
  ContactSolver solver = tight_nsgs();
  for (int step = 0; step < 10; ++step) {
    const StepRecord record = stepper.step(solver);
    REQUIRE(record.contacts == 2);  // the clump's own discs touch but never make contacts
  }
  int across_seam = 0;
  for (std::size_t alpha = 0; alpha < 2; ++alpha) {
    const PersistentContact& contact = stepper.contact_set().contacts()[alpha];
    if (contact.key.image != 0) ++across_seam;
    const ContactKinematics& frame = stepper.kinematics()[alpha];
    CHECK_THAT(std::abs(frame.normal.y()), WithinAbs(std::sqrt(3.0) / 2.0, 1e-9));
    CHECK_THAT(contact.impulse.x() * std::abs(frame.normal.y()) / options.time_step,
               WithinRel(0.5 * weight, 1e-6));
  }
  CHECK(across_seam == 1);
  // Body a of each pair is the clump's contactor (lower index): the disc gets −r.
  const Eigen::Vector2d total = -summed_impulse(stepper, [](const ContactKey&) { return true; });
  CHECK_THAT(total.y() / options.time_step, WithinRel(weight, 1e-6));
  CHECK_THAT(total.x() / options.time_step, WithinAbs(0.0, 1e-6 * weight));
  CHECK(stepper.state().velocities[free_disc].norm() < 1e-9);
}

TEST_CASE("two immobile bodies make no contact", "[clump]") {
  // A blocked clump lying on the fixed floor and a velocity-driven disc passing through it:
  // their relative motion is prescribed, no impulse can change it, so detection keeps no pair.
  BodyState state;
  const Disc disc = test_disc();
  const int plate = state.add_clump({disc, disc}, {{0.0, kRadius}, {2 * kRadius, kRadius}});
  state.kinds[plate] = {DofKind::blocked, DofKind::blocked, DofKind::blocked};
  const int driven = state.add_disc(disc, {kRadius, 2.5 * kRadius});
  state.kinds[driven] = {DofKind::imposed_velocity, DofKind::imposed_velocity, DofKind::blocked};
  state.imposed[driven] = DiscVector(0.0, -0.1, 0.0);
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-3;
  MoreauJeanStepper stepper(std::move(state), {Wall{}}, options);
  ContactSolver solver = tight_nsgs();
  for (int step = 0; step < 5; ++step) CHECK(stepper.step(solver).contacts == 0);
}
