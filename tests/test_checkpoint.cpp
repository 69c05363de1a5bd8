// Checkpoint and restart of `delassus run` (problems/output/checkpoint.hpp, docs/run.md): a run
// killed with SIGKILL or stopped by SIGTERM / SIGINT and restarted from its checkpoint writes the
// same -output datasets, bit for bit, as the run that was never interrupted; malformed checkpoints,
// a restart with other physics and out-of-range checkpoint options are refused with a message
// naming the file or the option; -restart_other_solver lets the contact solver's options change
// and the run says so.

#include "cli_runner.hpp"
#include "hdf5_dataset.hpp"
#include "problems/files/hdf5_file.hpp"
#include "problems/files/hdf5_writing.hpp"
#include "scratch_directory.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using Catch::Matchers::Contains;
using delassus::Hdf5ErrorSilence;
using delassus::Hdf5Handle;
using delassus::testing::CommandResult;
using delassus::testing::read_string_attribute;
using delassus::testing::run_cli;
using delassus::testing::scratch_directory;
namespace fs = std::filesystem;

namespace {

// The packing of the brief: small enough for a test (≈ 3 s of CPU), long enough to be killed
// between two checkpoints.
const std::string kPacking = "run -scene packing -packing_discs 60 -packing_width 8 -steps 60";

// Starts `delassus <arguments>` (split at spaces) with stdout and stderr into `log`.
pid_t spawn_cli(const std::string& arguments, const std::string& log) {
  std::vector<std::string> words = {DELASSUS_CLI};
  std::istringstream split(arguments);
  for (std::string word; split >> word;) words.push_back(word);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(out, 2);
    std::vector<char*> argv;
    for (std::string& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The step of the checkpoint at `path`, −1 while there is none (it appears by a rename, whole).
long long checkpoint_step(const std::string& path) {
  if (!fs::exists(path)) return -1;
  Hdf5ErrorSilence silence;
  const Hdf5Handle file =
      delassus::hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file) return -1;
  const Hdf5Handle attribute(
      H5Aopen_by_name(file.get(), "/checkpoint", "steps", H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  long long steps = -1;
  if (!attribute || H5Aread(attribute.get(), H5T_NATIVE_LLONG, &steps) < 0) return -1;
  return steps;
}

// Waits (at most 120 s) until the checkpoint at `path` holds step `step` or later.
void wait_for_checkpoint(const std::string& path, long long step, pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (checkpoint_step(path) < step) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, WNOHANG) == 0);  // still running
    REQUIRE(std::chrono::steady_clock::now() < deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Every dataset of an HDF5 file: its name and its bytes in the file's own (native) type.
struct Dataset {
  std::string name;
  std::vector<unsigned char> bytes;
};

herr_t collect(hid_t object, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const Hdf5Handle dataset = delassus::hdf5_dataset_handle(H5Dopen2(object, name, H5P_DEFAULT));
  const Hdf5Handle type(H5Dget_type(dataset.get()), H5Tclose);
  const Hdf5Handle native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
  const Hdf5Handle space = delassus::hdf5_dataspace_handle(H5Dget_space(dataset.get()));
  const auto points = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  Dataset entry{name, std::vector<unsigned char>(points * H5Tget_size(native.get()))};
  if (points > 0 &&
      H5Dread(dataset.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, entry.bytes.data()) < 0)
    return -1;
  static_cast<std::vector<Dataset>*>(data)->push_back(std::move(entry));
  return 0;
}

std::vector<Dataset> datasets_of(const std::string& path) {
  const Hdf5Handle file =
      delassus::hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  std::vector<Dataset> datasets;
  REQUIRE(H5Ovisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, collect, &datasets) >= 0);
  return datasets;
}

// The physics of two run files is the same, bit for bit: every dataset but the wall-clock
// columns (steps/seconds_*, which no two runs share) and steps/pattern_reused (a restarted
// stepper rebuilds W's pattern at its first step, with the same values: only this flag
// differs). Returns how many datasets were compared.
int check_same_physics(const std::string& expected, const std::string& actual) {
  const std::vector<Dataset> a = datasets_of(expected), b = datasets_of(actual);
  REQUIRE(a.size() == b.size());
  int compared = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].name);
    REQUIRE(a[k].name == b[k].name);
    if (a[k].name.rfind("steps/seconds_", 0) == 0 || a[k].name == "steps/pattern_reused") continue;
    CHECK(a[k].bytes.size() == b[k].bytes.size());
    CHECK(std::memcmp(a[k].bytes.data(), b[k].bytes.data(),
                      std::min(a[k].bytes.size(), b[k].bytes.size())) == 0);
    ++compared;
  }
  return compared;
}

