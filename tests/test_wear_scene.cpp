// The wear scene (problems/wear/wear_scene.hpp): built as stated (phases, bonds, first bodies),
// its measures within their ranges and consistent, its options refused by name; a short run.
// What it shows physically (damage trends against the paper) is issue 6's, not asserted here.

#include "cli_runner.hpp"
#include "hdf5_dataset.hpp"
#include "problem_builders.hpp"
#include "problems/wear/wear_scene.hpp"
#include "scratch_directory.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace delassus;

TEST_CASE("a short wear run: bonds, phases, measures in range", "[wear]") {
  WearParameters parameters;
  parameters.stepping.steps = 30;
  parameters.settle_steps = 40;
  ContactSolver solver = delassus::testing::dense_packing_solver();
  const WearResult r = run_wear_scene(parameters, solver);
  std::printf("wear: %d discs, %d in inclusions, %d bonds; damage after 30 steps %.4f\n", r.discs,
              r.inclusion_discs, r.bonds, r.series.back().damage);
  // 20 × 10 µm of discs of R̄ = 0.375 µm at a solid fraction near 0.8: about 360 discs.
  CHECK(r.discs > 300);
  CHECK(r.discs < 420);
  // Geometry 1 bands: about 10 % of the area, so 5–20 % of the discs.
  CHECK(r.inclusion_discs > 0.05 * r.discs);
  CHECK(r.inclusion_discs < 0.20 * r.discs);
  // Every touching pair of the settled bed is bonded: at least two per disc (each rests on two).
  CHECK(r.bonds >= 2 * r.discs - 30);
  REQUIRE(r.series.size() == 30);
  double previous = 0.0;
  for (const WearMeasures& m : r.series) {
    CHECK(m.damage >= previous);  // bonds never heal
    previous = m.damage;
    for (const double d : {m.damage, m.damage_matrix, m.damage_interface, m.damage_inclusion}) {
      CHECK(d >= 0.0);
      CHECK(d <= 1.0);
    }
    CHECK(std::isfinite(m.friction));
    CHECK(m.third_body >= 0);
    CHECK(m.third_body <= r.discs);
    // No third body, no interface: its stress is undefined, not zero.
    if (m.third_body == 0) CHECK(std::isnan(m.interface_qp));
    // The interface's contacts are among the first body's and the third body's.
    if (std::isnan(m.third_body_qp)) CHECK(std::isnan(m.interface_qp));
  }
  REQUIRE(r.particle_adhesion.size() == static_cast<std::size_t>(r.discs));
  for (const double beta : r.particle_adhesion) {
    CHECK(beta >= 0.0);
    CHECK(beta <= 1.0);
  }
}

// The point of settling before bonding (wear_scene.cpp): the bonded sample carries F without
// breaking, and only the shear wears it. A 10 × 5 µm sample, the default laws and loads.
TEST_CASE("the settled sample carries the load unbroken; the shear damages it", "[wear]") {
  WearParameters parameters;
  parameters.length = 10.0;
  parameters.height = 5.0;
  parameters.stepping.steps = 400;
  // Without the lower body's cohesion: its γ pulls discs within d_w onto the rough wall, which
  // breaks a few bonds under the load alone (2 % here) and is not what settling is about.
  parameters.lower_cohesion = 0.0;
  ContactSolver solver;
  solver.set_type("nsn");
  solver.set_tolerance(1e-8);
  solver.set_fallback_type("prox");
  solver.set_from_options();
  WearParameters at_rest = parameters;
  at_rest.speed = 1e-9;  // m/s: the load alone
  const WearResult loaded = run_wear_scene(at_rest, solver);
  const WearResult sheared = run_wear_scene(parameters, solver);
  std::printf("10 x 5 um, 400 steps: damage under F alone %.4f, sheared at 1 m/s %.4f\n",
              loaded.series.back().damage, sheared.series.back().damage);
  CHECK(loaded.settle_descent > 0.0);  // the upper body came down onto the sample
  CHECK(loaded.series.back().damage == 0.0);
  CHECK(sheared.series.back().damage > 0.01);
}

TEST_CASE("delassus run -scene wear writes its series and refuses bad options by name",
          "[wear][cli]") {
  const auto directory = delassus::testing::scratch_directory("wear_scene");
  const std::string output = (directory / "wear.h5").string();
  const auto run = delassus::testing::run_cli(
      "run -scene wear -steps 5 -wear_settle_steps 20 -wear_figures 0 -output " + output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.output, Catch::Contains("wear: ") && Catch::Contains("bonds at t = 0"));
  for (const char* name : {"/scene/time", "/scene/damage", "/scene/friction", "/scene/third_body",
                           "/scene/interface_qp"})
    CHECK(delassus::testing::read_dataset<double>(output, name).size() == 5);
  const auto bad = delassus::testing::run_cli("run -scene wear -wear_geometry 7");
  CHECK(bad.status == 1);
  CHECK_THAT(bad.output, Catch::Contains("option -wear_geometry: value 7 is not allowed"));
}
