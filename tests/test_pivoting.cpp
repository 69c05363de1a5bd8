// The pivoting references (solvers/strategies/lemke.cpp, solvers/strategies/enumerative.cpp): exact
// answers on the Siconos LCP test data and on 2D friction through its LCP form, honest failures
// where no solution exists or the method cannot reach one, and `delassus solve -lcp` as a user runs
// it.

#include "cli_runner.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/files/lcp_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/forms/contact_lcp.hpp"
#include "solvers/forms/dense_lcp.hpp"

#include <hdf5.h>
#include <sys/wait.h>
#include <catch2/catch.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace delassus;
using delassus::testing::CommandResult;
using delassus::testing::count_lines;
using delassus::testing::run_cli;
namespace fs = std::filesystem;

namespace {

struct LcpRun {
  SolveSummary summary;
  Eigen::VectorXd z;
};

LcpRun solve_with(const std::string& type, const LcpProblem& problem, double tolerance = 1e-12,
                  int max_iterations = 10000) {
  ContactSolver solver;
  solver.set_type(type);
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(max_iterations);
  OwnedVec unknowns = create_lcp_vector(problem);
  SolveSummary summary = solver.solve_lcp(problem, unknowns);
  return {std::move(summary), testing::values_of(unknowns)};
}

LcpProblem dense_lcp_problem(const Eigen::MatrixXd& matrix, const Eigen::VectorXd& constant) {
  const auto n = static_cast<PetscInt>(matrix.rows());
  OwnedMat m;
  DELASSUS_PETSC(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, n, nullptr, m.receive()));
  for (PetscInt i = 0; i < n; ++i)
    for (PetscInt j = 0; j < n; ++j)
      if (matrix(i, j) != 0.0) DELASSUS_PETSC(MatSetValue(m, i, j, matrix(i, j), INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(m, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(m, MAT_FINAL_ASSEMBLY));
  return LcpProblem(std::move(m), testing::vector_from(constant, 1));
}

struct ContactRun {
  SolveSummary summary;
  Eigen::VectorXd r;
};

ContactRun solve_contact(const std::string& type, const ContactProblem& problem,
                         double tolerance = 1e-12, int max_iterations = 10000) {
  ContactSolver solver;
  solver.set_type(type);
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(max_iterations);
  OwnedVec impulse = create_impulse_vector(problem);
  SolveSummary summary = solver.solve(problem, impulse);
  return {std::move(summary), testing::values_of(impulse)};
}

// A random well-posed 2D problem: diagonally dominant SPD W and small μ, so r is unique.
ContactProblem random_2d_problem(unsigned seed, int contacts) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int m = 2 * contacts;
  Eigen::MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  const Eigen::MatrixXd w =
      0.2 * factor * factor.transpose() + 2.0 * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd q(m);
  for (int i = 0; i < m; ++i) q[i] = uniform(generator);
  std::vector<double> mu(contacts);
  for (double& value : mu) value = 0.1 + 0.1 * (uniform(generator) + 1.0);
  return testing::dense_problem(2, w, q, mu);
}

fs::path scratch_directory() {
  const fs::path directory = testing::scratch_directory("pivoting");
  fs::create_directories(directory);
  return directory;
}

std::size_t dataset_length(const fs::path& file, const char* name) {
  const hid_t handle = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(handle >= 0);
  const hid_t dataset = H5Dopen2(handle, name, H5P_DEFAULT);
  REQUIRE(dataset >= 0);
  const hid_t space = H5Dget_space(dataset);
  const auto length = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(handle);
  return length;
}

}  // namespace

TEST_CASE("lemke and enum solve the diagonal lcp_trivial: z_i = 1/i by hand", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_trivial.dat");
  if (!path) return;
  const LcpProblem problem = read_lcp_file(*path);
  Eigen::VectorXd expected(9);
  for (int i = 0; i < 9; ++i) expected[i] = 1.0 / (i + 1);  // w_i = i z_i − 1 = 0
  for (const char* type : {"lemke", "enum"}) {
    CAPTURE(type);
    const LcpRun run = solve_with(type, problem);
    CHECK(run.summary.converged());
    CHECK(run.summary.error <= 1e-15);
    CHECK((run.z - expected).norm() <= 1e-15);
  }
}

