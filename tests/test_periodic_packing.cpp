// The periodic-in-x variant of the disc packing (problems/scenes/disc_packing.hpp): dense and at
// rest with every gap measured at the minimum image, contacts across the seam, deterministic, and
// at rest in the periodic Moreau–Jean stepper (assembly/moreau_jean.hpp,
// MoreauJeanOptions::period).

#include "assembly/body_state.hpp"
#include "assembly/moreau_jean.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <tuple>
#include <vector>

using namespace delassus;
using Catch::Matchers::WithinRel;

namespace {

DiscPackingParameters periodic_parameters() {
  DiscPackingParameters parameters;
  parameters.discs = 600;
  parameters.box_width = 20.0;
  parameters.periodic = true;
  parameters.seed = 3;
  return parameters;
}

// x_a − x_b at the minimum image, computed here independently of the library.
Eigen::Vector2d minimum_image_branch(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                     double period) {
  Eigen::Vector2d branch = a - b;
  branch.x() -= period * std::round(branch.x() / period);
  return branch;
}

struct Touch {
  int other;
  Eigen::Vector2d normal;  // unit, from the other disc into this one
};

}  // namespace

TEST_CASE("periodic disc packing: dense, at rest, contacts across the seam, deterministic",
          "[periodic_packing]") {
  const DiscPackingParameters parameters = periodic_parameters();
  const DiscPacking packing = generate_disc_packing(parameters);
  const auto count = static_cast<int>(packing.discs.size());
  const double radius = parameters.mean_radius;
  const double period = parameters.box_width * 2.0 * radius;
  REQUIRE(count == parameters.discs);
  REQUIRE(packing.period.has_value());
  CHECK_THAT(*packing.period, WithinRel(period, 1e-15));
  CHECK(packing.box_width == *packing.period);
  REQUIRE(packing.walls.size() == 1);  // the floor only
  CHECK(packing.walls[kFloorWall].normal == Eigen::Vector2d::UnitY());

  // Every pair at its minimum image, by brute force.
  const double touching = 1e-12 * radius;  // the deposition's rounding, |g| ≲ 1e-13 R̄
  std::vector<std::vector<Touch>> touches(count);
  double smallest_gap = 1.0;
  int seam_touches = 0;
  std::vector<std::tuple<int, int, int>> expected_pairs;  // (disc, other, image), gap < alert
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d& x = packing.centres[i];
    CHECK((x.x() >= 0.0 && x.x() < period));  // stored wrapped into [0, L)
    for (int j = 0; j < i; ++j) {
      const Eigen::Vector2d branch = minimum_image_branch(x, packing.centres[j], period);
      const double gap = branch.norm() - packing.discs[i].radius - packing.discs[j].radius;
      smallest_gap = std::min(smallest_gap, gap);
      if (gap < packing.alert_distance) {
        const auto image =
            static_cast<int>(std::lround((x.x() - branch.x() - packing.centres[j].x()) / period));
        expected_pairs.emplace_back(i, j, image);
      }
      if (std::abs(gap) <= touching) {
        touches[i].push_back({j, branch.normalized()});
        touches[j].push_back({i, -branch.normalized()});
        seam_touches += std::abs(x.x() - packing.centres[j].x()) > 0.5 * period;
      }
    }
  }

  SECTION("no overlap beyond rounding, at the minimum image") {
    CHECK(smallest_gap >= -touching);
  }

  SECTION("every disc rests on the floor or in the cone of two supports") {
    int on_floor = 0, unsupported = 0;
    for (int i = 0; i < count; ++i) {
      if (std::abs(packing.centres[i].y() - packing.discs[i].radius) <= touching) {
        ++on_floor;
        continue;
      }
      // Rest: e_y = α n1 + β n2 with α, β ≥ 0 for two touching neighbours.
      bool carried = false;
      for (const Touch& first : touches[i])
        for (const Touch& second : touches[i]) {
          Eigen::Matrix2d normals;
          normals << first.normal, second.normal;
          if (first.other == second.other) {
            carried = carried || first.normal.y() >= 1.0 - 1e-12;  // straight on top
            continue;
          }
          if (std::abs(normals.determinant()) < 1e-12) continue;
          const Eigen::Vector2d weights = normals.partialPivLu().solve(Eigen::Vector2d::UnitY());
          carried = carried || (weights.minCoeff() >= -1e-12);
        }
      unsupported += !carried;
    }
    CHECK(on_floor > 0);
    CHECK(unsupported == 0);
  }

  SECTION("the contact list is every pair within the alert distance, with its image") {
    std::vector<std::tuple<int, int, int>> listed;
    int floor_contacts = 0;
    for (const PackingContact& contact : packing.contacts) {
      if (contact.against_wall) {
        CHECK(contact.other == kFloorWall);
        CHECK(contact.image == 0);
        ++floor_contacts;
        continue;
      }
      listed.emplace_back(contact.disc, contact.other, contact.image);
    }
    std::sort(expected_pairs.begin(), expected_pairs.end());
    CHECK(listed == expected_pairs);
    // Two supports per disc, one for a floor disc: at least 2 N − floor discs contacts.
    CHECK(static_cast<int>(packing.contacts.size()) >= 2 * count - floor_contacts);
  }

  SECTION("discs near x = 0 and x = L rest on each other across the seam") {
    CHECK(seam_touches >= 1);
    int seam_contacts = 0;
    const std::vector<ContactKinematics> kinematics = packing_contact_kinematics(packing);
    for (std::size_t alpha = 0; alpha < packing.contacts.size(); ++alpha) {
      const PackingContact& contact = packing.contacts[alpha];
      if (contact.against_wall || contact.image == 0) continue;
      ++seam_contacts;
      // The frame is the minimum image's: its gap is the brute-force gap, not ~L.
      const Eigen::Vector2d branch = minimum_image_branch(packing.centres[contact.disc],
                                                          packing.centres[contact.other], period);
      CHECK(std::abs(kinematics[alpha].gap - (branch.norm() - packing.discs[contact.disc].radius -
                                              packing.discs[contact.other].radius)) <=
            1e-15 * period);
      CHECK((kinematics[alpha].normal - branch.normalized()).norm() <= 1e-12);
    }
    CHECK(seam_contacts >= seam_touches);
    // And the contact problem of the packing assembles with them.
    const ContactProblem problem = assemble_packing_problem(packing, parameters);
    CHECK(problem.contacts() == static_cast<PetscInt>(packing.contacts.size()));
    CHECK_NOTHROW(problem.validate());
  }

  SECTION("solid fraction of a loose random packing") {
    double top = 0.0, solid = 0.0;
    for (int i = 0; i < count; ++i) {
      top = std::max(top, packing.centres[i].y() + packing.discs[i].radius);
      solid += std::numbers::pi * packing.discs[i].radius * packing.discs[i].radius;
    }
    const double fraction = solid / (period * top);
    std::printf("periodic packing: %d discs, L = %g m, %zu contacts, solid fraction %.3f\n", count,
                period, packing.contacts.size(), fraction);
    // Up to the highest top (the rough free surface lowers it): 0.7–0.8, as in the box variant.
    CHECK(fraction >= 0.70);
    CHECK(fraction <= 0.82);
  }

  SECTION("the same seed gives the same packing, another seed another one") {
    const DiscPacking again = generate_disc_packing(parameters);
    CHECK(again.centres == packing.centres);
    CHECK(again.contacts == packing.contacts);
    DiscPackingParameters other = parameters;
    other.seed = parameters.seed + 1;
    CHECK(generate_disc_packing(other).centres != packing.centres);
  }

  SECTION("a period shorter than the stepper's three cells is refused") {
    DiscPackingParameters narrow = parameters;
    narrow.box_width = 3.5;  // < 3 (1 + 0.2) + 1.5e-3
    CHECK_THROWS_AS(generate_disc_packing(narrow), Error);
    narrow.box_width = 3.61;
    CHECK_NOTHROW(generate_disc_packing(narrow));
  }
}

