// The generated stress families of the benchmark driver (perf/benchmark_families.hpp) have the
// sizes and ranks their header states; the driver's history recorder keeps what it says; the
// ContactSolver monitor callback it records through sees every measured error.

#include "perf/benchmark_families.hpp"
#include "perf/benchmark_record.hpp"
#include "problem_builders.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

using namespace delassus;
using namespace delassus::benchmark;

using delassus::testing::dense;

namespace {

Eigen::Index rank_of(const Eigen::MatrixXd& matrix) {
  Eigen::FullPivLU<Eigen::MatrixXd> lu(matrix);
  lu.setThreshold(1e-10);
  return lu.rank();
}

std::map<std::string, BenchmarkProblemSource> by_name(std::vector<BenchmarkProblemSource> list) {
  std::map<std::string, BenchmarkProblemSource> sources;
  for (auto& source : list) sources.emplace(source.name, std::move(source));
  return sources;
}

}  // namespace

TEST_CASE("a column of n discs has 3n contacts on 3n dofs and rank(W) <= 3n", "[benchmark]") {
  for (const int discs : {1, 2, 5}) {
    const BenchmarkProblem column = disc_column_problem(discs);
    CHECK(column.problem.contacts() == 3 * discs);
    CHECK(column.problem.size() == 6 * discs);
    CHECK(column.dofs == 3 * discs);
    const Eigen::Index rank = rank_of(dense(column.problem.delassus()));
    CHECK(rank <= 3 * discs);
    CHECK(rank < column.problem.size());
  }
  CHECK_THROWS_AS(disc_column_problem(0), Error);
}

TEST_CASE("duplicated contacts multiply the unknowns and keep the rank of W", "[benchmark]") {
  auto sources = by_name(generated_families({"duplicated"}));
  REQUIRE(sources.size() == 3);
  const BenchmarkProblem once = sources.at("duplicated=1").build();
  const BenchmarkProblem twice = sources.at("duplicated=2").build();
  CHECK(twice.problem.contacts() == 2 * once.problem.contacts());
  CHECK(once.dofs == twice.dofs);
  CHECK(rank_of(dense(twice.problem.delassus())) == rank_of(dense(once.problem.delassus())));
  // The base packing: 120 discs, about two supports each.
  CHECK(once.dofs == 360);
  CHECK(once.problem.contacts() > 200);
  CHECK(once.problem.contacts() < 260);
}

TEST_CASE("a larger alert distance gives more contacts than dofs", "[benchmark]") {
  auto sources = by_name(generated_families({"alert_distance"}));
  const BenchmarkProblem touching = sources.at("alert_distance=0.001").build();
  const BenchmarkProblem wide = sources.at("alert_distance=1").build();
  CHECK(touching.problem.size() > touching.dofs);  // already ≈ 1.3 unknowns per dof
  CHECK(wide.problem.size() > 2 * wide.dofs);
  CHECK(rank_of(dense(wide.problem.delassus())) <= wide.dofs);
}

TEST_CASE("every generated point builds a valid problem that NSGS can start on", "[benchmark]") {
  const std::vector<BenchmarkProblemSource> sources = generated_families({});
  CHECK(sources.size() == 38);
  for (const std::string& family : generated_family_names()) {
    const auto first = std::find_if(sources.begin(), sources.end(),
                                    [&](const auto& source) { return source.family == family; });
    REQUIRE(first != sources.end());
    const BenchmarkProblem point = first->build();
    INFO(first->name);
    CHECK_NOTHROW(point.problem.validate());
    ContactSolver solver;
    solver.set_max_iterations(5);
    OwnedVec impulse = create_impulse_vector(point.problem);
    int measurements = 0;
    solver.set_monitor_callback([&](int, double) { ++measurements; });
    const SolveSummary summary = solver.solve(point.problem, impulse);
    CHECK(std::isfinite(summary.error));
    CHECK(measurements >= 1);
  }
  CHECK_THROWS_AS(generated_families({"no_such_family"}), Error);
}

TEST_CASE("the history recorder keeps the first, the last and every factor 1.25", "[benchmark]") {
  HistoryRecorder recorder;
  recorder.start();
  recorder.record(1, 1.0);
  recorder.record(2, 0.99);  // thinned: neither error nor (likely) time moved enough
  recorder.record(3, 0.5);
  recorder.record(4, 0.49);
  const std::vector<HistorySample> samples = recorder.finish();
  REQUIRE(samples.size() >= 3);
  CHECK(samples.front().iteration == 1);
  CHECK(samples.back().iteration == 4);
  CHECK(std::find_if(samples.begin(), samples.end(),
                     [](const HistorySample& s) { return s.iteration == 3; }) != samples.end());
}

TEST_CASE("the monitor callback sees every measured error; a bad option value is refused",
          "[benchmark]") {
  const BenchmarkProblem column = disc_column_problem(5);
  ContactSolver solver;
  std::vector<double> seen;
  solver.set_monitor_callback([&](int, double error) { seen.push_back(error); });
  OwnedVec impulse = create_impulse_vector(column.problem);
  const SolveSummary summary = solver.solve(column.problem, impulse);
  REQUIRE(summary.converged());
  REQUIRE(seen.size() == summary.history.size());
  CHECK(seen.back() == summary.history.back().error);
  {
    // The options block is closed on the error path (the leak the options fuzzer found), and
    // the database still works for the next solver.
    const testing::ScopedOption bad("-cs_tol", "abc");
    ContactSolver refused;
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);  // no traceback in the test log
    CHECK_THROWS_WITH(refused.set_from_options(), Catch::Contains("abc"));
    PetscPopErrorHandler();
  }
  ContactSolver next;
  CHECK_NOTHROW(next.set_from_options());
  CHECK(next.tolerance() == 1e-8);
}