TEST_CASE("lemke and enum on every shared LCP: converged to 1e-12 or a stated failure",
          "[pivoting]") {
  struct Expected {
    const char* file;
    bool lemke_converges, enum_converges;
  };
  const Expected table[] = {{"lcp_CPS_1.dat", true, true},     {"lcp_CPS_2.dat", true, true},
                            {"lcp_CPS_3.dat", false, true},    {"lcp_CPS_4.dat", true, true},
                            {"lcp_CPS_4bis.dat", true, true},  {"lcp_CPS_5.dat", true, true},
                            {"lcp_deudeu.dat", true, true},    {"lcp_enum_fails.dat", true, true},
                            {"lcp_exp_murty.dat", true, true}, {"lcp_ortiz.dat", true, true},
                            {"lcp_trivial.dat", true, true}};
  for (const Expected& expected : table) {
    const auto path = testing::shared_data_file(std::string("lcp/") + expected.file);
    if (!path) continue;
    const LcpProblem problem = read_lcp_file(*path);
    for (const auto& [type, converges] : {std::pair{"lemke", expected.lemke_converges},
                                          std::pair{"enum", expected.enum_converges}}) {
      CAPTURE(expected.file, type);
      const LcpRun run = solve_with(type, problem);
      INFO(run.summary.brief_report() << " " << run.summary.message);
      CHECK(run.summary.converged() == converges);
      if (converges) {
        CHECK(run.summary.error <= 1e-12);
        // The verdict agrees with a check of the definition: z ≥ 0, w ≥ 0, zᵀw = 0.
        const DenseLcp lcp = dense_lcp(problem);
        const Eigen::VectorXd w = lcp.matrix * run.z + lcp.constant;
        CHECK(run.z.minCoeff() >= 0.0);
        CHECK(w.minCoeff() >= -1e-12 * (1 + lcp.constant.norm()));
        CHECK(std::abs(run.z.dot(w)) <= 1e-12 * (1 + lcp.constant.norm()) * (1 + run.z.norm()));
      } else {
        CHECK_FALSE(run.summary.usable());
        CHECK_FALSE(run.summary.message.empty());
      }
    }
  }
}

TEST_CASE("lcp_CPS_1: the answers lie on the solution set z1 + z2 = 1", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_CPS_1.dat");
  if (!path) return;
  const LcpProblem problem = read_lcp_file(*path);
  for (const char* type : {"lemke", "enum"}) {
    CAPTURE(type);
    const LcpRun run = solve_with(type, problem);
    REQUIRE(run.summary.converged());
    CHECK(run.z.minCoeff() >= 0.0);
    CHECK(run.z.sum() == Approx(1.0).margin(1e-14));
  }
}

TEST_CASE("Murty's example: 2 pivots as Siconos reads the file, 2^n on Murty's matrix",
          "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_exp_murty.dat");
  if (!path) return;
  // Read column-major (Siconos' convention), the file's M is UPPER triangular (1 on the
  // diagonal, 2 above) and q = −1: z = (0, …, 0, 1) is the unique solution (a P-matrix) and
  // Lemke reaches it in 2 pivots.
  const LcpProblem problem = read_lcp_file(*path);
  const LcpRun run = solve_with("lemke", problem);
  REQUIRE(run.summary.converged());
  CHECK(run.summary.iterations == 2);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(6);
  expected[5] = 1.0;
  CHECK((run.z - expected).norm() <= 1e-14);
  // Murty's M̃(n) is the transpose (lower triangular, the file read row by row): there Lemke
  // with d = 1 walks exactly 2^n pivots to the unique solution.
  for (int n : {4, 6, 9}) {
    CAPTURE(n);
    Eigen::MatrixXd lower = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j) lower(i, j) = 2.0;
    const LcpProblem murty = dense_lcp_problem(lower, -Eigen::VectorXd::Ones(n));
    const LcpRun exponential = solve_with("lemke", murty);
    CHECK(exponential.summary.converged());
    CHECK(exponential.summary.iterations == (1 << n));
    const LcpRun budget = solve_with("lemke", murty, 1e-12, 10);
    CHECK(budget.summary.reason == ConvergedReason::diverged_max_it);
    CHECK(budget.summary.iterations == 10);
  }
}

