// The solver object, its options and the built-in strategies on problems with known answers.

#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "shared_data.hpp"
#include "solvers/common_error.hpp"
#include "solvers/contact_solver.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace delassus;
using delassus::testing::dense_problem;
using delassus::testing::known_problem;
using delassus::testing::ScopedOption;
using delassus::testing::values_of;

namespace {

class ClaimsSuccess final : public SolverStrategy {
 public:
  explicit ClaimsSuccess(double fill) : fill_(fill) {}
  std::string_view type() const override { return "claims_success"; }
  PetscErrorCode set_from_options(PetscOptionItems*) override { return 0; }
  void view(PetscViewer) const override {}
  StrategyOutcome solve(const ContactProblem&, Vec impulse, SolveContext&) override {
    VecSet(impulse, fill_);
    return {ConvergedReason::converged_error_tol, 1, ""};
  }

 private:
  double fill_;
};

}  // namespace

TEST_CASE("NSGS finds the solution a problem was built from", "[solvers]") {
  for (int dimension : {2, 3}) {
    CAPTURE(dimension);
    auto [problem, expected] = known_problem(dimension, 7);
    ContactSolver solver;
    solver.set_type("nsgs");
    solver.set_tolerance(1e-12);
    solver.set_max_iterations(2000);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver.solve(problem, impulse);
    CHECK(summary.converged());
    CHECK(summary.usable());
    CHECK(summary.error <= 1e-12);
    CHECK((values_of(impulse) - expected).norm() <= 1e-9 * expected.norm());
    CHECK(summary.strategy == "nsgs");
    CHECK(!summary.history.empty());
  }
}

TEST_CASE("extra-gradient finds the same solution", "[solvers]") {
  for (int dimension : {2, 3}) {
    CAPTURE(dimension);
    auto [problem, expected] = known_problem(dimension, 11);
    ContactSolver solver;
    solver.set_type("eg");
    solver.set_tolerance(1e-10);
    solver.set_max_iterations(20000);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver.solve(problem, impulse);
    CHECK(summary.converged());
    CHECK((values_of(impulse) - expected).norm() <= 1e-7 * expected.norm());
  }
}

TEST_CASE("every NSGS ordering converges to the same answer", "[solvers]") {
  auto [problem, expected] = known_problem(3, 3);
  for (const char* ordering : {"natural", "reverse", "random"}) {
    CAPTURE(ordering);
    ScopedOption option("-cs_nsgs_ordering", ordering);
    ScopedOption seed("-cs_nsgs_seed", "42");
    ScopedOption omega("-cs_nsgs_omega", "0.9");
    ContactSolver solver;
    solver.set_from_options();
    solver.set_tolerance(1e-11);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver.solve(problem, impulse);
    CHECK(summary.converged());
    CHECK((values_of(impulse) - expected).norm() <= 1e-8 * expected.norm());
  }
}

TEST_CASE("a spent iteration budget is a failure, not an answer", "[solvers]") {
  auto [problem, expected] = known_problem(2, 5);
  ContactSolver solver;
  solver.set_tolerance(1e-14);
  solver.set_max_iterations(2);
  OwnedVec impulse = create_impulse_vector(problem);
  const SolveSummary summary = solver.solve(problem, impulse);
  CHECK(summary.reason == ConvergedReason::diverged_max_it);
  CHECK_FALSE(summary.usable());
  CHECK(summary.iterations == 2);
  CHECK(summary.error > 1e-14);
  CHECK_THAT(summary.message, Catch::Contains("no convergence in 2 sweeps"));
}

TEST_CASE("a warm start from the solution converges after one sweep", "[solvers]") {
  auto [problem, expected] = known_problem(3, 9);
  ContactSolver solver;
  solver.set_tolerance(1e-10);
  solver.set_initial_guess_nonzero(true);
  OwnedVec impulse = testing::vector_from(expected, 3);
  const SolveSummary summary = solver.solve(problem, impulse);
  CHECK(summary.converged());
  CHECK(summary.iterations == 1);
}

TEST_CASE("the framework overrules a strategy that claims false success", "[solvers]") {
  auto [problem, expected] = known_problem(2, 1);
  ContactSolver solver;
  solver.set_strategy(std::make_unique<ClaimsSuccess>(1.0));
  const SolveSummary wrong = solver.solve(problem, create_impulse_vector(problem));
  CHECK(wrong.reason == ConvergedReason::diverged_false_success);
  CHECK_FALSE(wrong.usable());
  CHECK_THAT(wrong.message, Catch::Contains("reported convergence"));

  solver.set_strategy(std::make_unique<ClaimsSuccess>(std::numeric_limits<double>::quiet_NaN()));
  const SolveSummary nan = solver.solve(problem, create_impulse_vector(problem));
  CHECK(nan.reason == ConvergedReason::diverged_nan);
  CHECK_FALSE(nan.usable());
}

