// What `delassus run` writes (problems/output/run_output.hpp, problems/output/problem_dumps.hpp)
// and the packing scene (problems/scenes/validation/packing_scene.cpp): the HDF5 output holds one
// row per step and snapshots that match the run; dumped problems reload with their stored solution
// scoring the error the run reported and re-solve from zero; bad options are refused with nothing
// written; a failed step leaves its problem for replay and no output file.

#include "cli_runner.hpp"
#include "hdf5_dataset.hpp"
#include "problem_builders.hpp"
#include "problems/files/hdf5_file.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"
#include "scratch_directory.hpp"
#include "solvers/contact_solver.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

using namespace delassus;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using delassus::testing::CommandResult;
using delassus::testing::run_cli;
using delassus::testing::scratch_directory;

namespace {

std::vector<double> read_series(const std::string& path, const std::string& name) {
  return delassus::testing::read_dataset<double>(path, name);
}

bool has_object(const std::string& path, const std::string& name) {
  Hdf5ErrorSilence silence;
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return file && H5Lexists(file.get(), name.c_str(), H5P_DEFAULT) > 0;
}

// The number after `key=` in `text`.
double field(const std::string& text, const std::string& key) {
  std::smatch match;
  REQUIRE(std::regex_search(text, match, std::regex(key + "=([-+0-9.eE]+)")));
  return std::stod(match[1]);
}

}  // namespace

TEST_CASE("run -output holds one row per step and snapshots that match the run", "[run_files]") {
  const auto directory = scratch_directory("run_output");
  const std::string output = (directory / "column.h5").string();
  const CommandResult run = run_cli("run -scene column -steps 7 -output_every 3 -output " + output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.output, Contains("wrote " + output));
  const std::vector<double> steps = read_series(output, "/steps/step");
  REQUIRE(steps.size() == 7);
  for (std::size_t k = 0; k < steps.size(); ++k) CHECK(steps[k] == k + 1);
  const std::vector<double> time = read_series(output, "/steps/time");
  CHECK_THAT(time.back(), WithinRel(7e-3, 1e-12));
  for (const double contacts : read_series(output, "/steps/contacts")) CHECK(contacts == 10);
  for (const double error : read_series(output, "/steps/error")) CHECK(error <= 1e-10);
  // Before the first step, every 3rd, and the last.
  for (const char* snapshot :
       {"/snapshots/000000", "/snapshots/000003", "/snapshots/000006", "/snapshots/000007"})
    CHECK(has_object(output, snapshot));
  CHECK_FALSE(has_object(output, "/snapshots/000001"));
  // The column at rest: disc k at y = R (1 + 2k) to the solver's accuracy.
  const std::vector<double> positions = read_series(output, "/snapshots/000007/positions");
  REQUIRE(positions.size() == 20);
  for (int k = 0; k < 10; ++k)
    CHECK_THAT(positions[2 * k + 1], WithinAbs(0.01 * (1 + 2 * k), 1e-9));
  CHECK(read_series(output, "/snapshots/000007/contactor_radii").size() == 10);
  std::size_t leftovers = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    leftovers += entry.path().string().find(".tmp-") != std::string::npos;
  CHECK(leftovers == 0);
}

TEST_CASE("run refuses bad file options and writes nothing", "[run_files]") {
  const auto directory = scratch_directory("run_bad_files");
  const std::string output = (directory / "never.h5").string();
  struct Case {
    std::string options, message;
  };
  const std::vector<Case> cases = {
      {"-cs_dump_steps 5:2", "option -cs_dump_steps: value '5:2' is not allowed"},
      {"-cs_dump_steps 0", "option -cs_dump_steps: value '0' is not allowed"},
      {"-cs_dump_steps 1:4:x", "option -cs_dump_steps: value '1:4:x' is not allowed"},
      {"-output_every -1", "option -output_every: value -1 is not allowed; must be >= 0"},
  };
  for (const Case& c : cases) {
    const CommandResult run =
        run_cli("run -scene column -steps 2 -output " + output + " " + c.options);
    INFO(c.options << "\n" << run.output);
    CHECK(run.status == 1);
    CHECK_THAT(run.output, Contains(c.message));
    CHECK_FALSE(std::filesystem::exists(output));
  }
  const CommandResult nowhere =
      run_cli("run -scene column -steps 2 -output " + (directory / "no/such/dir/x.h5").string());
  CHECK(nowhere.status == 1);
  CHECK_THAT(nowhere.output, Contains("option -output: cannot create"));
}

