// PETSc SNES VI (-cs_type vi) and Tao (-cs_type tao) on LCPs and on contact problems through
// their MCP forms (solvers/forms/box_mcp.hpp): known solutions, agreement with NSGS, degenerate
// LCPs judged by the framework's verdict, refusals with clear errors, and -cs_view through the CLI.

#include "cli_runner.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/forms/box_mcp.hpp"

#include <sys/wait.h>
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

using namespace delassus;
using delassus::testing::CommandResult;
using delassus::testing::count_lines;
using delassus::testing::dense_problem;
using delassus::testing::known_problem;
using delassus::testing::run_cli;
using delassus::testing::ScopedOption;
using delassus::testing::values_of;
using delassus::testing::vector_from;

namespace {

// A solver of `type` with the given options "-name value" set for its set_from_options.
struct Configured {
  std::vector<std::unique_ptr<ScopedOption>> options;
  ContactSolver solver;
};

std::unique_ptr<Configured> configured_solver(
    const std::string& type, const std::vector<std::pair<const char*, const char*>>& options,
    double tolerance = 1e-8) {
  auto result = std::make_unique<Configured>();
  result->options.push_back(std::make_unique<ScopedOption>("-cs_type", type.c_str()));
  for (const auto& [name, value] : options)
    result->options.push_back(std::make_unique<ScopedOption>(name, value));
  result->solver.set_from_options();
  result->solver.set_tolerance(tolerance);
  result->solver.set_max_iterations(200);
  return result;
}

LcpProblem dense_lcp(const Eigen::MatrixXd& matrix, const Eigen::VectorXd& constant) {
  const auto n = static_cast<PetscInt>(matrix.rows());
  OwnedMat m;
  DELASSUS_PETSC(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, n, nullptr, m.receive()));
  for (PetscInt i = 0; i < n; ++i)
    for (PetscInt j = 0; j < n; ++j)
      if (matrix(i, j) != 0.0) DELASSUS_PETSC(MatSetValue(m, i, j, matrix(i, j), INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(m, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(m, MAT_FINAL_ASSEMBLY));
  return LcpProblem(std::move(m), vector_from(constant, 1));
}

// A random 2D problem with a unique solution: W SPD and diagonally dominant, small μ.
ContactProblem random_friction_problem(unsigned seed, int contacts) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int m = 2 * contacts;
  Eigen::MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  const Eigen::MatrixXd w =
      0.2 * factor * factor.transpose() + 1.5 * m * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd q(m);
  for (int i = 0; i < m; ++i) q[i] = uniform(generator) - (i % 2 == 0 ? 0.5 : 0.0);
  std::vector<double> friction(contacts);
  for (auto& mu : friction) mu = 0.2 + 0.2 * (uniform(generator) + 1.0);
  return dense_problem(2, w, q, friction);
}

struct Method {
  const char* type;
  std::vector<std::pair<const char*, const char*>> options;
  std::string label() const {
    std::string text = type;
    for (const auto& [name, value] : options) text += std::string(" ") + name + " " + value;
    return text;
  }
};

const std::vector<Method> friction_2d_methods = {
    {"vi", {{"-cs_vi_form", "lcp"}}},
    {"vi", {{"-cs_vi_form", "box"}}},
    {"vi", {{"-cs_vi_form", "lcp"}, {"-cs_vi_snes_type", "vinewtonssls"}}},
    {"vi", {{"-cs_vi_form", "box"}, {"-cs_vi_snes_type", "vinewtonssls"}}},
    {"tao", {{"-cs_tao_tao_type", "ssils"}, {"-cs_tao_form", "lcp"}}},
    {"tao", {{"-cs_tao_tao_type", "ssfls"}, {"-cs_tao_form", "lcp"}}},
    {"tao", {{"-cs_tao_tao_type", "asils"}, {"-cs_tao_form", "lcp"}}},
    {"tao", {{"-cs_tao_tao_type", "asfls"}, {"-cs_tao_form", "lcp"}}},
    {"tao", {{"-cs_tao_tao_type", "ssils"}, {"-cs_tao_form", "box"}}},
    {"tao", {{"-cs_tao_tao_type", "ssfls"}, {"-cs_tao_form", "box"}}},
    {"tao", {{"-cs_tao_tao_type", "asils"}, {"-cs_tao_form", "box"}}},
    {"tao", {{"-cs_tao_tao_type", "asfls"}, {"-cs_tao_form", "box"}}},
};

// The form a method's options ask for, as the strategies' messages name it.
std::string form_named(const Method& method) {
  for (const auto& [name, value] : method.options)
    if (std::string(name).ends_with("_form"))
      return method.type == std::string("vi") ? std::string("(form ") + value
                                              : std::string("on the ") + value + " form";
  return "";
}

}  // namespace

