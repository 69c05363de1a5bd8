// The cohesive contact law (laws/cohesive_contact_law.hpp, paper eq. 5): parameters, the exact
// local solve, Jacobians, the pull-off of a disc from a wall through ContactSolver, the paper's
// units identity for η (eq. 6), and every strategy on a small cohesive problem, including the
// LCP form with its impulse offset (Lemke, enumeration, SNES VI, Tao).

#include "laws/cohesive_contact_law.hpp"
#include "problem_builders.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/forms/contact_lcp.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

using namespace delassus;
using Eigen::Matrix2d;
using Eigen::Vector2d;
using RowMajor2d = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

namespace {

CohesiveContactParameters parameters(double force, double friction) {
  CohesiveContactParameters p;
  p.force = force;
  p.distance = 0.75e-6;
  p.friction = friction;
  return p;
}

Matrix2d random_delassus(std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix2d f;
  f << uniform(generator), uniform(generator), uniform(generator), uniform(generator);
  return f * f.transpose() + 0.05 * Matrix2d::Identity();
}

struct StrategyRun {
  SolveSummary summary;
  Eigen::VectorXd r;
};

StrategyRun solve_with(const std::string& type, const ContactProblem& problem,
                       double tolerance = 1e-10) {
  ContactSolver solver;
  solver.set_type(type);
  solver.set_from_options();  // -cs_tao_form below
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(1 << 17);  // enum: 2^15 patterns for 5 contacts
  OwnedVec impulse = create_impulse_vector(problem);
  SolveSummary summary = solver.solve(problem, impulse);
  return {std::move(summary), testing::values_of(impulse)};
}

}  // namespace

TEST_CASE("cohesive contact parameters are validated by name", "[cohesive]") {
  CohesiveContactParameters p = parameters(1e-2, 0.0);
  REQUIRE_NOTHROW(p.validate());
  p.force = -1.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("force = -1") && Catch::Contains(">= 0"));
  p = parameters(1e-2, 0.0);
  p.distance = std::nan("");
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("distance"));
  CHECK_THROWS_WITH(CohesiveContactLaw2D(parameters(1e-2, 0.0), 0.0),
                    Catch::Contains("time_step = 0"));
  const CohesiveContactLaw2D law(parameters(1e-2, 0.2), 1e-7);
  CHECK(law.name() == "cohesive_contact_2d");
  CHECK(law.impulse_shift() == Approx(1e-9).epsilon(1e-15));
  CHECK_NOTHROW(law.check_friction_coefficient(0.2));
  CHECK_THROWS_WITH(law.check_friction_coefficient(0.0), Catch::Contains("friction = 0.2"));
  CHECK(within_attraction(p = parameters(1e-2, 0.0), 0.5e-6));
  CHECK_FALSE(within_attraction(p, 1e-6));
  // The LCP form is Signorini–Coulomb's with the offset −γ h e_n.
  const auto form = law.lcp_form(0.2);
  REQUIRE(form);
  REQUIRE(form->impulse_offset.size() == 2);
  CHECK(form->impulse_offset(0) == -law.impulse_shift());
  CHECK(form->impulse_offset(1) == 0.0);
}

TEST_CASE("paper units: P = 10 MPa and eta = 1.33", "[cohesive]") {
  const double force = 1.0, length = 100e-6, depth = 1e-3;
  const double pressure = force / (length * depth);
  CHECK(pressure == Approx(10e6).epsilon(1e-12));
  const double eta = cohesion_number(1e-2, pressure, 0.75e-6, depth);
  CHECK(eta == Approx(4.0 / 3.0).epsilon(1e-12));
  CHECK(std::abs(eta - 1.33) < 0.005);
}