TEST_CASE("a failed step writes its problem for replay and no output file", "[run_files]") {
  const auto directory = scratch_directory("run_failed_step");
  const std::string prefix = (directory / "col").string();
  const std::string output = (directory / "run.h5").string();
  const CommandResult run = run_cli("run -scene column -steps 3 -cs_max_it 3 -cs_dump_prefix " +
                                    prefix + " -output " + output);
  INFO(run.output);
  CHECK(run.status == 1);
  CHECK_THAT(run.output, Contains("step 1 ") && Contains("DIVERGED_MAX_IT") &&
                             Contains("its contact problem is in " + prefix + "-failed-1.hdf5"));
  CHECK_FALSE(std::filesystem::exists(output));
  // The replay fails the same way with the same budget, and converges with a fair one.
  const CommandResult replay = run_cli("solve -problem " + prefix + "-failed-1.hdf5 -cs_max_it 3");
  CHECK(replay.status == 2);
  const CommandResult fair =
      run_cli("solve -problem " + prefix + "-failed-1.hdf5 -cs_tol 1e-10 -cs_max_it 100000");
  INFO(fair.output);
  CHECK(fair.status == 0);
}

TEST_CASE(
    "a periodic packing compacted between walls: wall force, contact forces and granular "
    "stress agree",
    "[dynamics][packing]") {
  // Tolerance: the solves are at common error 1e-8 (relative to max(‖q‖, ‖r‖, ‖u‖)), and the
  // stress identity needs every disc at rest (its inertial term is printed): 1e-5 relative.
  PackingSceneParameters parameters;
  parameters.discs = 100;
  parameters.width = 10.0;
  parameters.stepping.steps = 300;
  ContactSolver solver = delassus::testing::dense_packing_solver();
  const PackingSceneResult r = run_packing_scene(parameters, solver);
  std::printf(
      "packing %d discs %d contacts: F %.9g, platen %.9g, floor %.9g, -sigma_yy L t %.9g N, "
      "inertial %.2e N, max overlap %.2e m, solid fraction %.3f\n",
      r.discs, r.contacts, r.wall_force, r.platen_force, r.floor_force, r.stress_force,
      r.inertial_force, r.max_overlap, r.solid_fraction);
  CHECK(r.discs == 100);
  CHECK_THAT(r.platen_force, WithinRel(r.wall_force, 1e-5));
  CHECK_THAT(r.floor_force, WithinRel(r.wall_force, 1e-5));
  CHECK_THAT(r.stress_force, WithinRel(r.wall_force, 1e-5));
  CHECK(std::abs(r.inertial_force) < 1e-5 * r.wall_force);
  CHECK(r.max_overlap < 1e-8);  // 1e-5 of the mean radius
  CHECK(r.solid_fraction > 0.75);
  CHECK(r.solid_fraction < 0.90);
  // Shear stress small against the pressure: no net shear load on a periodic cell.
  CHECK(std::abs(r.stress(0, 1)) < 0.2 * std::abs(r.stress(1, 1)));
}

TEST_CASE("problems dumped from a packing reload scoring the run's error and re-solve to 1e-10",
          "[packing][run_files]") {
  const auto directory = scratch_directory("packing_dumps");
  const std::string prefix = (directory / "packing").string();
  const std::string output = (directory / "packing.h5").string();
  const CommandResult run = run_cli(
      "run -scene packing -packing_discs 100 -packing_width 10 -steps 120 "
      "-cs_dump_steps 40:120:40 -cs_dump_prefix " +
      prefix + " -output " + output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.output, Contains("wrote 3 contact problems"));
  const std::vector<double> errors = read_series(output, "/steps/error");
  REQUIRE(errors.size() == 120);
  for (const int step : {40, 80, 120}) {
    const std::string file = prefix + "-" + std::to_string(step) + ".hdf5";
    const CommandResult score = run_cli("solve -problem " + file + " -score_solution");
    INFO(score.output);
    REQUIRE(score.status == 0);
    // The stored r scores what the run reported (printed to 4 digits).
    CHECK_THAT(field(score.output, "error"), WithinRel(errors[step - 1], 1e-3));
    const CommandResult resolve =
        run_cli("solve -problem " + file + " -cs_type prox -cs_tol 1e-10 -cs_max_time 60");
    INFO(resolve.output);
    CHECK(resolve.status == 0);
    CHECK(field(resolve.output, "error") <= 1e-10);
  }
}