TEST_CASE("vi and tao recover the known solution of 2D friction problems", "[vi]") {
  for (unsigned seed : {1u, 7u, 21u}) {
    for (const Method& method : friction_2d_methods) {
      CAPTURE(seed, method.label());
      auto [problem, expected] = known_problem(2, seed);
      auto configured = configured_solver(method.type, method.options);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = configured->solver.solve(problem, impulse);
      CAPTURE(summary.brief_report(), summary.message);
      CHECK(summary.converged());
      CHECK(summary.error <= 1e-8);
      CHECK(summary.message.find(form_named(method)) != std::string::npos);
      CHECK((values_of(impulse) - expected).norm() <= 1e-6 * expected.norm());
    }
  }
}

TEST_CASE("frictionless problems: vi, tao ssils and the bound-constrained QP types", "[vi]") {
  const std::vector<Method> methods = {
      {"vi", {}},
      {"vi", {{"-cs_vi_snes_type", "vinewtonssls"}}},
      {"tao", {{"-cs_tao_tao_type", "ssils"}}},
      {"tao", {{"-cs_tao_tao_type", "bqpip"}}},
      {"tao", {{"-cs_tao_tao_type", "blmvm"}}},
      {"tao", {{"-cs_tao_tao_type", "tron"}}},
      {"tao", {{"-cs_tao_tao_type", "gpcg"}}},
  };
  for (int dimension : {2, 3}) {
    for (const Method& method : methods) {
      CAPTURE(dimension, method.label());
      auto [problem, expected] = known_problem(dimension, 5, std::vector<double>(6, 0.0));
      REQUIRE(is_frictionless_signorini(problem));
      auto configured = configured_solver(method.type, method.options);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = configured->solver.solve(problem, impulse);
      CAPTURE(summary.brief_report(), summary.message);
      CHECK(summary.converged());
      CHECK((values_of(impulse) - expected).norm() <= 1e-6 * expected.norm());
    }
  }
}

TEST_CASE("the 2D friction reformulations agree with NSGS on random problems", "[vi]") {
  for (unsigned seed : {3u, 11u, 19u, 42u}) {
    ContactProblem problem = random_friction_problem(seed, 8);
    ContactSolver nsgs;
    nsgs.set_tolerance(1e-11);
    nsgs.set_max_iterations(100000);
    OwnedVec reference = create_impulse_vector(problem);
    REQUIRE(nsgs.solve(problem, reference).converged());
    const Eigen::VectorXd expected = values_of(reference);
    for (const Method& method : friction_2d_methods) {
      CAPTURE(seed, method.label());
      auto configured = configured_solver(method.type, method.options, 1e-10);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = configured->solver.solve(problem, impulse);
      CAPTURE(summary.brief_report(), summary.message);
      CHECK(summary.converged());
      CHECK((values_of(impulse) - expected).norm() <= 1e-7 * (1.0 + expected.norm()));
    }
  }
}

