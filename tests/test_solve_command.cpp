// `delassus solve` as a user runs it: the summary line, the exit codes, the solution file, and
// one-line errors naming the culprit for bad input.

#include "cli_runner.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/common_error.hpp"

#include <hdf5.h>
#include <sys/wait.h>
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

using namespace delassus;
using delassus::testing::CommandResult;
using delassus::testing::count_lines;
using delassus::testing::run_cli;
namespace fs = std::filesystem;

namespace {

fs::path scratch_directory() {
  const fs::path directory = testing::scratch_directory("solve-command");
  fs::create_directories(directory);
  return directory;
}

// A valid 2D problem of three contacts written with our writer.
fs::path write_small_problem(const std::string& name) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(6, 6) * 2.0;
  w(0, 2) = w(2, 0) = 0.5;
  Eigen::VectorXd q(6);
  q << -1.0, 0.2, -0.5, -0.3, 0.4, 0.0;
  ContactProblem problem = testing::dense_problem(2, w, q, {0.3, 0.3, 0.3});
  const fs::path path = scratch_directory() / name;
  write_fclib_problem(path.string(), problem);
  return path;
}

// Replaces a double dataset of an existing file with `values` (possibly of another length).
void replace_dataset(const fs::path& file, const char* name, const std::vector<double>& values) {
  const hid_t handle = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(handle >= 0);
  REQUIRE(H5Ldelete(handle, name, H5P_DEFAULT) >= 0);
  const hsize_t size = values.size();
  const hid_t space = H5Screate_simple(1, &size, nullptr);
  const hid_t dataset =
      H5Dcreate2(handle, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(handle);
}

}  // namespace

TEST_CASE("solve prints one summary line and exits 0 on convergence", "[cli]") {
  const fs::path problem = write_small_problem("small.hdf5");
  const CommandResult result = run_cli("solve -problem " + problem.string() + " -cs_tol 1e-12");
  INFO(result.output);
  CHECK(result.status == 0);
  CHECK(count_lines(result.output) == 1);
  CHECK_THAT(result.output, Catch::StartsWith("contacts=3 dim=2 nnz=8 solver=nsgs "
                                              "reason=CONVERGED_ERROR_TOL iterations="));
  CHECK_THAT(result.output, Catch::Contains(" time_s=") && Catch::Contains(" error="));
}

TEST_CASE("a solve that does not converge exits non-zero and writes no solution", "[cli]") {
  const fs::path problem = write_small_problem("budget.hdf5");
  const fs::path solution = scratch_directory() / "budget-solution.hdf5";
  fs::remove(solution);
  const CommandResult result =
      run_cli("solve -problem " + problem.string() + " -cs_tol 1e-15 -cs_max_it 1 -solution " +
              solution.string());
  INFO(result.output);
  CHECK(result.status == 2);
  CHECK_THAT(result.output, Catch::Contains("reason=DIVERGED_MAX_IT"));
  CHECK_THAT(result.output, Catch::Contains("no solution file written"));
  CHECK_FALSE(fs::exists(solution));
}

TEST_CASE("a written solution scores its error when recomputed from the file alone", "[cli]") {
  for (const char* file : {"fclib/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5",
                           "fclib/fc2d_granularflowonwall_00667_00000.hdf5"}) {
    CAPTURE(file);
    const auto path = testing::shared_data_file(file);
    if (!path) continue;
    const fs::path solution = scratch_directory() / "solution.hdf5";
    fs::remove(solution);
    const CommandResult result =
        run_cli("solve -problem " + *path + " -cs_tol 1e-9 -cs_max_it 100000 -solution " +
                solution.string());
    INFO(result.output);
    REQUIRE(result.status == 0);
    ContactProblem reloaded = read_fclib_problem(solution.string());
    const auto stored = read_fclib_solution(solution.string());
    REQUIRE(stored.has_value());
    OwnedVec impulse = testing::vector_from(
        Eigen::Map<const Eigen::VectorXd>(stored->impulse.data(), stored->impulse.size()),
        reloaded.dimension());
    OwnedVec velocity = create_impulse_vector(reloaded);
    CHECK(common_error(reloaded, impulse, velocity).error <= 1e-9);
    // The stored u is W r + q.
    const Eigen::VectorXd u = testing::values_of(velocity);
    const Eigen::Map<const Eigen::VectorXd> stored_u(stored->velocity.data(),
                                                     stored->velocity.size());
    CHECK((u - stored_u).norm() <= 1e-12 * std::max(1.0, u.norm()));
  }
}