TEST_CASE("an LCP with no solution is reported as a failure, never usable", "[pivoting]") {
  // 1 × 1: w = −z − 1 < 0 for every z ≥ 0.
  const LcpProblem scalar =
      dense_lcp_problem(-Eigen::MatrixXd::Ones(1, 1), -Eigen::VectorXd::Ones(1));
  // 2 × 2 skew: w₂ = −z₁ − 1 < 0 for every z ≥ 0.
  Eigen::Matrix2d skew;
  skew << 0, 1, -1, 0;
  const LcpProblem rotation = dense_lcp_problem(skew, -Eigen::Vector2d::Ones());
  for (const LcpProblem* problem : {&scalar, &rotation}) {
    const LcpRun lemke = solve_with("lemke", *problem);
    INFO(lemke.summary.message);
    CHECK(lemke.summary.reason == ConvergedReason::diverged_breakdown);
    CHECK_FALSE(lemke.summary.usable());
    CHECK_THAT(lemke.summary.message, Catch::StartsWith("ray termination after"));
    const LcpRun enumeration = solve_with("enum", *problem);
    INFO(enumeration.summary.message);
    CHECK(enumeration.summary.reason == ConvergedReason::diverged_breakdown);
    CHECK_FALSE(enumeration.summary.usable());
    CHECK_THAT(enumeration.summary.message, Catch::StartsWith("no solution among 2^"));
  }
}

TEST_CASE("the size guards refuse a large LCP with a reason, not an allocation", "[pivoting]") {
  const LcpProblem problem =
      dense_lcp_problem(Eigen::MatrixXd::Identity(3, 3) * 2.0, -Eigen::VectorXd::Ones(3));
  for (const auto& [type, option] :
       {std::pair{"lemke", "-cs_lemke_max_size"}, std::pair{"enum", "-cs_enum_max_size"}}) {
    CAPTURE(type);
    const testing::ScopedOption guard(option, "2");
    ContactSolver solver;
    solver.set_type(type);
    solver.set_from_options();
    OwnedVec unknowns = create_lcp_vector(problem);
    const SolveSummary summary = solver.solve_lcp(problem, unknowns);
    CHECK(summary.reason == ConvergedReason::diverged_breakdown);
    CHECK(summary.message == std::string("LCP of 3 unknowns exceeds ") + option + " 2");
  }
  const testing::ScopedOption too_large("-cs_enum_max_size", "31");
  ContactSolver solver;
  solver.set_type("enum");
  REQUIRE_THROWS_WITH(solver.set_from_options(),
                      Catch::Contains("-cs_enum_max_size") && Catch::Contains("[1, 30]"));
}

TEST_CASE("lemke and enum recover the known r of 2D friction problems", "[pivoting]") {
  for (unsigned seed : {1u, 7u, 23u}) {
    auto [problem, solution] = testing::known_problem(2, seed);
    for (const char* type : {"lemke", "enum"}) {
      CAPTURE(seed, type);
      // 6 contacts: 18 LCP unknowns, 2^18 bases for enum.
      const ContactRun run = solve_contact(type, problem, 1e-12, 1 << 18);
      INFO(run.summary.brief_report() << " " << run.summary.message);
      CHECK(run.summary.converged());
      CHECK((run.r - solution).norm() <= 1e-10 * solution.norm());
    }
  }
}

TEST_CASE("lemke, enum and NSGS agree on random well-posed 2D problems", "[pivoting]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const ContactProblem problem = random_2d_problem(seed, 4);
    const ContactRun nsgs = solve_contact("nsgs", problem, 1e-13, 100000);
    const ContactRun lemke = solve_contact("lemke", problem);
    const ContactRun enumeration = solve_contact("enum", problem, 1e-12, 1 << 12);
    CAPTURE(seed);
    REQUIRE(nsgs.summary.converged());
    REQUIRE(lemke.summary.converged());
    REQUIRE(enumeration.summary.converged());
    const double scale = std::max(1.0, nsgs.r.norm());
    CHECK((lemke.r - nsgs.r).norm() <= 1e-8 * scale);
    CHECK((enumeration.r - nsgs.r).norm() <= 1e-8 * scale);
    CHECK((lemke.r - enumeration.r).norm() <= 1e-10 * scale);
  }
}

TEST_CASE("3D friction has no LCP form: lemke says so", "[pivoting]") {
  auto [problem, solution] = testing::known_problem(3, 5, {0.0, 0.5});
  ContactSolver solver;
  solver.set_type("lemke");
  OwnedVec impulse = create_impulse_vector(problem);
  REQUIRE_THROWS_WITH(solver.solve(problem, impulse),
                      Catch::Contains("contact 1") && Catch::Contains("no LCP form"));
}