TEST_CASE("cohesive contact local solve is exact and tensile up to gamma h", "[cohesive]") {
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int tensile = 0, at_limit = 0, compressive = 0, sliding = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double mu = trial % 3 == 0 ? 0.0 : 0.5 * (1.0 + uniform(generator));
    const double shift = 0.5 * (1.0 + uniform(generator));  // γ h with h = 1
    const CohesiveContactLaw2D law(parameters(shift, mu), 1.0);
    const Matrix2d w = random_delassus(generator);
    const Vector2d q(2.0 * uniform(generator), 2.0 * uniform(generator));
    const RowMajor2d block = w;
    Vector2d r = Vector2d::Zero();
    const LocalSolveResult result = law.solve_local(block.data(), q.data(), mu, r.data());
    INFO("trial " << trial);
    REQUIRE(result.converged);
    const Vector2d u = w * r + q;
    Vector2d f;
    law.natural_map_residual(r.data(), u.data(), mu, f.data());
    const double scale = std::max({q.norm(), r.norm(), u.norm(), 1.0});
    CHECK(f.norm() <= 1e-12 * scale);
    const Vector2d away = r + Vector2d(-1e-3, 2e-3);
    law.natural_map_residual(away.data(), (w * away + q).eval().data(), mu, f.data());
    CHECK(f.norm() > 1e-7);
    CHECK(r(0) >= -shift * (1.0 + 1e-14));
    CHECK(std::abs(r(1)) <= mu * (r(0) + shift) * (1.0 + 1e-12) + 1e-15);
    if (r(0) == -shift)
      ++at_limit;  // separating: s = 0 exactly
    else if (r(0) < 0.0)
      ++tensile;
    else
      ++compressive;
    if (result.status == ContactStatus::sliding) ++sliding;
  }
  CHECK(tensile > 100);
  CHECK(at_limit > 100);
  CHECK(compressive > 100);
  CHECK(sliding > 100);
}

TEST_CASE("cohesive contact Jacobians match central differences", "[cohesive]") {
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double mu = trial % 3 == 0 ? 0.0 : 0.6;
    const CohesiveContactLaw2D law(parameters(0.4, mu), 1.0);
    const Vector2d r(uniform(generator), uniform(generator));
    const Vector2d u(uniform(generator), uniform(generator));
    const double rho[2] = {0.8, 1.2};
    for (const bool fb : {false, true}) {
      const auto phi = [&](const Vector2d& rr, const Vector2d& uu, RowMajor2d* a, RowMajor2d* b) {
        Vector2d value;
        RowMajor2d ja, jb;
        if (fb)
          law.fischer_burmeister(rr.data(), uu.data(), mu, value.data(), ja.data(), jb.data());
        else
          law.alart_curnier(rr.data(), uu.data(), mu, rho, value.data(), ja.data(), jb.data());
        if (a) *a = ja;
        if (b) *b = jb;
        return value;
      };
      RowMajor2d a, b;
      const Vector2d value = phi(r, u, &a, &b);
      const double step = 1e-7;
      bool smooth = true;
      Eigen::Matrix<double, 2, 4> central;
      for (int k = 0; k < 4; ++k) {
        Vector2d dr = Vector2d::Zero(), du = Vector2d::Zero();
        (k < 2 ? dr : du)(k % 2) = step;
        const Vector2d plus = phi(r + dr, u + du, nullptr, nullptr);
        const Vector2d minus = phi(r - dr, u - du, nullptr, nullptr);
        if (((plus - value) - (value - minus)).norm() > 1e-4 * step * (1.0 + value.norm()))
          smooth = false;
        central.col(k) = (plus - minus) / (2.0 * step);
      }
      if (!smooth) continue;
      ++checked;
      Eigen::Matrix<double, 2, 4> analytic;
      analytic << Matrix2d(a), Matrix2d(b);
      CHECK((central - analytic).norm() <= 1e-6 * (1.0 + analytic.norm()));
    }
  }
  CHECK(checked > 400);
}

TEST_CASE("a disc on a wall needs the pull-off force gamma to separate", "[cohesive]") {
  // One contact, impulse unknowns: u = v + (h F + r) / m, so W = 1/m and q = v + h F / m,
  // F > 0 pulling the disc away from the wall (along the normal). Units where impulses and
  // velocities are of comparable size: with the paper's disc (m ≈ 1e-12 kg, h = 1e-10 s) the
  // impulses (≈ 1e-12 N·s) are so small against the velocities (≈ 1 m/s) that the common error
  // accepts r = 0 at 1e-12 (see the report on units); here γ h = 1e-5 against q ≈ 1e-2.
  const double mass = 1e-3, h = 1e-3, gamma = 1e-2;
  const CohesiveContactParameters p = parameters(gamma, 0.3);
  for (const std::string type : {"nsgs", "nsn"}) {
    for (const double ratio : {0.0, 0.5, 0.99, 1.01, 2.0}) {
      const double force = ratio * gamma;
      Eigen::MatrixXd w = Eigen::MatrixXd::Identity(2, 2) / mass;
      Eigen::VectorXd q(2);
      q << h * force / mass, 0.0;
      ContactProblem problem = testing::dense_problem(2, w, q, {p.friction});
      problem.set_laws({std::make_shared<CohesiveContactLaw2D>(p, h)}, {0});
      const StrategyRun run = solve_with(type, problem, 1e-12);
      INFO(type << " F/gamma = " << ratio << ": " << run.summary.brief_report());
      REQUIRE(run.summary.converged());
      const double velocity = w(0, 0) * run.r(0) + q(0);
      const double impulse_scale = gamma * h;
      if (ratio < 1.0) {
        CHECK(std::abs(run.r(0) + force * h) <= 1e-10 * impulse_scale);
        CHECK(std::abs(velocity) <= 1e-10 * std::abs(q(0)) + 1e-300);
      } else {
        CHECK(std::abs(run.r(0) + gamma * h) <= 1e-10 * impulse_scale);
        CHECK(velocity == Approx(h * (force - gamma) / mass).epsilon(1e-9));
      }
      CHECK(std::abs(run.r(1)) <= 1e-10 * impulse_scale);
    }
  }
}