TEST_CASE("bad input gets a one-line error naming the culprit", "[cli]") {
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const fs::path directory = scratch_directory();
  std::vector<Case> cases;
  cases.push_back({"solve -problem " + (directory / "absent.hdf5").string(), "absent.hdf5"});
  cases.push_back({"solve", "-problem"});
  cases.push_back({"solve -problem " + write_small_problem("t.hdf5").string() + " -cs_type foo",
                   "unknown strategy 'foo'"});
  cases.push_back(
      {"solve -problem " + write_small_problem("t.hdf5").string() + " -cs_tol -1", "-cs_tol"});
  {
    const fs::path not_fclib = directory / "not-fclib.hdf5";
    const hid_t handle = H5Fcreate(not_fclib.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(H5Gcreate2(handle, "something_else", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Fclose(handle);
    cases.push_back({"solve -problem " + not_fclib.string(), "not an fclib file"});
  }
  {
    const fs::path nan_q = write_small_problem("nan-q.hdf5");
    replace_dataset(nan_q, "/fclib_local/vectors/q",
                    {-1.0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0});
    cases.push_back({"solve -problem " + nan_q.string(), "q"});
  }
  {
    const fs::path nan_w = write_small_problem("nan-w.hdf5");
    std::vector<double> x(8, 1.0);
    x[3] = std::numeric_limits<double>::infinity();
    replace_dataset(nan_w, "/fclib_local/W/x", x);
    cases.push_back({"solve -problem " + nan_w.string(), "W"});
  }
  {
    const fs::path short_q = write_small_problem("short-q.hdf5");
    replace_dataset(short_q, "/fclib_local/vectors/q", {-1.0, 0.0, 0.0});
    cases.push_back({"solve -problem " + short_q.string(), "q"});
  }
  {
    const fs::path negative_mu = write_small_problem("negative-mu.hdf5");
    replace_dataset(negative_mu, "/fclib_local/vectors/mu", {0.3, -0.1, 0.3});
    cases.push_back({"solve -problem " + negative_mu.string(), "mu"});
  }

  // libhdf5 1.10.8 dies of SIGSEGV on this fuzzer input; the probe child takes the crash.
  cases.push_back({"solve -problem " + std::string(DELASSUS_SOURCE_DIR) +
                       "/tests/fuzz/corpus/fclib/overlapping-local-heap.hdf5",
                   "overlapping-local-heap.hdf5' is malformed: libhdf5 crashed reading it"});
  // libhdf5 1.10.8 asks for 3 GB on this fuzzer input's local heap, then fails the lookup.
  cases.push_back({"solve -problem " + std::string(DELASSUS_SOURCE_DIR) +
                       "/tests/fuzz/corpus/fclib/local-heap-of-3-gb.hdf5",
                   "/fclib_local/vectors/q is missing"});
  // PETSc 3.18 dies of SIGSEGV on an unclosed ${ in a file name; we refuse it first, wherever
  // it is written (single quotes keep the shell from expanding it).
  cases.push_back({"run -scene drop -steps 1 -options_file '${WORKINGDIRECTORY'",
                   "value of option -options_file: '${WORKINGDIRECTORY' has '${' with no '}'"});
  cases.push_back({"run -scene drop -steps 1 -OPTIONS_FILE_YAML 'a${HOME}b${c'", "'a${HOME}b${c'"});
  cases.push_back({"run -scene drop -steps 1 -log_view ':${X'", "-log_view: ':${X'"});
  {
    const fs::path nested = directory / "nested.opts";
    std::ofstream(nested) << "# a comment with ${ is fine\n-cs_tol 1e-8 -log_view :${Y\n";
    cases.push_back({"run -scene drop -steps 1 -options_file " + nested.string(),
                     "options file " + nested.string() + ", value of option -log_view: ':${Y'"});
  }

  // PETSc 3.18 dies of SIGSEGV on a second -prefix_push without a prefix in an options file
  // or PETSC_OPTIONS (found by options_fuzzer).
  {
    const fs::path pushed = directory / "prefix-push.opts";
    std::ofstream(pushed) << "-prefix_push a_\n-prefix_push\n";
    cases.push_back({"run -scene drop -steps 1 -options_file " + pushed.string(),
                     "options file " + pushed.string() +
                         ": option -prefix_push has no value; it needs a prefix"});
  }
  cases.push_back({"run -scene drop -steps 1 -prefix_push a_ -PREFIX_PUSH",
                   "command line: option -PREFIX_PUSH has no value"});

  for (const Case& test : cases) {
    CAPTURE(test.arguments);
    const CommandResult result = run_cli(test.arguments);
    INFO(result.output);
    CHECK(result.status == 1);
    CHECK(count_lines(result.output) == 1);
    CHECK_THAT(result.output,
               Catch::StartsWith("delassus: error: ") && Catch::Contains(test.expected));
  }
  // The environment PETSc reads its options from, inherited by the child.
  for (const auto& [environment, expected] :
       {std::pair{"-log_view :${Z", "PETSC_OPTIONS, value of option -log_view: ':${Z' has '${'"},
        std::pair{"-prefix_push a_ -prefix_push",
                  "PETSC_OPTIONS: option -prefix_push has no value"}}) {
    setenv("PETSC_OPTIONS", environment, 1);
    const CommandResult from_environment = run_cli("run -scene drop -steps 1");
    unsetenv("PETSC_OPTIONS");
    CHECK(from_environment.status == 1);
    CHECK_THAT(from_environment.output, Catch::Contains(expected));
  }
}

TEST_CASE("a global fclib problem is refused with a clear error", "[cli]") {
  const auto global = testing::shared_data_file("fclib/Box_Stacks-i0122-82-5.hdf5");
  if (!global) return;
  const CommandResult result = run_cli("solve -problem " + *global);
  INFO(result.output);
  CHECK(result.status == 1);
  CHECK(count_lines(result.output) == 1);
  CHECK_THAT(result.output, Catch::Contains("global problems are not supported yet"));
}

TEST_CASE("solve with -help lists the options of every strategy", "[cli]") {
  const CommandResult result = run_cli("solve -help");
  INFO(result.output);
  CHECK(result.status == 0);
  for (const char* option :
       {"-cs_type", "-cs_tol", "-cs_max_it", "-cs_monitor", "-cs_converged_reason", "-cs_view",
        "-cs_nsgs_omega", "-cs_nsgs_ordering", "-cs_nsgs_seed", "-cs_eg_rho", "-problem",
        "-cs_fallback", "-cs_nsn_ksp_type", "-cs_prox_nsn_pc_type", "-cs_vi_snes_type",
        "-cs_tao_tao_type"})
    CHECK_THAT(result.output, Catch::Contains(option));
}

TEST_CASE("a misspelt option is named in a warning; a used one is not", "[cli]") {
  const fs::path problem = write_small_problem("unused_option.hdf5");
  const CommandResult misspelt =
      run_cli("solve -problem " + problem.string() + " -cs_tolerance 1e-3 -cs_tol 1e-9");
  INFO(misspelt.output);
  CHECK(misspelt.status == 0);
  CHECK_THAT(misspelt.output,
             Catch::Contains("warning: option -cs_tolerance 1e-3 was given but never used"));
  CHECK_THAT(misspelt.output, !Catch::Contains("option -cs_tol 1e-9 was given"));
}