TEST_CASE("lemke and enum on the slider-crank (2 contacts, 2D, singular W)", "[pivoting]") {
  const auto path = testing::shared_data_file("fclib/FC2D_SliderCrankLagrangian00000.hdf5");
  if (!path) return;
  const ContactProblem problem = read_fclib_problem(*path);
  const ContactRun lemke = solve_contact("lemke", problem);
  const ContactRun enumeration = solve_contact("enum", problem);
  INFO(lemke.summary.brief_report() << " " << lemke.summary.message);
  INFO(enumeration.summary.brief_report() << " " << enumeration.summary.message);
  CHECK(lemke.summary.converged());
  CHECK(enumeration.summary.converged());
  CHECK(lemke.summary.error <= 1e-12);
  CHECK(enumeration.summary.error <= 1e-12);
}

TEST_CASE("lemke on fc2d_granularflowonwall: 2001 LCP unknowns, guard then solve", "[pivoting]") {
  const auto path = testing::shared_data_file("fclib/fc2d_granularflowonwall_00667_00000.hdf5");
  if (!path) return;
  const ContactProblem problem = read_fclib_problem(*path);
  REQUIRE(contact_problem_as_lcp(problem).lcp.size() == 2001);
  {
    const ContactRun refused = solve_contact("lemke", problem);
    CHECK(refused.summary.reason == ConvergedReason::diverged_breakdown);
    CHECK(refused.summary.message == "LCP of 2001 unknowns exceeds -cs_lemke_max_size 2000");
  }
  const testing::ScopedOption guard("-cs_lemke_max_size", "2001");
  ContactSolver solver;
  solver.set_type("lemke");
  solver.set_from_options();
  solver.set_tolerance(1e-10);
  OwnedVec impulse = create_impulse_vector(problem);
  const SolveSummary summary = solver.solve(problem, impulse);
  INFO(summary.brief_report() << " " << summary.message);
  // About 860 pivots and a few seconds; the path ends by the degenerate exit (z0 at 1e-32 of
  // basic values of 1e-18), and the LU refinement of the final basis gives the accuracy.
  CHECK(summary.converged());
  CHECK(summary.error <= 1e-12);
}

TEST_CASE("delassus solve -lcp prints the summary line and writes z and w", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_CPS_5.dat");
  if (!path) return;
  const fs::path solution = scratch_directory() / "cps5.hdf5";
  fs::remove(solution);
  const CommandResult result =
      run_cli("solve -lcp " + *path + " -cs_type lemke -solution " + solution.string());
  INFO(result.output);
  CHECK(result.status == 0);
  CHECK_THAT(result.output, Catch::StartsWith("unknowns=2 nnz=4 solver=lemke "
                                              "reason=CONVERGED_ERROR_TOL iterations="));
  CHECK_THAT(result.output, Catch::Contains(" time_s=") && Catch::Contains(" error="));
  CHECK(std::count(result.output.begin(), result.output.end(), '\n') == 1);
  REQUIRE(fs::exists(solution));
  CHECK(dataset_length(solution, "/solution/z") == 2);
  CHECK(dataset_length(solution, "/solution/w") == 2);
}

TEST_CASE("delassus solve -lcp refuses what it cannot do with one line", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_CPS_5.dat");
  if (!path) return;
  struct Case {
    std::string arguments, expected;
  };
  const fs::path malformed = scratch_directory() / "malformed.dat";
  std::ofstream(malformed) << "2\n0\n2\n2\n2 2\n1 0\n0 oops\n-1 -1\n";
  const std::vector<Case> cases = {
      {"solve -lcp " + *path + " -cs_type nsgs", "strategy nsgs cannot solve an LCP"},
      {"solve -lcp " + malformed.string() + " -cs_type lemke", malformed.string()},
      {"solve -lcp " + *path + " -problem x.hdf5", "exclude each other"},
  };
  for (const Case& test : cases) {
    CAPTURE(test.arguments);
    const CommandResult result = run_cli(test.arguments);
    INFO(result.output);
    CHECK(result.status == 1);
    CHECK(std::count(result.output.begin(), result.output.end(), '\n') == 1);
    CHECK_THAT(result.output,
               Catch::StartsWith("delassus: error: ") && Catch::Contains(test.expected));
  }
}