namespace {

// Five 2D contacts on a random coupled SPD W, all cohesive (γ h of order 1) but one plain
// Signorini–Coulomb, so compression, tension and separation occur together.
ContactProblem cohesive_problem(unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int contacts = 5, m = 2 * contacts;
  Eigen::MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  const Eigen::MatrixXd w = factor * factor.transpose() / m + 0.5 * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd q(m);
  for (int i = 0; i < m; ++i) q(i) = uniform(generator);
  const std::vector<double> friction = {0.3, 0.0, 0.2, 0.3, 0.3};
  ContactProblem problem = testing::dense_problem(2, w, q, friction);
  problem.set_laws({ContactProblem::signorini_coulomb(2),
                    std::make_shared<CohesiveContactLaw2D>(parameters(0.6, 0.0), 1.0),
                    std::make_shared<CohesiveContactLaw2D>(parameters(0.4, 0.2), 1.0),
                    std::make_shared<CohesiveContactLaw2D>(parameters(0.5, 0.3), 1.0)},
                   {0, 1, 2, 3, 3});
  return problem;
}

}  // namespace

TEST_CASE("the LCP form with an impulse offset reproduces the cohesive law", "[cohesive]") {
  const ContactProblem problem = cohesive_problem(3);
  const ContactLcp form = contact_problem_as_lcp(problem);
  REQUIRE(form.impulse_offset.size() == 5);
  CHECK(form.impulse_offset[0].size() == 0);  // Signorini–Coulomb: no offset
  REQUIRE(form.impulse_offset[1].size() == 2);
  CHECK(form.impulse_offset[1](0) == -0.6);
  // z = 0 maps to r = e, and back.
  OwnedVec z = create_lcp_vector(form.lcp);
  OwnedVec r = create_impulse_vector(problem);
  impulse_from_lcp_unknowns(form, z, r);
  const Eigen::VectorXd impulse = testing::values_of(r);
  CHECK(impulse(0) == 0.0);
  CHECK(impulse(2) == -0.6);
  CHECK(impulse(6) == -0.5);
  lcp_unknowns_from_impulse(form, r, z);
  CHECK(testing::values_of(z).norm() <= 1e-15);
}

TEST_CASE("every strategy solves a small cohesive contact problem and they agree", "[cohesive]") {
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    const ContactProblem problem = cohesive_problem(seed);
    REQUIRE_NOTHROW(problem.validate());
    const StrategyRun nsgs = solve_with("nsgs", problem);
    INFO("seed " << seed << " nsgs: " << nsgs.summary.brief_report());
    REQUIRE(nsgs.summary.converged());
    bool tensile = false;
    for (int alpha = 1; alpha < 5; ++alpha) tensile = tensile || nsgs.r(2 * alpha) < 0.0;
    CHECK(tensile);
    // Tao's default form is the (r_n, s) box of 2D Signorini–Coulomb, which has no offset: it
    // refuses and names the way out; with -cs_tao_form lcp it solves.
    {
      ContactSolver solver;
      solver.set_type("tao");
      OwnedVec impulse = create_impulse_vector(problem);
      CHECK_THROWS_WITH(solver.solve(problem, impulse),
                        Catch::Contains("cohesive_contact_2d") && Catch::Contains("lcp"));
    }
    const testing::ScopedOption tao_form("-cs_tao_form", "lcp");
    for (const std::string type : {"nsn", "prox", "lemke", "enum", "vi", "tao"}) {
      const StrategyRun run = solve_with(type, problem);
      INFO(type << ": " << run.summary.brief_report());
      CHECK(run.summary.converged());
      CHECK(run.summary.error <= 1e-10);
      CHECK((run.r - nsgs.r).norm() <= 1e-7 * std::max(1.0, nsgs.r.norm()));
    }
  }
}
