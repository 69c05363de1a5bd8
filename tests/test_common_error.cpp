// The common error of DESIGN.md against hand-computed values.

#include "problem_builders.hpp"
#include "solvers/common_error.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace delassus;
using delassus::testing::dense_problem;
using delassus::testing::vector_from;

TEST_CASE("common error by hand for one 2D contact", "[solvers][error]") {
  // W = I, q = (−1, 0.5), μ = 0.5, r = 0: u = q, û = u + μ|u_t| e_n = (−0.75, 0.5),
  // r − û = (0.75, −0.5) lies outside K = {|r_t| ≤ 0.5 r_n} and its polar cone, so
  // P_K = ((0.75 + 0.5·0.5)/(1 + 0.25)) (1, −0.5) = (0.8, −0.4); F = r − P_K = (−0.8, 0.4).
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd q(2);
  q << -1.0, 0.5;
  ContactProblem problem = dense_problem(2, w, q, {0.5});
  OwnedVec impulse = create_impulse_vector(problem), velocity = create_impulse_vector(problem);
  const ErrorBreakdown result = common_error(problem, impulse, velocity);
  const double expected_residual = std::hypot(0.8, 0.4);
  CHECK(result.residual_norm == Approx(expected_residual).epsilon(1e-14));
  CHECK(result.normaliser == Approx(q.norm()).epsilon(1e-14));  // ‖q‖ = ‖u‖ > ‖r‖ = 0
  CHECK(result.error == Approx(expected_residual / q.norm()).epsilon(1e-14));
  CHECK(result.finite);
}

TEST_CASE("common error is zero at an exact solution and positive away from it",
          "[solvers][error]") {
  // Two 3D contacts: one sticking at r = (1, 0.1, 0), one separated. W = 2 I.
  Eigen::MatrixXd w = 2.0 * Eigen::MatrixXd::Identity(6, 6);
  Eigen::VectorXd solution(6), free_velocity(6);
  solution << 1.0, 0.1, 0.0, 0.0, 0.0, 0.0;
  Eigen::VectorXd velocity_at_solution(6);
  velocity_at_solution << 0.0, 0.0, 0.0, 0.3, 0.1, -0.2;
  free_velocity = velocity_at_solution - w * solution;
  ContactProblem problem = dense_problem(3, w, free_velocity, {0.5, 0.5});
  OwnedVec velocity = create_impulse_vector(problem);
  OwnedVec exact = vector_from(solution, 3);
  CHECK(common_error(problem, exact, velocity).error == 0.0);

  Eigen::VectorXd perturbed = solution;
  perturbed[1] += 1e-6;
  OwnedVec away = vector_from(perturbed, 3);
  const double error = common_error(problem, away, velocity).error;
  CHECK(error > 1e-7);
  CHECK(error < 1e-5);
}

TEST_CASE("a non-finite iterate has an infinite error", "[solvers][error]") {
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd q(2), r(2);
  q << -1.0, 0.0;
  r << std::nan(""), 0.0;
  ContactProblem problem = dense_problem(2, w, q, {0.3});
  OwnedVec impulse = vector_from(r, 2), velocity = create_impulse_vector(problem);
  const ErrorBreakdown result = common_error(problem, impulse, velocity);
  CHECK_FALSE(result.finite);
  CHECK(std::isinf(result.error));
}