TEST_CASE("vi and tao solve small dense LCPs, judged by the LCP error", "[vi]") {
  const std::vector<Method> methods = {
      {"vi", {}},
      {"vi", {{"-cs_vi_snes_type", "vinewtonssls"}}},
      {"tao", {{"-cs_tao_tao_type", "ssils"}}},
      {"tao", {{"-cs_tao_tao_type", "ssfls"}}},
      {"tao", {{"-cs_tao_tao_type", "asils"}}},
      {"tao", {{"-cs_tao_tao_type", "asfls"}}},
      {"tao", {{"-cs_tao_tao_type", "bqpip"}}},
      {"tao", {{"-cs_tao_tao_type", "gpcg"}}},
  };
  for (const Method& method : methods) {
    CAPTURE(method.label());
    // Sections inside a loop need names of their own, or Catch runs only the first method.
    DYNAMIC_SECTION("identity: z = max(0, -q), " << method.label()) {
      LcpProblem lcp = dense_lcp(Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d(-1.0, 2.0, -3.0));
      auto configured = configured_solver(method.type, method.options);
      OwnedVec z = create_lcp_vector(lcp);
      const SolveSummary summary = configured->solver.solve_lcp(lcp, z);
      CAPTURE(summary.brief_report(), summary.message);
      CHECK(summary.converged());
      CHECK((values_of(z) - Eigen::Vector3d(1.0, 0.0, 3.0)).norm() <= 1e-7);  // LCP error ≤ 1e-8
    }
    DYNAMIC_SECTION("CPS_1: [[1,1],[1,1]], q = (-1,-1), solutions z1 + z2 = 1, "
                    << method.label()) {
      LcpProblem lcp = dense_lcp(Eigen::Matrix2d::Ones(), Eigen::Vector2d(-1.0, -1.0));
      auto configured = configured_solver(method.type, method.options);
      OwnedVec z = create_lcp_vector(lcp);
      const SolveSummary summary = configured->solver.solve_lcp(lcp, z);
      CAPTURE(summary.brief_report(), summary.message);
      // Whatever the solver says, the verdict is the LCP error of what it returned.
      OwnedVec slack = create_lcp_vector(lcp);
      const double error = lcp_error(lcp, z, slack).error;
      CHECK(summary.converged() == (error <= 1e-8));
      CHECK(summary.converged());
      const Eigen::VectorXd answer = values_of(z);
      CHECK(answer.minCoeff() >= -1e-12);
      CHECK(std::abs(answer.sum() - 1.0) <= 1e-7);
    }
    DYNAMIC_SECTION("degenerate: M = [[0,0],[0,1]], q = (0,-1); z1 >= 0 free, z2 = 1, "
                    << method.label()) {
      Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
      m(1, 1) = 1.0;
      LcpProblem lcp = dense_lcp(m, Eigen::Vector2d(0.0, -1.0));
      auto configured = configured_solver(method.type, method.options);
      OwnedVec z = create_lcp_vector(lcp);
      const SolveSummary summary = configured->solver.solve_lcp(lcp, z);
      CAPTURE(summary.brief_report(), summary.message);
      OwnedVec slack = create_lcp_vector(lcp);
      CHECK(summary.converged() == (lcp_error(lcp, z, slack).error <= 1e-8));
      if (summary.converged()) CHECK(std::abs(values_of(z)[1] - 1.0) <= 1e-7);
    }
  }
}

TEST_CASE("a non-converged SNES VI or Tao stop names PETSc's reason", "[vi]") {
  // One iteration cannot solve this; the message must carry the reason, not a claim.
  auto [problem, expected] = known_problem(2, 7);
  for (const Method& method : {Method{"vi", {}}, Method{"tao", {{"-cs_tao_tao_type", "ssils"}}}}) {
    CAPTURE(method.label());
    auto configured = configured_solver(method.type, method.options, 1e-14);
    configured->solver.set_max_iterations(1);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = configured->solver.solve(problem, impulse);
    CAPTURE(summary.message);
    CHECK_FALSE(summary.converged());
    CHECK(summary.reason == ConvergedReason::diverged_max_it);
    CHECK(summary.message.find("DIVERGED_MAX") != std::string::npos);
  }
}

TEST_CASE("vi and tao refuse what has no LCP or box form, and bad options", "[vi]") {
  SECTION("3D friction") {
    auto [problem, expected] = known_problem(3, 7);
    for (const char* type : {"vi", "tao"}) {
      auto configured = configured_solver(type, {});
      OwnedVec impulse = create_impulse_vector(problem);
      const std::string option = std::string("option -cs_") + type +
                                 "_form: 3D friction (mu > 0) "
                                 "has no box or LCP form; use nsgs, nsn or prox";
      CHECK_THROWS_WITH(configured->solver.solve(problem, impulse), Catch::Contains(option));
    }
  }
  SECTION("an unknown form") {
    CHECK_THROWS_WITH(configured_solver("vi", {{"-cs_vi_form", "diag"}}),
                      Catch::Contains("option -cs_vi_form: value 'diag' is not allowed"));
    CHECK_THROWS_WITH(configured_solver("tao", {{"-cs_tao_form", "cone"}}),
                      Catch::Contains("option -cs_tao_form: value 'cone' is not allowed"));
  }
  SECTION("a QP type on 2D friction or a non-symmetric LCP") {
    auto [problem, expected] = known_problem(2, 7);
    for (const char* form : {"lcp", "box"}) {
      auto configured =
          configured_solver("tao", {{"-cs_tao_tao_type", "bqpip"}, {"-cs_tao_form", form}});
      OwnedVec impulse = create_impulse_vector(problem);
      CHECK_THROWS_WITH(configured->solver.solve(problem, impulse),
                        Catch::Contains("option -cs_tao_tao_type: bqpip minimises the QP"));
    }
    Eigen::Matrix2d m;
    m << 2.0, 1.0, 0.0, 2.0;
    LcpProblem lcp = dense_lcp(m, Eigen::Vector2d(-1.0, -1.0));
    auto configured = configured_solver("tao", {{"-cs_tao_tao_type", "tron"}});
    OwnedVec z = create_lcp_vector(lcp);
    CHECK_THROWS_WITH(configured->solver.solve_lcp(lcp, z), Catch::Contains("non-symmetric M"));
  }
}