TEST_CASE("a periodic packing stays at rest in the periodic Moreau-Jean stepper",
          "[periodic_packing]") {
  DiscPackingParameters parameters = periodic_parameters();
  parameters.discs = 200;
  parameters.box_width = 12.0;
  const DiscPacking packing = generate_disc_packing(parameters);
  // Numbered from the top down, so NSGS carries the weight down the bed in one sweep.
  BodyState state = packing_body_state(packing, parameters.gravity, true);
  const std::vector<Eigen::Vector2d> initial_positions = state.positions;
  MoreauJeanOptions options;
  options.time_step = parameters.time_step;
  options.alert_distance = packing.alert_distance;
  options.period = *packing.period;
  // Sequential deposition makes each disc stable on its supports taken as fixed; the bed as a
  // whole is then a frictional equilibrium only for μ large enough. At the scene's μ = 0.3 a
  // few discs of this bed slip, accelerating at ≈ 0.7 % of g (measured: max speed 7.7e-5,
  // 3.4e-4, 5.7e-4 m/s after steps 1, 5, 8); at μ = 1 none does (2.6e-7 m/s, steady).
  options.friction = options.wall_friction = 1.0;
  MoreauJeanStepper stepper(std::move(state), packing.walls, options);
  ContactSolver solver;
  solver.set_type("nsgs");
  constexpr double kTolerance = 1e-5;  // 1e-6 is not reached in 1e6 sweeps
  solver.set_tolerance(kTolerance);
  solver.set_max_iterations(1000000);

  const double g = parameters.gravity, h = parameters.time_step;
  double max_speed = 0.0;
  int seam_contacts = 0;
  constexpr int kSteps = 5;
  for (int step = 0; step < kSteps; ++step) {
    const StepRecord record = stepper.step(solver);
    CHECK(record.solved);
    CHECK(record.error <= kTolerance);
    for (const DiscVector& v : stepper.state().velocities)
      max_speed = std::max(max_speed, v.head<2>().norm());
    if (step == 0)
      for (const PersistentContact& contact : stepper.contact_set().contacts())
        seam_contacts += !contact.key.against_wall && contact.key.image != 0;
  }
  std::printf("periodic packing in the stepper: max speed %.3g m/s after 5 steps (g h = %.3g)\n",
              max_speed, g * h);
  CHECK(seam_contacts >= 1);
  // At rest: the contacts take the weight each step, so the discs keep a speed far below the
  // g h a step of free fall would give; what is left comes from the solve's error (measured
  // 2.6e-7 m/s ≈ 3e-5 g h, not growing), checked at 1e-3 g h.
  const double speed_level = 1e-3 * g * h;
  CHECK(max_speed <= speed_level);
  // And they stayed put: no disc moved more than that speed over the steps.
  double moved = 0.0;
  for (std::size_t k = 0; k < initial_positions.size(); ++k)
    moved = std::max(moved, (stepper.state().positions[k] - initial_positions[k]).norm());
  CHECK(moved <= kSteps * h * speed_level);
}