std::size_t temporaries_in(const fs::path& directory) {
  std::size_t count = 0;
  for (const auto& entry : fs::directory_iterator(directory))
    count += entry.path().string().find(".tmp-") != std::string::npos;
  return count;
}

// The uninterrupted packing run, written once per test process.
const std::string& uninterrupted_packing() {
  static const std::string path = [] {
    const std::string file = (scratch_directory("checkpoint_reference") / "full.h5").string();
    const CommandResult run = run_cli(kPacking + " -output_every 20 -output " + file);
    INFO(run.output);
    REQUIRE(run.status == 0);
    return file;
  }();
  return path;
}

// A small valid checkpoint (column scene, step 6) and its folder.
std::string column_checkpoint(const fs::path& directory) {
  const std::string checkpoint = (directory / "column.checkpoint.h5").string();
  const CommandResult run = run_cli("run -scene column -steps 6 -checkpoint_every 3 -checkpoint " +
                                    checkpoint + " -output " + (directory / "column.h5").string());
  INFO(run.output);
  REQUIRE(run.status == 0);
  REQUIRE(checkpoint_step(checkpoint) == 6);
  return checkpoint;
}

// Replaces dataset `name` of `path` by `values` (1D doubles).
void replace_dataset(const std::string& path, const std::string& name,
                     const std::vector<double>& values) {
  const Hdf5Handle file =
      delassus::hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  REQUIRE(file);
  REQUIRE(H5Ldelete(file.get(), name.c_str(), H5P_DEFAULT) >= 0);
  const hsize_t size = values.size();
  const Hdf5Handle space = delassus::hdf5_dataspace_handle(H5Screate_simple(1, &size, nullptr));
  const Hdf5Handle dataset =
      delassus::hdf5_dataset_handle(H5Dcreate2(file.get(), name.c_str(), H5T_IEEE_F64LE,
                                               space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE(dataset);
  REQUIRE(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                   values.data()) >= 0);
}

// Replaces the attribute `name` of the object `object` of `path` by a variable-length string
// holding `text`: a string type our writers never make.
void replace_with_variable_length_string(const std::string& path, const std::string& object,
                                         const std::string& name, const std::string& text) {
  const Hdf5Handle file =
      delassus::hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  REQUIRE(file);
  if (H5Aexists_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    REQUIRE(H5Adelete_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT) >= 0);
  const Hdf5Handle type = delassus::hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
  REQUIRE(H5Tset_size(type.get(), H5T_VARIABLE) >= 0);
  const Hdf5Handle space = delassus::hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
  const Hdf5Handle attribute(H5Acreate_by_name(file.get(), object.c_str(), name.c_str(), type.get(),
                                               space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose);
  REQUIRE(attribute);
  const char* value = text.c_str();
  REQUIRE(H5Awrite(attribute.get(), type.get(), &value) >= 0);
}

}  // namespace

TEST_CASE("a packing run killed with SIGKILL and restarted writes the uninterrupted datasets",
          "[checkpoint]") {
  const std::string& expected = uninterrupted_packing();
  const auto directory = scratch_directory("checkpoint_kill");
  const std::string output = (directory / "run.h5").string();
  const std::string checkpoint = (directory / "run.checkpoint.h5").string();
  const std::string options = kPacking + " -output_every 20 -output " + output;
  const pid_t pid = spawn_cli(options + " -checkpoint_every 10 -checkpoint " + checkpoint,
                              (directory / "killed.log").string());
  wait_for_checkpoint(checkpoint, 20, pid);
  REQUIRE(kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFSIGNALED(status));
  CHECK_FALSE(fs::exists(output));
  const long long step = checkpoint_step(checkpoint);
  CHECK(step >= 20);
  CHECK(step < 60);
  const CommandResult restarted = run_cli(options + " -restart " + checkpoint);
  INFO(restarted.output);
  REQUIRE(restarted.status == 0);
  CHECK_THAT(
      restarted.output,
      Contains("restarted from " + checkpoint + " at step " + std::to_string(step) + " (t = ") &&
          Contains(" s)\n"));  // the packing's time is in seconds
  // /steps (14 columns less 5), three snapshots of 7 datasets each, before 0 and every 20.
  CHECK(check_same_physics(expected, output) >= 9 + 3 * 7);
}

TEST_CASE("a packing run stopped by SIGTERM checkpoints, exits 143 and restarts identically",
          "[checkpoint]") {
  const std::string& expected = uninterrupted_packing();
  const auto directory = scratch_directory("checkpoint_term");
  const std::string output = (directory / "run.h5").string();
  const std::string checkpoint = (directory / "run.checkpoint.h5").string();
  const std::string options = kPacking + " -output_every 20 -output " + output;
  const std::string log = (directory / "terminated.log").string();
  const pid_t pid = spawn_cli(options + " -checkpoint_every 10 -checkpoint " + checkpoint, log);
  wait_for_checkpoint(checkpoint, 20, pid);
  REQUIRE(kill(pid, SIGTERM) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  std::ifstream text(log);
  const std::string said((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  INFO(said);
  CHECK_THAT(said, Contains("SIGTERM") && Contains("checkpoint written to " + checkpoint) &&
                       Contains("-restart " + checkpoint));
  // The interrupted checkpoint is of the step the run stopped after, not one of the periodic.
  const long long step = checkpoint_step(checkpoint);
  CHECK(step >= 20);
  CHECK(step < 60);
  CHECK_FALSE(fs::exists(output));
  CHECK(temporaries_in(directory) == 0);
  const CommandResult restarted = run_cli(options + " -restart " + checkpoint);
  INFO(restarted.output);
  REQUIRE(restarted.status == 0);
  CHECK(check_same_physics(expected, output) >= 9 + 3 * 7);
  CHECK(temporaries_in(directory) == 0);
}

TEST_CASE("SIGINT without -checkpoint writes RUN-interrupted.checkpoint.h5 and exits 130",
          "[checkpoint]") {
  const auto directory = scratch_directory("checkpoint_int");
  const std::string output = (directory / "column.h5").string();
  const std::string log = (directory / "interrupted.log").string();
  const pid_t pid = spawn_cli("run -scene column -steps 10000000 -output " + output, log);
  // The output's temporary appears once the scene has started, after the handler is installed
  // (PetscInitialize and Open MPI take seconds under the sanitizers: a fixed sleep would race).
  const std::string temporary = output + ".tmp-" + std::to_string(pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(temporary)) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, WNOHANG) == 0);
    REQUIRE(std::chrono::steady_clock::now() < deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // some steps
  REQUIRE(kill(pid, SIGINT) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::string checkpoint = (directory / "column-interrupted.checkpoint.h5").string();
  CHECK(checkpoint_step(checkpoint) > 0);
  CHECK_FALSE(fs::exists(output));
  CHECK(temporaries_in(directory) == 0);
}

TEST_CASE("the bond scene's measures continue across a restart with more steps", "[checkpoint]") {
  // Unloading starts when the opening reaches 0.5 sqrt(w/C), near step 500 (h V = sqrt(w/C) /
  // 1000): restarts just before, at and after the reversal, and in the unloading.
  const auto directory = scratch_directory("checkpoint_bond");
  const std::string whole = (directory / "whole.h5").string();
  const std::string bond = "run -scene bond -bond_unload_at 0.5 -output_every 0 ";
  REQUIRE(run_cli(bond + "-steps 1200 -output " + whole).status == 0);
  const std::vector<Dataset> a = datasets_of(whole);
  for (const int stop : {499, 500, 501, 700}) {
    INFO("stopped at step " << stop);
    const std::string checkpoint = (directory / "bond.checkpoint.h5").string();
    const std::string first = (directory / "first.h5").string();
    const std::string stop_text = std::to_string(stop);
    const CommandResult part =
        run_cli(bond + "-steps " + stop_text + " -output " + first + " -checkpoint_every " +
                stop_text + " -checkpoint " + checkpoint);
    INFO(part.output);
    REQUIRE(part.status == 0);
    const std::string continued = (directory / "continued.h5").string();
    const CommandResult rest =
        run_cli(bond + "-steps 1200 -output " + continued + " -restart " + checkpoint);
    INFO(rest.output);
    REQUIRE(rest.status == 0);
    const std::vector<Dataset> b = datasets_of(continued);
    int compared = 0;
    for (const Dataset& expected : a) {
      if (expected.name.rfind("scene/", 0) != 0 && expected.name != "steps/error" &&
          expected.name != "steps/time" && expected.name != "steps/step")
        continue;
      INFO(expected.name);
      const auto found = std::find_if(b.begin(), b.end(),
                                      [&](const Dataset& d) { return d.name == expected.name; });
      REQUIRE(found != b.end());
      CHECK(found->bytes == expected.bytes);
      ++compared;
    }
    CHECK(compared == 5 + 3);  // opening, shear, traction_normal, traction_shear, adhesion
  }
}

TEST_CASE("a wear run checkpointed mid-way and restarted writes the uninterrupted datasets",
          "[checkpoint][wear]") {
  // The wear scene rebuilds its sample from the options (deposition, settling), counts its
  // initial bonds, then restores: damage, friction and q/p must continue bit for bit.
  const auto directory = scratch_directory("checkpoint_wear");
  const std::string wear =
      "run -scene wear -wear_length 10 -wear_height 5 -wear_settle_steps 60 -wear_figures 0 ";
  const std::string whole = (directory / "whole.h5").string();
  REQUIRE(run_cli(wear + "-steps 120 -output " + whole).status == 0);
  const std::string checkpoint = (directory / "wear.checkpoint.h5").string();
  const CommandResult part = run_cli(wear + "-steps 60 -checkpoint_every 60 -checkpoint " +
                                     checkpoint + " -output " + (directory / "first.h5").string());
  INFO(part.output);
  REQUIRE(part.status == 0);
  const std::string continued = (directory / "continued.h5").string();
  const CommandResult rest =
      run_cli(wear + "-steps 120 -restart " + checkpoint + " -output " + continued);
  INFO(rest.output);
  REQUIRE(rest.status == 0);
  // Every dataset of the uninterrupted run, the same bytes (the continued file also keeps the
  // shorter run's last snapshot, 000060, which the whole run has no reason to write).
  const std::vector<Dataset> b = datasets_of(continued);
  int compared = 0;
  for (const Dataset& expected : datasets_of(whole)) {
    if (expected.name.rfind("steps/seconds_", 0) == 0 || expected.name == "steps/pattern_reused")
      continue;
    INFO(expected.name);
    const auto found =
        std::find_if(b.begin(), b.end(), [&](const Dataset& d) { return d.name == expected.name; });
    REQUIRE(found != b.end());
    CHECK(found->bytes == expected.bytes);
    ++compared;
  }
  CHECK(compared > 20);
}

TEST_CASE("malformed checkpoints are refused with the file named", "[checkpoint]") {
  const auto directory = scratch_directory("checkpoint_bad");
  const std::string good = column_checkpoint(directory);
  const std::string restart = "run -scene column -steps 12 -restart ";
  const std::string output = (directory / "never.h5").string();
  const auto refused = [&](const std::string& file, const std::string& message) {
    const CommandResult run = run_cli(restart + file + " -output " + output);
    INFO(run.output);
    CHECK(run.status == 1);
    CHECK_THAT(run.output, Contains("checkpoint '" + file + "'") && Contains(message));
    CHECK_FALSE(fs::exists(output));
    CHECK(temporaries_in(directory) == 0);
  };
  SECTION("a good one restarts") {
    const std::string restarted = (directory / "restarted.h5").string();
    const CommandResult run = run_cli(restart + good + " -output " + restarted);
    INFO(run.output);
    CHECK(run.status == 0);
    CHECK(fs::exists(restarted));
  }
  SECTION("missing") {
    refused((directory / "absent.h5").string(), "does not exist");
  }
  SECTION("truncated to half") {
    const std::string file = (directory / "truncated.h5").string();
    fs::copy_file(good, file);
    fs::resize_file(file, fs::file_size(good) / 2);
    refused(file, "HDF5 cannot open it");
  }
  SECTION("a dataset of the wrong size") {
    const std::string file = (directory / "short.h5").string();
    fs::copy_file(good, file);
    replace_dataset(file, "/checkpoint/bodies/positions", std::vector<double>(19, 0.01));
    refused(file, "/checkpoint/bodies/positions is not 10 x 2");
  }
  SECTION("NaN in the positions") {
    const std::string file = (directory / "nan.h5").string();
    fs::copy_file(good, file);
    std::vector<double> angles(10, 0.0);
    angles[3] = std::numeric_limits<double>::quiet_NaN();
    replace_dataset(file, "/checkpoint/bodies/angles", angles);
    refused(file, "/checkpoint/bodies/angles has a non-finite value (entry 3)");
  }
  SECTION("its format not a fixed-length string") {
    const std::string file = (directory / "format.h5").string();
    fs::copy_file(good, file);
    replace_with_variable_length_string(file, "/checkpoint", "format", "delassus checkpoint 1");
    refused(file, "attribute format is not a fixed-length string");
  }
  SECTION("of the previous format, with its bond datasets") {
    const std::string file = (directory / "previous.h5").string();
    fs::copy_file(good, file);
    {
      const Hdf5Handle opened =
          delassus::hdf5_file_handle(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
      const Hdf5Handle top =
          delassus::hdf5_group_handle(H5Gopen2(opened.get(), "/checkpoint", H5P_DEFAULT));
      REQUIRE(H5Adelete(top.get(), "format") >= 0);
      REQUIRE(delassus::write_hdf5_string_attribute(top.get(), "format", "delassus-checkpoint-1"));
    }
    refused(file,
            "its format is 'delassus-checkpoint-1', not delassus-checkpoint-2 "
            "(delassus-checkpoint-1 checkpoints");
  }
  SECTION("a bond's adhesion out of range") {
    const std::string file = (directory / "adhesion.h5").string();
    const std::string bonded = (directory / "bond.checkpoint.h5").string();
    REQUIRE(run_cli("run -scene bond -steps 5 -checkpoint_every 5 -checkpoint " + bonded).status ==
            0);
    fs::copy_file(bonded, file);
    std::vector<double> internal(8, 0.0);
    internal[0] = 2.0;  // β of the cohesive zone bond, in [0, 1]
    {
      const Hdf5Handle opened =
          delassus::hdf5_file_handle(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
      const Hdf5Handle dataset = delassus::hdf5_dataset_handle(
          H5Dopen2(opened.get(), "/checkpoint/contacts/internal", H5P_DEFAULT));
      REQUIRE(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       internal.data()) >= 0);
    }
    const CommandResult run = run_cli("run -scene bond -steps 10 -restart " + file);
    CHECK(run.status == 1);
    CHECK_THAT(run.output, Contains("checkpoint '" + file + "'") &&
                               Contains("contact 0 has a non-finite or out-of-range impulse, age "
                                        "or internal variable"));
  }
  SECTION("another scene's") {
    const CommandResult run = run_cli("run -scene drop -steps 12 -restart " + good);
    CHECK(run.status == 1);
    CHECK_THAT(run.output, Contains("is of -scene column, not of -scene drop"));
  }
}

TEST_CASE("a restart with other physics, or bad checkpoint options, is refused naming the option",
          "[checkpoint]") {
  const auto directory = scratch_directory("checkpoint_options");
  const std::string good = column_checkpoint(directory);
  struct Case {
    std::string options, message;
  };
  const std::vector<Case> cases = {
      {"-steps 30 -column_friction 0.5 -restart " + good, "option -column_friction: '0.5'"},
      {"-steps 30 -cs_tol 1e-6 -restart " + good,
       "option -cs_tol: '1e-6' on -restart, not given in checkpoint '" + good +
           "'; a restart must keep the options that change results (only -steps, -output*, "
           "-checkpoint*, -cs_dump_*, monitors and views may differ; the solver's -cs_* too with "
           "-restart_other_solver)"},
      {"-steps 6 -restart " + good, "option -steps: value 6 is not allowed with -restart"},
      {"-checkpoint_every -1 -checkpoint x.h5", "option -checkpoint_every: value -1"},
      {"-checkpoint_seconds -2 -checkpoint x.h5", "option -checkpoint_seconds: value -2"},
      {"-checkpoint_every 5", "option -checkpoint_every needs -checkpoint FILE"},
  };
  for (const Case& c : cases) {
    const CommandResult run =
        run_cli("run -scene column -output " + (directory / "never.h5").string() + " " + c.options);
    INFO(c.options << "\n" << run.output);
    CHECK(run.status == 1);
    CHECK_THAT(run.output, Contains(c.message));
    CHECK_FALSE(fs::exists(directory / "never.h5"));
    CHECK_FALSE(fs::exists("x.h5"));
  }
}

TEST_CASE("a restart with -restart_other_solver may change -cs_*, says so and records it",
          "[checkpoint]") {
  const auto directory = scratch_directory("checkpoint_other_solver");
  const std::string good = column_checkpoint(directory);
  const std::string output = (directory / "continued.h5").string();
  const std::string never = (directory / "never.h5").string();  // refused runs' -output
  const std::string run = "run -scene column -steps 12 -restart " + good + " -output ";
  // The restart of "a solver option changed", checkpointed at its last step, 12; then a second
  // restart from that checkpoint to step 18 with -cs_tol 1e-7, writing `second_output`.
  const auto restart_twice = [&](const std::string& checkpoint, const std::string& second_output,
                                 const std::function<void()>& between) {
    const CommandResult first = run_cli(run + output + " -restart_other_solver -cs_tol 1e-6 " +
                                        "-checkpoint_every 6 -checkpoint " + checkpoint);
    INFO(first.output);
    REQUIRE(first.status == 0);
    REQUIRE(checkpoint_step(checkpoint) == 12);
    between();
    return run_cli("run -scene column -steps 18 -restart " + checkpoint + " -output " +
                   second_output + " -restart_other_solver -cs_tol 1e-7");
  };
  SECTION("a solver option changed") {
    const CommandResult restarted = run_cli(run + output + " -restart_other_solver -cs_tol 1e-6");
    INFO(restarted.output);
    REQUIRE(restarted.status == 0);
    const std::string change = "-cs_tol '1e-6' (checkpoint: not given)";
    CHECK_THAT(restarted.output,
               Contains("with another contact solver (-restart_other_solver): " + change +
                        "; from step 7 on the run is not the uninterrupted one"));
    CHECK(read_string_attribute(output, "/run", "solver_changes") == "from step 7: " + change);
  }
  SECTION("a second restart adds its line to the first's") {
    const std::string again = (directory / "again.h5").string();
    const CommandResult restarted =
        restart_twice((directory / "second.checkpoint.h5").string(), again, [] {});
    INFO(restarted.output);
    REQUIRE(restarted.status == 0);
    CHECK_THAT(restarted.output, Contains("-cs_tol '1e-7' (checkpoint: '1e-6'); from step 13 on"));
    CHECK(read_string_attribute(again, "/run", "solver_changes") ==
          "from step 7: -cs_tol '1e-6' (checkpoint: not given)\n"
          "from step 13: -cs_tol '1e-7' (checkpoint: '1e-6')");
  }
  SECTION("a checkpoint whose copied output holds a foreign solver_changes is refused") {
    const std::string checkpoint = (directory / "first.checkpoint.h5").string();
    const CommandResult refused = restart_twice(checkpoint, never, [&] {
      replace_with_variable_length_string(checkpoint, "/output/run", "solver_changes",
                                          "from step 7: -cs_tol '1e-6'");
    });
    INFO(refused.output);
    CHECK(refused.status == 1);
    CHECK_THAT(refused.output,
               Contains("cannot write run output '" + never +
                        "': attribute /run solver_changes (from the checkpoint) is not a "
                        "fixed-length string"));
    CHECK_FALSE(fs::exists(never));
    CHECK(temporaries_in(directory) == 0);
  }
  SECTION("a failing step names the last checkpoint; the run goes on from it") {
    // Three NSGS sweeps solve the chain until its impact, at step 3.
    const std::string checkpoint = (directory / "chain.checkpoint.h5").string();
    const fs::path chain_output = directory / "chain.h5";
    const std::string chain =
        "run -scene chain -steps 20 -cs_fallback none -checkpoint_every 1 "
        "-checkpoint " +
        checkpoint + " -cs_dump_prefix " + (directory / "chain").string() + " -output " +
        chain_output.string();
    const CommandResult failed = run_cli(chain + " -cs_max_it 3");
    INFO(failed.output);
    CHECK(failed.status == 1);
    CHECK_THAT(failed.output,
               Contains("step 3 (t = 0.003 s") && Contains("did not converge") &&
                   Contains("; to go on from the checkpoint of step 2 with another solver: "
                            "delassus run <the same options> -restart " +
                            checkpoint + " -restart_other_solver -cs_<option> <value>"));
    CHECK_FALSE(fs::exists(chain_output));
    CHECK(checkpoint_step(checkpoint) == 2);
    const CommandResult restarted =
        run_cli(chain + " -restart " + checkpoint + " -restart_other_solver -cs_max_it 100000");
    INFO(restarted.output);
    CHECK(restarted.status == 0);
    CHECK_THAT(restarted.output,
               Contains("restarted from " + checkpoint + " at step 2") &&
                   Contains("-cs_max_it '100000' (checkpoint: '3'); from step 3 on"));
    CHECK(fs::exists(chain_output));
  }
  SECTION("the same solver: nothing to say") {
    const CommandResult restarted = run_cli(run + output + " -restart_other_solver");
    INFO(restarted.output);
    REQUIRE(restarted.status == 0);
    CHECK_THAT(restarted.output, !Contains("another contact solver"));
    const Hdf5Handle file =
        delassus::hdf5_file_handle(H5Fopen(output.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    REQUIRE(file);
    CHECK(H5Aexists_by_name(file.get(), "/run", "solver_changes", H5P_DEFAULT) == 0);
  }
  SECTION("the physics still may not change") {
    const CommandResult refused =
        run_cli(run + never + " -restart_other_solver -column_friction 0.5");
    INFO(refused.output);
    CHECK(refused.status == 1);
    CHECK_THAT(refused.output, Contains("option -column_friction: '0.5'"));
    CHECK_FALSE(fs::exists(never));
  }
  SECTION("without -restart") {
    const CommandResult refused =
        run_cli("run -scene column -steps 12 -restart_other_solver -output " + never);
    CHECK(refused.status == 1);
    CHECK_THAT(refused.output, Contains("option -restart_other_solver needs -restart FILE"));
    CHECK_FALSE(fs::exists(never));
  }
}