TEST_CASE("a warm start from the solution stops at once", "[vi]") {
  auto [problem, expected] = known_problem(2, 7);
  for (const Method& method : friction_2d_methods) {
    CAPTURE(method.label());
    auto configured = configured_solver(method.type, method.options);
    configured->solver.set_initial_guess_nonzero(true);
    OwnedVec impulse = vector_from(expected, 2);
    const SolveSummary summary = configured->solver.solve(problem, impulse);
    CAPTURE(summary.message);
    CHECK(summary.converged());
    CHECK(summary.iterations <= 1);
  }
}

TEST_CASE("the solver view shows the nested SNES, KSP and Tao", "[vi][cli]") {
  const auto directory = testing::scratch_directory("vi");
  std::filesystem::create_directories(directory);
  const auto path = directory / "friction.hdf5";
  {
    auto [problem, expected] = known_problem(2, 7);
    write_fclib_problem(path.string(), problem);
  }
  const auto frictionless = directory / "frictionless.hdf5";
  {
    auto [problem, expected] = known_problem(2, 7, std::vector<double>(6, 0.0));
    write_fclib_problem(frictionless.string(), problem);
  }
  SECTION("vi") {
    const CommandResult result =
        run_cli("solve -problem " + path.string() +
                " -cs_type vi -cs_view -cs_vi_snes_type vinewtonssls -cs_vi_form box");
    INFO(result.output);
    CHECK(result.status == 0);
    CHECK(result.output.find("SNES Object: (cs_vi_)") != std::string::npos);
    CHECK(result.output.find("type: vinewtonssls") != std::string::npos);
    CHECK(result.output.find("KSP Object: (cs_vi_)") != std::string::npos);
    CHECK(result.output.find("type: preonly") != std::string::npos);
    CHECK(result.output.find("type: lu") != std::string::npos);
    CHECK(result.output.find("last solve: form box") != std::string::npos);
  }
  SECTION("tao") {
    const CommandResult result = run_cli("solve -problem " + path.string() +
                                         " -cs_type tao -cs_view -cs_tao_tao_type asfls");
    INFO(result.output);
    CHECK(result.status == 0);
    CHECK(result.output.find("Tao Object: (cs_tao_)") != std::string::npos);
    CHECK(result.output.find("type: asfls") != std::string::npos);
  }
  SECTION("tao bqpip on a frictionless problem") {
    const CommandResult result = run_cli("solve -problem " + frictionless.string() +
                                         " -cs_type tao -cs_view -cs_tao_tao_type bqpip");
    INFO(result.output);
    CHECK(result.status == 0);
    CHECK(result.output.find("type: bqpip") != std::string::npos);
    CHECK(result.output.find("QP of the normal form") != std::string::npos);
  }
}

TEST_CASE("vi and tao solve the fclib 2D problems in scaled units", "[vi][fclib]") {
  // fc2d_granularflowonwall has impulses ~1e-22: without make_scaled_mcp PETSc's absolute
  // active-set test (1e-8) sees every component at its bound and vinewtonrsls stalls.
  const std::vector<Method> methods = {
      {"vi", {{"-cs_vi_form", "lcp"}}},
      {"vi", {{"-cs_vi_form", "box"}}},
      {"vi", {{"-cs_vi_snes_type", "vinewtonssls"}}},
      {"tao", {{"-cs_tao_form", "box"}}},
  };
  for (const char* name :
       {"FC2D_SliderCrankLagrangian00000.hdf5", "fc2d_granularflowonwall_00667_00000.hdf5"}) {
    const auto path = testing::shared_data_file(std::string("fclib/") + name);
    if (!path) continue;
    ContactProblem problem = read_fclib_problem(*path);
    for (const Method& method : methods) {
      CAPTURE(name, method.label());
      auto configured = configured_solver(method.type, method.options);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = configured->solver.solve(problem, impulse);
      CAPTURE(summary.message);
      CHECK(summary.converged());
    }
  }
  SECTION("and say why when they cannot: tao on the 3-unknown LCP of granularflowonwall") {
    const auto path = testing::shared_data_file("fclib/fc2d_granularflowonwall_00667_00000.hdf5");
    if (!path) return;
    ContactProblem problem = read_fclib_problem(*path);
    auto configured = configured_solver("tao", {{"-cs_tao_form", "lcp"}});
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = configured->solver.solve(problem, impulse);
    CAPTURE(summary.message);
    CHECK(summary.reason == ConvergedReason::diverged_max_it);
    CHECK(summary.message.find("Tao ssils (complementarity on the lcp form, scaled) stopped with "
                               "DIVERGED_MAXITS") != std::string::npos);
  }
}