TEST_CASE("bad solver options are refused with the option, the value and the range",
          "[solvers][options]") {
  SECTION("negative tolerance") {
    ScopedOption option("-cs_tol", "-1");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-cs_tol") &&
                                                       Catch::Contains("-1") &&
                                                       Catch::Contains("> 0"));
  }
  SECTION("unknown type") {
    ScopedOption option("-cs_type", "foo");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-cs_type") &&
                                                       Catch::Contains("'foo'") &&
                                                       Catch::Contains("nsgs"));
  }
  SECTION("zero iterations") {
    ScopedOption option("-cs_max_it", "0");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-cs_max_it"));
  }
  SECTION("over-relaxation") {
    ScopedOption option("-cs_nsgs_omega", "1.5");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(),
                        Catch::Contains("-cs_nsgs_omega") && Catch::Contains("(0, 1]"));
  }
  SECTION("error check spacing") {
    ScopedOption option("-cs_nsgs_error_every", "0");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-cs_nsgs_error_every"));
  }
  SECTION("an options prefix applies to every name") {
    ScopedOption option("-fb_cs_tol", "0");
    ContactSolver solver;
    solver.set_options_prefix("fb_");
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-fb_cs_tol"));
  }
  SECTION("an options prefix applies to the strategy's options once (-fb_cs_nsgs_omega)") {
    ScopedOption option("-fb_cs_nsgs_omega", "7");
    ContactSolver solver;
    solver.set_options_prefix("fb_");
    REQUIRE_THROWS_WITH(solver.set_from_options(),
                        Catch::Contains("-fb_cs_nsgs_omega") && Catch::Contains("(0, 1]"));
  }
}

TEST_CASE("NSGS solves the fclib test problems", "[solvers][fclib]") {
  struct Case {
    const char* file;
    double tolerance;
  };
  for (const Case& test : {Case{"fclib/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", 1e-8},
                           Case{"fclib/fc2d_granularflowonwall_00667_00000.hdf5", 1e-10},
                           Case{"fclib/FC2D_SliderCrankLagrangian00000.hdf5", 1e-10},
                           Case{"fclib/Capsules-i125-1213.hdf5", 1e-8}}) {
    CAPTURE(test.file);
    const auto path = testing::shared_data_file(test.file);
    if (!path) continue;
    ContactProblem problem = read_fclib_problem(*path);
    ContactSolver solver;
    solver.set_tolerance(test.tolerance);
    solver.set_max_iterations(100000);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver.solve(problem, impulse);
    INFO(summary.brief_report() << " " << summary.message);
    CHECK(summary.converged());
    // The verdict is recomputed here from r alone.
    OwnedVec velocity = create_impulse_vector(problem);
    CHECK(common_error(problem, impulse, velocity).error <= test.tolerance);
  }
}

TEST_CASE("NSGS stalls on the fclib box stack and says so", "[solvers][fclib]") {
  // Siconos numerics 4.4 NSGS stalls on this problem too (error 7.03e-6 after 1e5 sweeps).
  const auto path = testing::shared_data_file("fclib/local_problem_test.hdf5");
  if (!path) return;
  ContactProblem problem = read_fclib_problem(*path);
  ContactSolver solver;
  solver.set_tolerance(1e-8);
  solver.set_max_iterations(3000);
  OwnedVec impulse = create_impulse_vector(problem);
  const SolveSummary summary = solver.solve(problem, impulse);
  CHECK(summary.reason == ConvergedReason::diverged_max_it);
  CHECK_FALSE(summary.usable());
  CHECK(summary.error > 1e-8);
  CHECK(summary.iterations == 3000);
}

TEST_CASE("a failed solve falls back to another strategy and reports both attempts",
          "[solvers][options]") {
  auto [problem, expected] = known_problem(3, 21);
  ScopedOption fallback("-cs_fallback", "nsn");
  ScopedOption budget("-cs_max_it", "2");
  ContactSolver solver;
  solver.set_from_options();
  solver.set_tolerance(1e-12);
  OwnedVec impulse = create_impulse_vector(problem);
  const SolveSummary summary = solver.solve(problem, impulse);
  CHECK(summary.converged());
  CHECK(summary.strategy == "nsgs->nsn");
  REQUIRE(summary.attempts.size() == 2);
  CHECK_THAT(summary.attempts[0], Catch::Contains("solver=nsgs reason=DIVERGED_MAX_IT"));
  CHECK_THAT(summary.attempts[1], Catch::Contains("solver=nsn reason=CONVERGED_ERROR_TOL"));
  CHECK_THAT(summary.message, Catch::Contains("then fallback nsn"));
  CHECK((values_of(impulse) - expected).norm() <= 1e-9 * expected.norm());
}

TEST_CASE("a fallback that also fails leaves the solve unusable", "[solvers][options]") {
  auto [problem, expected] = known_problem(2, 22);
  ScopedOption fallback("-cs_fallback", "eg");
  ScopedOption budget("-cs_max_it", "1");
  ContactSolver solver;
  solver.set_from_options();
  solver.set_tolerance(1e-14);
  const SolveSummary summary = solver.solve(problem, create_impulse_vector(problem));
  CHECK_FALSE(summary.usable());
  CHECK(summary.attempts.size() == 2);
  CHECK(summary.strategy == "nsgs->eg");
}

TEST_CASE("the fallback must be another known strategy", "[solvers][options]") {
  {
    ScopedOption same("-cs_fallback", "nsgs");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(),
                        Catch::Contains("-cs_fallback") && Catch::Contains("itself"));
  }
  {
    ScopedOption unknown("-cs_fallback", "foo");
    ContactSolver solver;
    REQUIRE_THROWS_WITH(solver.set_from_options(), Catch::Contains("-cs_fallback") &&
                                                       Catch::Contains("unknown strategy 'foo'"));
  }
}
