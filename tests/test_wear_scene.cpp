// The wear scene (problems/scenes/wear/wear_scene.hpp): built as stated (phases, bonds, first
// bodies), its measures within their ranges and consistent, its options refused by name; a short
// run. What it shows physically (damage trends against the paper) is issue 6's, not asserted here.

#include "cli_runner.hpp"
#include "hdf5_dataset.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/scenes/wear/wear_scene.hpp"
#include "scratch_directory.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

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
  // The classes partition the bonds; the sample is bonded to the upper body.
  const auto& classes = r.bonds_per_class;
  CHECK(classes[0] + classes[1] + classes[2] + classes[3] == r.bonds);
  for (const int count : classes) CHECK(count > 0);
  REQUIRE(r.series.size() == 30);
  double previous = 0.0;
  for (const WearMeasures& m : r.series) {
    CHECK(m.damage >= previous);  // bonds never heal
    previous = m.damage;
    for (const double d : {m.damage, m.damage_matrix, m.damage_interface, m.damage_inclusion}) {
      CHECK(d >= 0.0);
      CHECK(d <= 1.0);
    }
    // Eq. 8 is the count-weighted mean of the classes: the three sample classes' broken
    // bonds, plus at most all of the sample–upper body class.
    const double sample_broken = classes[0] * m.damage_matrix + classes[1] * m.damage_interface +
                                 classes[2] * m.damage_inclusion;
    CHECK(m.damage * r.bonds >= sample_broken - 1e-9);
    CHECK(m.damage * r.bonds <= sample_broken + classes[3] + 1e-9);
    CHECK(std::isfinite(m.friction));
    CHECK(std::isfinite(m.friction_surface_slip));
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

// The slip at the friction surface, on one sample disc (contactor 0) resting on a part of the
// lower body (contactor 1) that moves at V along x, with the rolling case worked by hand: a disc
// of radius R whose centre moves at V/2 and turns at ω = V/(2R) has its lowest point at
// V/2 + ω R = V, the lower body's speed, so it does not slip.
TEST_CASE("friction surface slip: V under a disc at rest, 0 under one carried or rolling",
          "[wear]") {
  constexpr double radius = 0.5, speed = 2.0;
  const Disc disc{radius, 1.0, 0.5 * radius * radius};
  auto slip = [&](const DiscVector& disc_velocity) {
    BodyState state;
    state.add_disc(disc, {0.0, 2.0 * radius}, disc_velocity);
    const int lower = state.add_disc(disc, {0.0, 0.0}, DiscVector(speed, 0.0, 0.0));
    state.add_disc(disc, {0.0, 4.0 * radius});  // an upper body's part, resting on the disc
    std::vector<PersistentContact> contacts(3);
    std::vector<ContactKinematics> frames(3);
    contacts[0].key = {false, 0, 1, 0};  // the disc on the lower body: n = +y, from b to a
    frames[0].point = {0.0, radius};
    contacts[1].key = {false, 0, 2, 0};  // the disc under the upper part: not the friction surface
    frames[1].normal = {0.0, -1.0};
    frames[1].point = {0.0, 3.0 * radius};
    // Wall 1 under the disc: its index is the lower body's contactor's, and it is not the body.
    contacts[2].key = {true, 0, 1, 0};
    return friction_surface_slip(state, contacts, frames, lower, 1);
  };
  CHECK(slip(DiscVector::Zero()) == Approx(speed));
  CHECK(slip(DiscVector(speed, 0.0, 0.0)) == Approx(0.0).margin(1e-12));
  CHECK(slip(DiscVector(0.5 * speed, 0.0, speed / (2.0 * radius))) == Approx(0.0).margin(1e-12));
  // Turning the other way stops its lowest point (V/2 − ω R = 0): the whole V slips.
  CHECK(slip(DiscVector(0.5 * speed, 0.0, -speed / (2.0 * radius))) == Approx(speed));
  CHECK(friction_surface_slip(BodyState{}, {}, {}, 0, 0) == 0.0);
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

// Table 1 read in N, mm, MPa (-wear_czm_length_unit mm) is Table 1's numbers with C / 1000 and
// w × 1000 in the scene's µm units: the same run, bond for bond.
TEST_CASE("C in MPa/mm and w in N/mm (-wear_czm_length_unit mm): the same run as in um", "[wear]") {
  WearParameters in_mm;
  in_mm.length = 10.0;
  in_mm.height = 5.0;
  in_mm.stepping = {100, 1e-3, 0.5};
  in_mm.settle_steps = 40;
  in_mm.czm_length_unit = "mm";  // C = 1e5 MPa/mm, 1e7 for inclusions (Table 1)
  in_mm.energy = 1e-5;           // N/mm: bonds of √(w C) = 1 MPa, which break within the 0.1 µs
  WearParameters in_um = in_mm;
  in_um.czm_length_unit = "um";
  in_um.matrix_stiffness = in_um.interface_stiffness = 1e2;
  in_um.inclusion_stiffness = in_um.upper_stiffness = 1e4;
  in_um.energy = 1e-2;  // J/m²
  ContactSolver solver = delassus::testing::dense_packing_solver();
  const WearResult a = run_wear_scene(in_mm, solver);
  const WearResult b = run_wear_scene(in_um, solver);
  std::printf("10 x 5 um, 0.1 us, C and w in mm: damage %.4f, decohesion energy %.4g pJ\n",
              a.series.back().damage, a.series.back().decohesion_energy);
  CHECK(a.series.back().damage > 0.01);
  REQUIRE(a.series.size() == b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    CHECK(a.series[k].damage == b.series[k].damage);
    CHECK(a.series[k].friction == b.series[k].friction);
    CHECK(a.series[k].decohesion_energy == b.series[k].decohesion_energy);
  }
  WearParameters bad = in_mm;
  bad.czm_length_unit = "cm";
  CHECK_THROWS_WITH(run_wear_scene(bad, solver),
                    "option -wear_czm_length_unit: value 'cm' is not allowed; must be um or mm");
}

// Every file of problems/scenes/wear/paper/ names only options the scene reads, alone and with the
// reading of Table 1 in N, mm, MPa; one step of a 10 x 5 um cut of each.
TEST_CASE("the paper's options files are accepted, in either reading of Table 1's units",
          "[wear][cli]") {
  const auto directory = delassus::testing::scratch_directory("wear_paper_files");
  const std::filesystem::path paper =
      std::filesystem::path(DELASSUS_SOURCE_DIR) / "problems" / "scenes" / "wear" / "paper";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(paper)) {
    if (entry.path().extension() != ".opts") continue;
    ++files;
    for (const char* reading : {"", " -wear_czm_length_unit mm"}) {
      const auto run = delassus::testing::run_cli(
          "run -scene wear -options_file " + entry.path().string() + reading +
          " -wear_length 10 -wear_height 5 -steps 1 -wear_settle_steps 5 -wear_figures 0"
          " -output " +
          (directory / "paper.h5").string());
      INFO(entry.path().filename().string() << reading << "\n" << run.output);
      CHECK(run.status == 0);
      CHECK_THAT(run.output, !Catch::Contains("never used") && Catch::Contains("wear: "));
    }
  }
  CHECK(files == 16);
}

// The two local friction coefficients reach their contacts: a dumped step's problem (the one
// the run solved, test_run_files.cpp) has μ_b on every bond's law and μ on every other contact,
// and both kinds occur (the bed is bonded; its contacts with the lower body are not).
TEST_CASE("the unbonded contacts' mu is -wear_friction, the bonds' -wear_bond_friction",
          "[wear][cli]") {
  const auto directory = delassus::testing::scratch_directory("wear_friction");
  const std::string prefix = (directory / "wear").string();
  const auto run = delassus::testing::run_cli(
      "run -scene wear -wear_length 10 -wear_height 5 -steps 3 -wear_settle_steps 30 "
      "-wear_figures 0 -wear_friction 0.3 -wear_bond_friction 0.1 -cs_dump_steps 3 "
      "-cs_dump_prefix " +
      prefix + " -output " + (directory / "wear.h5").string());
  INFO(run.output);
  REQUIRE(run.status == 0);
  const ContactProblem problem = read_fclib_problem(prefix + "-3.hdf5");
  // Its description in the scene's units (step 3 ends at 3 h = 3e-4 µs).
  CHECK_THAT(problem.description,
             Catch::Contains("to 0.0003 us") && Catch::Contains("units um, us, ng"));
  int bonds = 0, unbonded = 0;
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    const bool bond = dynamic_cast<const CohesiveZoneLaw2D*>(&problem.law(alpha)) != nullptr;
    CHECK(problem.friction()[alpha] == (bond ? 0.1 : 0.3));
    ++(bond ? bonds : unbonded);
  }
  std::printf("10 x 5 um, step 3: %d bonded contacts (mu 0.1), %d unbonded (mu 0.3)\n", bonds,
              unbonded);
  CHECK(bonds > 100);
  CHECK(unbonded > 0);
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
                           "/scene/interface_qp", "/scene/friction_surface_slip"})
    CHECK(delassus::testing::read_dataset<double>(output, name).size() == 5);
  // contactor_phases is read by its names (tools/wear_run_file.py): the numbers of wear_scene.hpp.
  CHECK(delassus::testing::read_string_attribute(output, "/run", "phase_names") ==
        "matrix,inclusion,upper_body,lower_body");
  CHECK(delassus::testing::read_string_attribute(output, "/run", "time_unit") == "us");
  const auto phases =
      delassus::testing::read_dataset<int>(output, "/snapshots/000000/contactor_phases");
  for (const int phase : {kMatrixPhase, kInclusionPhase, kUpperPhase, kLowerPhase})
    CHECK(std::count(phases.begin(), phases.end(), phase) > 0);
  const auto bad = delassus::testing::run_cli("run -scene wear -wear_geometry 7");
  CHECK(bad.status == 1);
  CHECK_THAT(bad.output, Catch::Contains("option -wear_geometry: value 7 is not allowed"));
  for (const std::string option : {"-wear_friction", "-wear_bond_friction"}) {
    const auto negative = delassus::testing::run_cli("run -scene wear " + option + " -0.5");
    CHECK(negative.status == 1);
    CHECK_THAT(negative.output,
               Catch::Contains("option " + option + ": value -0.5 is not allowed; must be >= 0"));
  }
  // 20 µm across, R̄ = 0.375 µm: three discs of radius 3.75 µm need 22.5 µm.
  for (const std::string body : {"lower", "upper"}) {
    const std::string option = "-wear_" + body + "_radius_ratio";
    const auto rough = delassus::testing::run_cli("run -scene wear " + option + " 10");
    CHECK(rough.status == 1);
    CHECK_THAT(rough.output, Catch::Contains("option " + option + ": value 10 is not allowed"));
  }
}
