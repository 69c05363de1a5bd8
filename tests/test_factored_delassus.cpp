// W's factors H and M⁻¹ (solvers/factored_delassus.hpp): the matrix-free W multiplies as the
// assembled one does, NSGS's velocity form sweeps as its explicit form does (same order, same
// one-contact problems: equal iterates to rounding), and a run on a matrix-free W follows the
// assembled run. Reference: the explicit W of assembly/delassus_assembly.cpp, itself checked
// against dense H M⁻¹ Hᵀ in test_dynamics.cpp.

#include "assembly/moreau_jean.hpp"
#include "deposited_packing.hpp"
#include "problem_builders.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/factored_delassus.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace delassus;
using delassus::testing::dense;
using delassus::testing::ScopedOption;
using delassus::testing::values_of;
using delassus::testing::vector_from;

namespace {

// A deposited packing of 100 discs in a box, one stepper per call.
MoreauJeanStepper packing_stepper(bool matrix_free) {
  DiscPackingParameters parameters;
  parameters.discs = 100;
  parameters.box_width = 8.0;
  return delassus::testing::deposited_packing_stepper(parameters, matrix_free);
}

ContactSolver nsgs(const char* storage, double tolerance, int sweeps) {
  const ScopedOption option("-cs_nsgs_storage", storage);
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(sweeps);
  solver.set_from_options();
  return solver;
}

}  // namespace

TEST_CASE("the factors of a packing's W multiply, and give the diagonal, as W does",
          "[factored_delassus]") {
  MoreauJeanStepper stepper = packing_stepper(false);
  ContactSolver solver = nsgs("explicit", 1e-6, 200000);
  stepper.step(solver);
  const ContactProblem& problem = *stepper.last_problem();
  REQUIRE(problem.factors() != nullptr);
  REQUIRE_FALSE(problem.matrix_free());
  const FactoredDelassus& factors = *problem.factors();
  CHECK(factors.contacts() == problem.contacts());
  CHECK(factors.bodies() == 100);
  const Eigen::MatrixXd delassus = dense(problem.delassus());
  const OwnedMat shell = create_matrix_free_delassus(
      std::make_shared<FactoredDelassus>(factors));  // a copy: the shell owns its factors
  CHECK(is_matrix_free(shell));

  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd r(problem.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) r[i] = uniform(generator);
  const OwnedVec impulse = vector_from(r, 2);
  const OwnedVec product = vector_from(Eigen::VectorXd::Zero(r.size()), 2);
  DELASSUS_PETSC(MatMult(shell, impulse, product));
  const Eigen::VectorXd expected = delassus * r;
  CHECK((values_of(product) - expected).norm() <= 1e-13 * expected.norm());

  const OwnedVec diagonal = vector_from(Eigen::VectorXd::Zero(r.size()), 2);
  DELASSUS_PETSC(MatGetDiagonal(shell, diagonal));
  CHECK((values_of(diagonal) - delassus.diagonal()).norm() <= 1e-14 * delassus.diagonal().norm());
  for (PetscInt alpha = 0; alpha < factors.contacts(); ++alpha) {
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> block;
    factors.diagonal_block(alpha, block.data());
    CHECK((block - delassus.block<2, 2>(2 * alpha, 2 * alpha)).norm() <=
          1e-14 * delassus.block<2, 2>(2 * alpha, 2 * alpha).norm());
  }
  // The factors are smaller than W once discs have more than a couple of contacts.
  std::printf("packing: %lld contacts, W %lld non-zeros, factors %lld values\n",
              static_cast<long long>(problem.contacts()),
              static_cast<long long>(problem.stored_nonzeros()),
              static_cast<long long>(factors.stored_values()));
  CHECK(factors.stored_values() < problem.stored_nonzeros());
}

TEST_CASE("NSGS in the velocity form makes the explicit form's iterates, to rounding",
          "[factored_delassus][nsgs]") {
  MoreauJeanStepper stepper = packing_stepper(false);
  ContactSolver first = nsgs("explicit", 1e-6, 200000);
  stepper.step(first);
  const ContactProblem& problem = *stepper.last_problem();
  for (const int sweeps : {1, 7, 50}) {
    CAPTURE(sweeps);
    ContactSolver explicit_form = nsgs("explicit", 1e-14, sweeps);
    ContactSolver velocity_form = nsgs("velocity", 1e-14, sweeps);
    const OwnedVec a = create_impulse_vector(problem), b = create_impulse_vector(problem);
    const SolveSummary sa = explicit_form.solve(problem, a);
    const SolveSummary sb = velocity_form.solve(problem, b);
    CHECK(sa.iterations == sweeps);
    CHECK(sb.iterations == sweeps);
    const Eigen::VectorXd ra = values_of(a), rb = values_of(b);
    REQUIRE(ra.norm() > 0.0);
    CHECK((ra - rb).norm() <= 1e-11 * ra.norm());
  }
  // Converged: both to the same tolerance, the iterates still together.
  ContactSolver explicit_form = nsgs("explicit", 1e-8, 200000);
  ContactSolver velocity_form = nsgs("velocity", 1e-8, 200000);
  const OwnedVec a = create_impulse_vector(problem), b = create_impulse_vector(problem);
  const SolveSummary sa = explicit_form.solve(problem, a);
  const SolveSummary sb = velocity_form.solve(problem, b);
  INFO(sa.iterations << " and " << sb.iterations << " sweeps");
  CHECK(sa.converged());
  CHECK(sb.converged());
  CHECK(sb.error <= 1e-8);
}

TEST_CASE(
    "a run on a matrix-free W follows the assembled run; strategies that need entries "
    "are refused",
    "[factored_delassus][dynamics]") {
  MoreauJeanStepper assembled = packing_stepper(false);
  MoreauJeanStepper matrix_free = packing_stepper(true);
  ContactSolver a = nsgs("velocity", 1e-8, 200000);
  ContactSolver b = nsgs("velocity", 1e-8, 200000);
  for (int step = 0; step < 3; ++step) {
    const StepRecord ra = assembled.step(a);
    const StepRecord rb = matrix_free.step(b);
    CHECK(ra.contacts == rb.contacts);
    CHECK(rb.error <= 1e-8);
  }
  REQUIRE(matrix_free.last_problem()->matrix_free());
  double largest = 0.0;
  for (int k = 0; k < 100; ++k)
    largest = std::max(largest,
                       (assembled.state().positions[k] - matrix_free.state().positions[k]).norm());
  // Positions of discs of radius ~1e-3 m after 3 steps; the runs differ in the error check's
  // rounding only.
  CHECK(largest <= 1e-12);

  ContactSolver explicit_form = nsgs("explicit", 1e-8, 200000);
  CHECK_THROWS_WITH(matrix_free.step(explicit_form),
                    Catch::Contains("option -cs_type: strategy nsgs reads W's entries") &&
                        Catch::Contains("-cs_nsgs_storage velocity"));

  // A problem without factors (as read from an fclib file) cannot be swept in the velocity form.
  const auto known = delassus::testing::known_problem(2, 3);
  ContactSolver velocity_form = nsgs("velocity", 1e-8, 1000);
  const OwnedVec r = create_impulse_vector(known.problem);
  CHECK_THROWS_WITH(velocity_form.solve(known.problem, r),
                    Catch::Contains("option -cs_nsgs_storage: value 'velocity' needs W's factors"));
}