TEST_CASE("problems dumped from a wear run reload with their bonds and cohesive laws",
          "[wear][run_files]") {
  // The dump must be the problem the run solved: its stored r scores the run's error under the
  // file's laws (a dump that lost them scored 4.6e-3 against the run's 1e-8), and any strategy
  // re-solves it.
  const auto directory = scratch_directory("wear_dumps");
  const std::string prefix = (directory / "wear").string();
  const std::string output = (directory / "wear.h5").string();
  const CommandResult run = run_cli(
      "run -scene wear -steps 20 -wear_settle_steps 30 -wear_figures 0 "
      "-cs_dump_steps 10:20:10 -cs_dump_prefix " +
      prefix + " -output " + output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.output, Contains("wrote 2 contact problems"));
  const std::vector<double> errors = read_series(output, "/steps/error");
  REQUIRE(errors.size() == 20);
  for (const int step : {10, 20}) {
    const std::string file = prefix + "-" + std::to_string(step) + ".hdf5";
    CHECK(testing::read_dataset<int>(file, "/delassus_laws/format_version") == std::vector<int>{1});
    const CommandResult score = run_cli("solve -problem " + file + " -score_solution");
    INFO(score.output);
    REQUIRE(score.status == 0);
    const double scored = field(score.output, "error");
    CHECK(scored <= 1e-8);
    if (errors[step - 1] > 1e-13) CHECK_THAT(scored, WithinRel(errors[step - 1], 1e-3));
    for (const char* strategy : {"nsn", "nsgs", "vi"}) {
      const CommandResult resolve = run_cli("solve -problem " + file + " -cs_type " + strategy +
                                            " -cs_tol 1e-9 -cs_max_time 60");
      INFO(resolve.output);
      CHECK(resolve.status == 0);
      CHECK(field(resolve.output, "error") <= 1e-9);
    }
  }
}

TEST_CASE("two runs with the same options write identical datasets", "[run_files][determinism]") {
  // Everything but the wall-clock columns (seconds_*) must be bit-identical: positions,
  // velocities, contact counts, iterations, errors, the wear measures.
  const auto directory = scratch_directory("determinism");
  std::vector<std::string> files;
  for (const char* name : {"a.h5", "b.h5"}) {
    files.push_back((directory / name).string());
    const CommandResult run = run_cli(
        "run -scene wear -steps 15 -wear_settle_steps 30 -wear_figures 0 -output_every 5 "
        "-output " +
        files.back());
    INFO(run.output);
    REQUIRE(run.status == 0);
  }
  const std::vector<std::string> datasets = {"/steps/step",
                                             "/steps/contacts",
                                             "/steps/iterations",
                                             "/steps/error",
                                             "/scene/damage",
                                             "/scene/friction",
                                             "/scene/particle_adhesion",
                                             "/scene/bonds_per_class",
                                             "/snapshots/000005/positions",
                                             "/snapshots/000015/positions",
                                             "/snapshots/000015/velocities",
                                             "/snapshots/000015/angles"};
  for (const std::string& name : datasets) {
    INFO(name);
    const std::vector<double> first = read_series(files[0], name);
    const std::vector<double> second = read_series(files[1], name);
    REQUIRE(first.size() == second.size());
    CHECK(first.size() > 0);
    // Bitwise: compare the representations, so that even -0.0 vs 0.0 or NaN would show.
    CHECK(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("the XDMF sidecar names every snapshot and points at datasets of the run file",
          "[run_files][xdmf]") {
  const auto directory = scratch_directory("xdmf");
  const std::string output = (directory / "wear.h5").string();
  const CommandResult run = run_cli(
      "run -scene wear -wear_length 10 -wear_height 5 -wear_settle_steps 20 -steps 20 "
      "-output_every 10 -wear_figures 0 -output " +
      output);
  INFO(run.output);
  REQUIRE(run.status == 0);
  std::ifstream in(directory / "wear.xdmf");
  REQUIRE(in);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Snapshots 0, 10, 20: three grids in time order, β_i (contactor_adhesion) from step 10 on.
  const std::regex grid("<Grid Name=\"step (\\d{6})\"");
  std::vector<std::string> steps;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), grid); it != std::sregex_iterator();
       ++it)
    steps.push_back((*it)[1]);
  CHECK(steps == std::vector<std::string>{"000000", "000010", "000020"});
  CHECK_THAT(xml, Contains("wear.h5:/snapshots/000020/contactor_adhesion"));
  // Every data item names a dataset of the file with the stated first dimension.
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(output.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  const std::regex item("Dimensions=\"(\\d+)[^\"]*\"[^>]*>wear\\.h5:([^<]+)</DataItem>");
  int items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator();
       ++it, ++items) {
    const std::string path = (*it)[2];
    INFO(path);
    const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(file.get(), path.c_str(), H5P_DEFAULT));
    REQUIRE(dataset);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    hsize_t extent[2] = {0, 0};
    H5Sget_simple_extent_dims(space.get(), extent, nullptr);
    CHECK(extent[0] == std::stoull((*it)[1]));
  }
  CHECK(items >= 3 * 4);  // centres, radii, bodies, phases per snapshot
}
