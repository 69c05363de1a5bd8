// Semismooth Newton (nsn) and the proximal point around it (prox): quadratic convergence near
// the solution, agreement with known solutions, every linear-solver route, the fclib problems
// (success only where it is reliable, otherwise a failure that is REPORTED), bad options, and
// the nested KSP in -cs_view.

#include "cli_runner.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/contact_solver.hpp"

#include <sys/wait.h>
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace delassus;
using delassus::testing::CommandResult;
using delassus::testing::count_lines;
using delassus::testing::known_problem;
using delassus::testing::run_cli;
using delassus::testing::ScopedOption;
using delassus::testing::values_of;
namespace fs = std::filesystem;

namespace {

SolveSummary solve_with(const std::string& type, ContactProblem& problem, OwnedVec& impulse,
                        double tolerance, int max_iterations, bool from_options = false) {
  ContactSolver solver;
  solver.set_type(type);
  if (from_options) solver.set_from_options();
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(max_iterations);
  solver.set_max_time(60.0);
  impulse = create_impulse_vector(problem);
  return solver.solve(problem, impulse);
}

std::string view_text(const ContactSolver& solver) {
  const fs::path path = testing::scratch_directory("newton") / "view.txt";
  PetscViewer viewer = nullptr;
  DELASSUS_PETSC(PetscViewerASCIIOpen(PETSC_COMM_SELF, path.c_str(), &viewer));
  solver.view(viewer);
  DELASSUS_PETSC(PetscViewerDestroy(&viewer));
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("nsn converges quadratically near the solution", "[newton]") {
  for (int dimension : {2, 3}) {
    for (unsigned seed : {1u, 5u, 9u}) {
      CAPTURE(dimension, seed);
      auto [problem, expected] = known_problem(dimension, seed);
      OwnedVec impulse;
      const SolveSummary summary = solve_with("nsn", problem, impulse, 1e-14, 50);
      REQUIRE(summary.converged());
      std::ostringstream ratios;
      int checked = 0, near_steps = 0;
      for (std::size_t k = 0; k + 1 < summary.history.size(); ++k) {
        const double now = summary.history[k].error, next = summary.history[k + 1].error;
        if (now > 1e-2) continue;  // not yet near the solution
        ++near_steps;
        ratios << " e" << k + 1 << "/e" << k << "^2=" << next / (now * now);
        // Above the rounding floor a Newton step squares the error (up to a constant); the
        // floor itself (~1e-16) cannot be squared further.
        CHECK(next <= 100.0 * now * now + 1e-15);
        ++checked;
      }
      INFO("error history:" << [&] {
        std::ostringstream h;
        for (const auto& sample : summary.history) h << " " << sample.error;
        return h.str();
      }());
      WARN("dimension " << dimension << " seed " << seed << " ratios:" << ratios.str());
      CHECK(checked >= 1);
      // Quadratic: from 1e-2 to 1e-14 takes a handful of steps, never a long linear tail.
      CHECK(near_steps <= 5);
      CHECK((values_of(impulse) - expected).norm() <= 1e-10 * expected.norm());
    }
  }
}

TEST_CASE("nsn and prox find the known solution to 1e-10", "[newton]") {
  for (const char* type : {"nsn", "prox"}) {
    for (int dimension : {2, 3}) {
      for (unsigned seed : {2u, 3u, 7u}) {
        CAPTURE(type, dimension, seed);
        auto [problem, expected] = known_problem(dimension, seed);
        OwnedVec impulse;
        const SolveSummary summary = solve_with(type, problem, impulse, 1e-10, 200);
        CHECK(summary.converged());
        CHECK(summary.error <= 1e-10);
        CHECK(summary.iterations >= 1);
        CHECK((values_of(impulse) - expected).norm() <= 1e-8 * expected.norm());
      }
    }
  }
}

TEST_CASE("nsn with Fischer-Burmeister finds the known solution, quadratically at the end",
          "[newton]") {
  ScopedOption formulation("-cs_nsn_formulation", "fb");
  for (int dimension : {2, 3}) {
    for (unsigned seed : {2u, 3u, 7u}) {
      CAPTURE(dimension, seed);
      auto [problem, expected] = known_problem(dimension, seed);
      OwnedVec impulse;
      const SolveSummary summary = solve_with("nsn", problem, impulse, 1e-13, 100, true);
      CHECK(summary.converged());
      CHECK((values_of(impulse) - expected).norm() <= 1e-10 * expected.norm());
      std::ostringstream ratios;
      for (std::size_t k = 0; k + 1 < summary.history.size(); ++k) {
        const double now = summary.history[k].error, next = summary.history[k + 1].error;
        if (now > 1e-3) continue;
        ratios << " " << next / (now * now);
        // FB's constant is larger than AC's (measured 200-5000 in 3D: the Jordan-algebra
        // square root curves more than AC's projections); bounded ratios are what matter.
        CHECK(next <= 1e4 * now * now + 1e-14);
      }
      WARN("FB dimension " << dimension << " seed " << seed << " steps " << summary.iterations
                           << " e_{k+1}/e_k^2:" << ratios.str());
    }
  }
}

TEST_CASE("nsn converges with every linear solver route", "[newton]") {
  struct Route {
    const char* name;
    std::vector<std::pair<const char*, const char*>> options;
    const char* shown;  // what -cs_view must then show
  };
  const std::vector<Route> routes = {
      {"gmres + ilu", {{"-cs_nsn_ksp_type", "gmres"}, {"-cs_nsn_pc_type", "ilu"}}, "gmres"},
      {"umfpack", {{"-cs_nsn_pc_factor_mat_solver_type", "umfpack"}}, "umfpack"},
      {"klu", {{"-cs_nsn_pc_factor_mat_solver_type", "klu"}}, "klu"},
      {"mumps", {{"-cs_nsn_pc_factor_mat_solver_type", "mumps"}}, "mumps"},
      {"default", {}, "preonly"},
  };
  for (const auto& route : routes) {
    for (int dimension : {2, 3}) {
      CAPTURE(route.name, dimension);
      std::vector<std::unique_ptr<ScopedOption>> set;
      for (const auto& [name, value] : route.options)
        set.push_back(std::make_unique<ScopedOption>(name, value));
      auto [problem, expected] = known_problem(dimension, 4);
      ContactSolver solver;
      solver.set_type("nsn");
      solver.set_from_options();
      solver.set_tolerance(1e-10);
      solver.set_max_iterations(100);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = solver.solve(problem, impulse);
      CHECK(summary.converged());
      CHECK((values_of(impulse) - expected).norm() <= 1e-8 * expected.norm());
      const std::string text = view_text(solver);
      CHECK_THAT(text, Catch::Contains(route.shown));
      CHECK_THAT(text, Catch::Contains("KSP Object"));
    }
  }
}

TEST_CASE("prox nests the inner Newton's options under -cs_prox_", "[newton]") {
  ScopedOption factor("-cs_prox_nsn_pc_factor_mat_solver_type", "umfpack");
  ScopedOption search("-cs_prox_nsn_linesearch", "nonmonotone");
  auto [problem, expected] = known_problem(3, 6);
  ContactSolver solver;
  solver.set_type("prox");
  solver.set_from_options();
  solver.set_tolerance(1e-10);
  OwnedVec impulse = create_impulse_vector(problem);
  const SolveSummary summary = solver.solve(problem, impulse);
  CHECK(summary.converged());
  CHECK((values_of(impulse) - expected).norm() <= 1e-8 * expected.norm());
  const std::string text = view_text(solver);
  CHECK_THAT(text, Catch::Contains("umfpack"));
  CHECK_THAT(text, Catch::Contains("line search nonmonotone"));
  CHECK_THAT(text, Catch::Contains("PROX"));
}

TEST_CASE("every nsn line search reaches the known solution", "[newton]") {
  for (const char* search : {"armijo", "nonmonotone", "goldstein"}) {
    for (const char* rho_kind : {"fixed", "diagonal"}) {
      for (int dimension : {2, 3}) {
        CAPTURE(search, rho_kind, dimension);
        ScopedOption line_search("-cs_nsn_linesearch", search);
        ScopedOption kind("-cs_nsn_rho_kind", rho_kind);
        auto [problem, expected] = known_problem(dimension, 8);
        OwnedVec impulse;
        const SolveSummary summary = solve_with("nsn", problem, impulse, 1e-10, 100, true);
        CHECK(summary.converged());
        CHECK((values_of(impulse) - expected).norm() <= 1e-8 * expected.norm());
      }
    }
  }
}

TEST_CASE("nsn and prox on the fclib problems report what they achieve", "[newton]") {
  // Expected outcomes as measured (deterministic runs; nsn with its default zero-pivot shift).
  // Where a plain Newton breaks down on a rank-deficient W (Capsules) the solve must say so.
  struct Case {
    const char* file;
    bool nsn_converges;
    bool prox_converges;
  };
  const std::vector<Case> cases = {
      {"fclib/local_problem_test.hdf5", true, true},
      {"fclib/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", true, true},
      {"fclib/Capsules-i125-1213.hdf5", false, true},  // nsn: line search fails at 1.6e-2
      {"fclib/FC2D_SliderCrankLagrangian00000.hdf5", true, true},
      {"fclib/fc2d_granularflowonwall_00667_00000.hdf5", true, true},
  };
  for (const auto& c : cases) {
    const auto path = testing::shared_data_file(c.file);
    if (!path) continue;
    for (const char* type : {"nsn", "prox"}) {
      CAPTURE(c.file, type);
      ContactProblem problem = read_fclib_problem(*path);
      ContactSolver solver;
      solver.set_type(type);
      solver.set_tolerance(1e-8);
      solver.set_max_iterations(200);
      solver.set_max_time(20.0);
      OwnedVec impulse = create_impulse_vector(problem);
      const SolveSummary summary = solver.solve(problem, impulse);
      WARN(c.file << " " << summary.brief_report() << " " << summary.message);
      const bool expect = std::string(type) == "nsn" ? c.nsn_converges : c.prox_converges;
      if (expect) {
        CHECK(summary.converged());
        CHECK(summary.error <= 1e-8);
      } else if (!summary.converged()) {
        // The failure is reported, never dressed up as an answer.
        CHECK(!summary.usable());
        CHECK(summary.error > 1e-8);
        CHECK(!summary.message.empty());
      }
    }
  }
}

TEST_CASE("bad nsn and prox options are refused with the option, the value and the range",
          "[newton]") {
  const auto refused = [](const char* type, const char* name, const char* value) {
    ScopedOption option(name, value);
    ContactSolver solver;
    solver.set_type(type);
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains(name) && Catch::Contains(value));
  };
  refused("nsn", "-cs_nsn_rho", "-1");
  refused("nsn", "-cs_nsn_rho", "0");
  refused("nsn", "-cs_nsn_formulation", "natural");
  refused("nsn", "-cs_nsn_linesearch", "wolfe");
  refused("nsn", "-cs_nsn_rho_kind", "spectral");
  refused("nsn", "-cs_nsn_linesearch_memory", "0");
  refused("nsn", "-cs_nsn_linesearch_c", "0.7");
  refused("prox", "-cs_prox_sigma", "-2");
  refused("prox", "-cs_prox_shrink", "1.5");
  refused("prox", "-cs_prox_grow", "0.5");
  refused("prox", "-cs_prox_max_inner_it", "0");
  refused("prox", "-cs_prox_inner_tolerance_ratio", "2");
  refused("prox", "-cs_prox_nsn_rho", "-1");  // the inner Newton's, nested
}

TEST_CASE("the solver view shows the nested KSP and help lists the Newton options", "[newton]") {
  auto [problem, expected] = known_problem(2, 3);
  const fs::path directory = testing::scratch_directory("newton");
  fs::create_directories(directory);
  const fs::path file = directory / "known.hdf5";
  write_fclib_problem(file.string(), problem);

  const CommandResult view = run_cli("solve -problem " + file.string() +
                                     " -cs_type nsn -cs_tol 1e-10 -cs_view "
                                     "-cs_nsn_pc_factor_mat_solver_type klu");
  INFO(view.output);
  CHECK(view.status == 0);
  CHECK_THAT(view.output, Catch::Contains("NSN: semismooth Newton"));
  CHECK_THAT(view.output, Catch::Contains("KSP Object: (cs_nsn_)"));
  CHECK_THAT(view.output, Catch::Contains("type: preonly"));
  CHECK_THAT(view.output, Catch::Contains("klu"));

  const CommandResult prox =
      run_cli("solve -problem " + file.string() + " -cs_type prox -cs_tol 1e-10 -cs_view");
  INFO(prox.output);
  CHECK(prox.status == 0);
  CHECK_THAT(prox.output, Catch::Contains("KSP Object: (cs_prox_nsn_)"));

  const CommandResult help = run_cli("solve -problem " + file.string() + " -help");
  INFO(help.output);
  for (const char* option :
       {"-cs_nsn_linesearch", "-cs_nsn_rho_kind", "-cs_nsn_formulation", "-cs_prox_sigma",
        "-cs_prox_inner_tolerance_ratio", "-cs_prox_nsn_rho"})
    CHECK_THAT(help.output, Catch::Contains(option));
}
