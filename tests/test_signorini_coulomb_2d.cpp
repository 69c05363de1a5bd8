// Signorini–Coulomb in 2D: the one-contact solve on each branch and on degenerate blocks, the
// natural map, the Alart–Curnier Jacobians and the exact LCP form (laws/signorini_coulomb_2d).

#include "laws/coulomb_cone.hpp"
#include "laws/signorini_coulomb_2d.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace delassus;
using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

using RowMajor2d = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

struct Solved {
  Vector2d impulse;
  LocalSolveResult result;
};

Solved solve(const Matrix2d& w, const Vector2d& q, double mu,
             const Vector2d& start = Vector2d::Zero()) {
  static const SignoriniCoulomb2D law;
  const RowMajor2d block = w;
  Solved solved{start, {}};
  solved.result = law.solve_local(block.data(), q.data(), mu, solved.impulse.data());
  return solved;
}

// The common error of one contact: ‖F‖ / max(‖q‖, ‖r‖, ‖u‖).
double error_of(const Matrix2d& w, const Vector2d& q, const Vector2d& r, double mu) {
  const Vector2d u = w * r + q;
  const Vector2d residual = coulomb_cone::natural_map<2>(r, u, mu);
  const double scale = std::max({q.norm(), r.norm(), u.norm()});
  return scale > 0.0 ? residual.norm() / scale : residual.norm();
}

double relative_difference(const Vector2d& a, const Vector2d& b) {
  return (a - b).norm() / std::max(b.norm(), std::numeric_limits<double>::min());
}

struct RandomCase {
  Matrix2d w;
  Vector2d q;
  double mu;
};

// Random SPD (60 %), non-symmetric with a positive definite symmetric part (20 %) and
// ill-conditioned SPD, condition number up to 1e12 (20 %) blocks; μ ∈ [0, 2], 5 % exactly 0.
RandomCase random_case(std::mt19937_64& generator, int trial) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  Matrix2d a;
  for (int k = 0; k < 4; ++k) a.data()[k] = uniform(generator);
  RandomCase c;
  c.w = a * a.transpose() + 0.05 * Matrix2d::Identity();
  const int kind = trial % 5;
  if (kind == 3) {
    Matrix2d b;
    for (int k = 0; k < 4; ++k) b.data()[k] = uniform(generator);
    c.w += 0.5 * (b - b.transpose());
  } else if (kind == 4) {
    const Eigen::JacobiSVD<Matrix2d> svd(a, Eigen::ComputeFullU);
    const Vector2d sigma(1.0, std::pow(10.0, -12.0 * std::abs(uniform(generator))));
    c.w = svd.matrixU() * sigma.asDiagonal() * svd.matrixU().transpose();
  }
  c.q = Vector2d(uniform(generator), uniform(generator));
  c.mu = trial % 20 == 0 ? 0.0 : friction(generator);
  return c;
}

// φ(r, u) of the law, for finite differences.
Vector2d alart_curnier_residual(const Vector2d& r, const Vector2d& u, double mu,
                                const Vector2d& rho) {
  static const SignoriniCoulomb2D law;
  Vector2d phi;
  RowMajor2d a, b;
  law.alart_curnier(r.data(), u.data(), mu, rho.data(), phi.data(), a.data(), b.data());
  return phi;
}

// The local LCP of one contact: M = C W P + D, q_lcp = C q.
struct LocalLcp {
  Eigen::Matrix3d matrix;
  Vector3d vector;
};

LocalLcp local_lcp(const LcpForm& form, const Matrix2d& w, const Vector2d& q) {
  return {form.slack_from_velocity * w * form.impulse_from_unknowns + form.slack_from_unknowns,
          form.slack_from_velocity * q};
}

}  // namespace

TEST_CASE("signorini coulomb 2d: name, dimension, friction coefficient check", "[laws]") {
  const SignoriniCoulomb2D law;
  CHECK(law.dimension() == 2);
  CHECK(law.name() == "signorini_coulomb_2d");
  CHECK_NOTHROW(law.check_friction_coefficient(0.0));
  CHECK_THROWS_AS(law.check_friction_coefficient(-0.1), std::invalid_argument);
  CHECK_THROWS_AS(law.check_friction_coefficient(std::nan("")), std::invalid_argument);
}

TEST_CASE("signorini coulomb 2d: local solve, separation", "[laws]") {
  Matrix2d w;
  w << 2.0, 0.5, -0.3, 1.0;
  for (const Vector2d& q : {Vector2d(0.5, -0.3), Vector2d(0.0, 2.0)}) {
    const Solved s = solve(w, q, 0.5, Vector2d(1.0, 1.0));  // the start value is overwritten
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::separated);
    CHECK(s.result.iterations == 0);
    CHECK(s.impulse == Vector2d::Zero());
    CHECK(error_of(w, q, s.impulse, 0.5) == 0.0);
  }
}

TEST_CASE("signorini coulomb 2d: local solve, stick", "[laws]") {
  Matrix2d w;  // non-symmetric, non-diagonal
  w << 2.0, 0.5, -0.3, 1.0;
  const double mu = 0.5;
  const Vector2d expected(1.5, 0.25);  // |r_t| = 0.25 < μ r_n = 0.75
  const Vector2d q = -w * expected;
  const Solved s = solve(w, q, mu);
  CHECK(s.result.converged);
  CHECK(s.result.status == ContactStatus::sticking);
  CHECK(relative_difference(s.impulse, expected) <= 1e-14);
  CHECK(error_of(w, q, s.impulse, mu) <= 1e-14);
  CHECK((w * s.impulse + q).norm() <= 1e-14 * q.norm());
}

TEST_CASE("signorini coulomb 2d: local solve, slide with u_t > 0 and u_t < 0", "[laws]") {
  const double mu = 0.4;
  Matrix2d w;
  w << 2.0, 0.5, -0.2, 1.0;  // non-symmetric
  SECTION("u_t > 0: r_t = −μ r_n, r_n = −q_n / (W_nn − μ W_nt)") {
    const Vector2d q(-1.2, 0.9);
    const double normal = 1.2 / (2.0 - mu * 0.5);
    const Vector2d expected(normal, -mu * normal);
    const Solved s = solve(w, q, mu);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(relative_difference(s.impulse, expected) <= 1e-14);
    const Vector2d u = w * s.impulse + q;
    CHECK(std::abs(u(0)) <= 1e-14);
    CHECK(u(1) == Approx(0.9 - (0.2 + mu) * normal).epsilon(1e-14));  // u_t > 0
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-14);
  }
  SECTION("u_t < 0: r_t = +μ r_n, r_n = −q_n / (W_nn + μ W_nt)") {
    const Vector2d q(-1.2, -0.9);
    const double normal = 1.2 / (2.0 + mu * 0.5);
    const Vector2d expected(normal, mu * normal);
    const Solved s = solve(w, q, mu);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(relative_difference(s.impulse, expected) <= 1e-14);
    const Vector2d u = w * s.impulse + q;
    CHECK(std::abs(u(0)) <= 1e-14);
    CHECK(u(1) == Approx(-0.9 - (0.2 - mu) * normal).epsilon(1e-14));  // u_t < 0
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-14);
  }
  SECTION("frictionless: r = (−q_n / W_nn, 0)") {
    const Vector2d q(-1.2, 0.3);
    const Solved s = solve(w, q, 0.0);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(relative_difference(s.impulse, Vector2d(0.6, 0.0)) <= 1e-15);
    CHECK(s.impulse(1) == 0.0);
  }
}

TEST_CASE("signorini coulomb 2d: local solve on degenerate blocks", "[laws]") {
  SECTION("singular block: stick on a segment of solutions") {
    Matrix2d w;
    w << 1.0, 1.0, 1.0, 1.0;  // W r = −q ⇔ r_n + r_t = 1: solutions from (2/3, 1/3) to (2, −1)
    const Vector2d q(-1.0, -1.0);
    const Solved s = solve(w, q, 0.5);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sticking);
    CHECK((w * s.impulse + q).norm() <= 1e-15);
    CHECK(s.impulse(0) >= 2.0 / 3.0 - 1e-15);
    CHECK(s.impulse(0) <= 2.0 + 1e-15);
    CHECK(error_of(w, q, s.impulse, 0.5) <= 1e-15);
  }
  SECTION("nearly singular block") {
    Matrix2d w;
    w << 1.0, 1.0, 1.0, 1.0 + 1e-14;  // the stick solution is exactly r = (1, 0)
    const Vector2d q(-1.0, -1.0);
    const Solved s = solve(w, q, 0.5);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sticking);
    CHECK(error_of(w, q, s.impulse, 0.5) <= 1e-12);
  }
  SECTION("W_nn − μ W_nt < 0: no slide with u_t > 0; the slide with u_t < 0 is found") {
    Matrix2d w;
    w << 1.0, 2.0, 0.0, 1.0;
    const Solved s = solve(w, Vector2d(-3.0, -2.0), 1.0);  // stick would need r = (−1, 2)
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(relative_difference(s.impulse, Vector2d(1.0, 1.0)) <= 1e-15);
  }
  SECTION("W_nn − μ W_nt = 0 exactly: no division by zero") {
    Matrix2d w;
    w << 1.0, 1.0, 0.0, 1.0;
    const Solved s = solve(w, Vector2d(-2.0, -5.0), 1.0);
    REQUIRE(s.impulse.allFinite());
    CHECK(s.result.converged);  // slide with u_t < 0: r_n = 2/(1 + 1) = 1, u_t = 1 − 5 < 0
    CHECK(relative_difference(s.impulse, Vector2d(1.0, 1.0)) <= 1e-15);
  }
  SECTION("no solution: converged = false and the best candidate, never NaN") {
    // W = 0: u = q whatever r, and q_n < 0.
    const Solved zero = solve(Matrix2d::Zero(), Vector2d(-1.0, 0.5), 0.3);
    CHECK_FALSE(zero.result.converged);
    CHECK(zero.impulse.allFinite());
    // W_nn < 0: u_n = −r_n − 1 < 0 for every r_n ≥ 0.
    Matrix2d negative;
    negative << -1.0, 0.0, 0.0, 1.0;
    const Solved pulled = solve(negative, Vector2d(-1.0, 0.0), 0.3);
    CHECK_FALSE(pulled.result.converged);
    CHECK(pulled.impulse.allFinite());
    // Rank 1 W = v vᵀ, v = (1, 1), q = (−1, 0): u = q + (r_n + r_t)(1, 1); u_n = 0 forces
    // u = (0, 1), so r_t = −μ r_n and r_n(1 − μ) = 1, impossible with r_n ≥ 0 for μ = 2; stick
    // needs q ∈ range(W), which fails.
    Matrix2d rank_one;
    rank_one << 1.0, 1.0, 1.0, 1.0;
    const Solved none = solve(rank_one, Vector2d(-1.0, 0.0), 2.0);
    CHECK_FALSE(none.result.converged);
    CHECK(none.impulse.allFinite());
    // ... and with μ = 0.5 that slide exists: r = (2, −1).
    const Solved some = solve(rank_one, Vector2d(-1.0, 0.0), 0.5);
    CHECK(some.result.converged);
    CHECK(relative_difference(some.impulse, Vector2d(2.0, -1.0)) <= 1e-14);
  }
  SECTION("non-finite data: converged = false, r = 0") {
    const Solved s = solve(Matrix2d::Identity(), Vector2d(std::nan(""), -1.0), 0.3);
    CHECK_FALSE(s.result.converged);
    CHECK(s.impulse == Vector2d::Zero());
  }
}

TEST_CASE("signorini coulomb 2d: natural map zero at exact solutions, positive away", "[laws]") {
  const SignoriniCoulomb2D law;
  const double mu = 0.5;
  const auto residual = [&](const Vector2d& r, const Vector2d& u) {
    Vector2d f;
    law.natural_map_residual(r.data(), u.data(), mu, f.data());
    return f;
  };
  const Vector2d solutions[3][2] = {{Vector2d(0.0, 0.0), Vector2d(0.75, -3.0)},  // separated
                                    {Vector2d(2.0, 0.5), Vector2d(0.0, 0.0)},    // stick
                                    {Vector2d(2.0, -1.0), Vector2d(0.0, 3.0)}};  // slide
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const auto& solution : solutions) {
    const Vector2d& r = solution[0];
    const Vector2d& u = solution[1];
    CHECK(residual(r, u).norm() <= 1e-14 * std::max(r.norm(), u.norm()));
    CHECK(residual(r, u) == coulomb_cone::natural_map<2>(r, u, mu));
    for (int k = 0; k < 50; ++k) {
      const Vector2d dr(uniform(generator), uniform(generator));
      const Vector2d du(uniform(generator), uniform(generator));
      // A perturbation that keeps a solution exists (e.g. along the stick cone's interior), so
      // test the directions that leave it: u and r both moved.
      CHECK(residual(r + 1e-6 * dr, u + 1e-6 * du).norm() > 0.0);
    }
    CHECK(residual(r, u - Vector2d(1.0, 0.0)).norm() > 0.1);  // u_n < 0
  }
  CHECK(residual(Vector2d(2.0, 1.0), Vector2d(0.0, 3.0)).norm() > 1.0);  // friction along u_t
}

TEST_CASE("signorini coulomb 2d: 10000 random one-contact problems", "[laws]") {
  std::mt19937_64 generator(2024);
  int status_count[3] = {0, 0, 0};
  double worst = 0.0;
  for (int trial = 0; trial < 10000; ++trial) {
    const RandomCase c = random_case(generator, trial);
    const Solved s = solve(c.w, c.q, c.mu);
    INFO("trial " << trial << " mu " << c.mu << " W " << c.w << " q " << c.q.transpose());
    REQUIRE(s.result.converged);
    REQUIRE(s.impulse.allFinite());
    const double error = error_of(c.w, c.q, s.impulse, c.mu);
    REQUIRE(error <= 1e-10);
    worst = std::max(worst, error);
    ++status_count[static_cast<int>(s.result.status)];
  }
  INFO("worst error " << worst);
  CHECK(worst <= 1e-13);
  CHECK(status_count[0] > 3000);  // separated
  CHECK(status_count[1] > 1000);  // sticking
  CHECK(status_count[2] > 1000);  // sliding
}

TEST_CASE("signorini coulomb 2d: random problems with a known solution on singular blocks",
          "[laws]") {
  std::mt19937_64 generator(99);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const Vector2d v(uniform(generator), uniform(generator));
    Matrix2d w = v * v.transpose();  // rank 1
    if (trial % 3 == 2) w += 1e-13 * Matrix2d::Identity();
    const double mu = friction(generator);
    // A solution of the chosen branch, then q = u* − W r*.
    Vector2d r = Vector2d::Zero(), u = Vector2d::Zero();
    const double sign = uniform(generator) > 0 ? 1.0 : -1.0;
    switch (trial % 3) {
      case 0:
        u = Vector2d(std::abs(uniform(generator)), uniform(generator));
        break;
      case 1:
        r(0) = 1.0 + uniform(generator);
        r(1) = 0.99 * mu * r(0) * uniform(generator);
        break;
      default:
        r = Vector2d(1.0 + uniform(generator), 0.0);
        r(1) = -sign * mu * r(0);
        u(1) = sign * (0.1 + std::abs(uniform(generator)));
    }
    const Vector2d q = u - w * r;
    const Solved s = solve(w, q, mu);
    INFO("trial " << trial << " mu " << mu << " W " << w << " q " << q.transpose());
    REQUIRE(s.result.converged);
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-10);
  }
}

TEST_CASE("signorini coulomb 2d: reported convergence is honest on arbitrary blocks", "[laws]") {
  // Indefinite, singular and zero blocks: a solution may not exist. Whatever comes back is
  // finite, and converged is true exactly when the error is small.
  std::mt19937_64 generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  int converged = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    Matrix2d w;
    for (int k = 0; k < 4; ++k) w.data()[k] = trial % 7 == 0 ? 0.0 : uniform(generator);
    if (trial % 5 == 0) w.row(1) = 0.7 * w.row(0);  // rank ≤ 1
    const Vector2d q(uniform(generator), uniform(generator));
    const double mu = friction(generator);
    const Solved s = solve(w, q, mu);
    REQUIRE(s.impulse.allFinite());
    const double error = coulomb_cone::relative_error<2>(w, q, s.impulse, mu);
    if (s.result.converged) {
      ++converged;
      CHECK(error <= 1e-12 * (1.0 + mu));
    } else {
      CHECK(error > 1e-12 * (1.0 + mu));
    }
  }
  CHECK(converged > 2500);
}

TEST_CASE("signorini coulomb 2d: Alart-Curnier residual vanishes at solutions", "[laws]") {
  std::mt19937_64 generator(17);
  std::uniform_real_distribution<double> weight(0.1, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomCase c = random_case(generator, trial);
    const Solved s = solve(c.w, c.q, c.mu);
    REQUIRE(s.result.converged);
    const Vector2d u = c.w * s.impulse + c.q;
    const Vector2d rho(weight(generator), weight(generator));
    const Vector2d phi = alart_curnier_residual(s.impulse, u, c.mu, rho);
    const double scale = std::max({c.q.norm(), s.impulse.norm(), u.norm()});
    CHECK(phi.norm() <= 1e-12 * (1.0 + rho.maxCoeff()) * scale);
  }
}

TEST_CASE("signorini coulomb 2d: Alart-Curnier Jacobians match finite differences", "[laws]") {
  const SignoriniCoulomb2D law;
  std::mt19937_64 generator(23);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), weight(0.2, 2.0), friction(0.1, 2.0);
  int branches[2][2] = {{0, 0}, {0, 0}};  // [pressed][outside the interval]
  int tested = 0;
  while (tested < 2000) {
    const Vector2d r(uniform(generator), uniform(generator));
    const Vector2d u(uniform(generator), uniform(generator));
    const Vector2d rho(weight(generator), weight(generator));
    const double mu = friction(generator);
    // Away from the kinks: r_n − ρ_n u_n = 0 and |r_t − ρ_t u_t| = μ max(0, r_n − ρ_n u_n).
    const double normal_trial = r(0) - rho(0) * u(0);
    const double tangential_trial = r(1) - rho(1) * u(1);
    const double radius = mu * std::max(normal_trial, 0.0);
    if (std::abs(normal_trial) < 1e-3 || std::abs(std::abs(tangential_trial) - radius) < 1e-3)
      continue;
    ++tested;
    ++branches[normal_trial > 0][std::abs(tangential_trial) > radius];
    Vector2d phi;
    RowMajor2d a, b;
    law.alart_curnier(r.data(), u.data(), mu, rho.data(), phi.data(), a.data(), b.data());
    CHECK((phi - alart_curnier_residual(r, u, mu, rho)).norm() == 0.0);
    const double h = 1e-7;
    for (int j = 0; j < 2; ++j) {
      const Vector2d step = h * Vector2d::Unit(j);
      const Vector2d da = (alart_curnier_residual(r + step, u, mu, rho) -
                           alart_curnier_residual(r - step, u, mu, rho)) /
                          (2 * h);
      const Vector2d db = (alart_curnier_residual(r, u + step, mu, rho) -
                           alart_curnier_residual(r, u - step, mu, rho)) /
                          (2 * h);
      CHECK((da - a.col(j)).norm() <= 1e-7);
      CHECK((db - b.col(j)).norm() <= 1e-7);
    }
  }
  CHECK(branches[0][0] == 0);  // not pressed: the interval is {0}
  CHECK(branches[0][1] > 100);
  CHECK(branches[1][0] > 100);
  CHECK(branches[1][1] > 100);
}

TEST_CASE("signorini coulomb 2d: the LCP form's matrices", "[laws]") {
  const SignoriniCoulomb2D law;
  const auto form = law.lcp_form(0.3);
  REQUIRE(form);
  CHECK(form->unknowns() == 3);
  Eigen::MatrixXd p(2, 3), c(3, 2), d(3, 3);
  p << 1, 0, 0, -0.3, 1, 0;
  c << 1, 0, 0, 1, 0, 0;
  d << 0, 0, 0, 0, 0, 1, 0.6, -1, 0;
  CHECK(form->impulse_from_unknowns == p);
  CHECK(form->slack_from_velocity == c);
  CHECK(form->slack_from_unknowns == d);
}

TEST_CASE("signorini coulomb 2d: the LCP form is equivalent to the law", "[laws]") {
  const SignoriniCoulomb2D law;
  std::mt19937_64 generator(31);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);

  SECTION("law solutions are LCP solutions: z = (r_n, μ r_n + r_t, max(−u_t, 0))") {
    for (int trial = 0; trial < 3000; ++trial) {
      const RandomCase c = random_case(generator, trial);
      const Solved s = solve(c.w, c.q, c.mu);
      REQUIRE(s.result.converged);
      const auto form = law.lcp_form(c.mu);
      REQUIRE(form);
      const Vector2d r = s.impulse, u = c.w * r + c.q;
      const Vector3d z(r(0), c.mu * r(0) + r(1), std::max(-u(1), 0.0));
      const Vector3d w = form->slack_from_velocity * u + form->slack_from_unknowns * z;
      const double scale = std::max({c.q.norm(), r.norm(), u.norm()});
      CHECK(((form->impulse_from_unknowns * z) - r).norm() <= 1e-15 * scale);
      CHECK(z.minCoeff() >= -1e-12 * scale);
      CHECK(w.minCoeff() >= -1e-12 * scale);
      CHECK(std::abs(z.dot(w)) <= 1e-12 * scale * scale);
    }
  }

  SECTION("complementary LCP points are law solutions: r = P z, u from w") {
    int kinds[4] = {0, 0, 0, 0};
    for (int trial = 0; trial < 3000; ++trial) {
      const double mu = friction(generator);
      const auto form = law.lcp_form(mu);
      REQUIRE(form);
      // Pick z ≥ 0, then the slack w = C u + D z ≥ 0 with z ⊥ w by choosing u: w₁ = u_n,
      // w₂ = u_t + z₃, w₃ = 2μ z₁ − z₂ is fixed by z, so z₂ ≤ 2μ z₁, and z₃ > 0 needs w₃ = 0.
      Vector3d z = Vector3d::Zero();
      Vector2d u = Vector2d::Zero();
      const int kind = trial % 4;
      ++kinds[kind];
      const double a = 0.1 + std::abs(uniform(generator)), b = 0.1 + std::abs(uniform(generator));
      switch (kind) {
        case 0:  // z = 0: w = (u_n, u_t, 0) ≥ 0; λ may be any value ≥ 0 with u_t ≥ −λ
          z(2) = trial % 8 == 0 ? b : 0.0;
          u = Vector2d(a, z(2) > 0 ? -0.5 * b : b);
          break;
        case 1:  // z₁, z₂ > 0 with 0 < z₂ < 2μ z₁, w = (0, 0, ·): stick
          z(0) = a;
          z(1) = 2.0 * mu * a * std::abs(uniform(generator));
          break;
        case 2:  // z₂ = 0 (r_t = −μ r_n), w₂ = u_t > 0: slide +
          z(0) = a;
          u(1) = b;
          break;
        default:  // z₃ > 0, w₃ = 0 (r_t = +μ r_n), w₂ = 0 ⇒ u_t = −z₃: slide −
          z = Vector3d(a, 2.0 * mu * a, b);
          u(1) = -b;
      }
      const Vector3d w = form->slack_from_velocity * u + form->slack_from_unknowns * z;
      REQUIRE(z.minCoeff() >= 0.0);
      REQUIRE(w.minCoeff() >= -1e-15);
      REQUIRE(std::abs(z.dot(w)) <= 1e-15);
      const Vector2d r = form->impulse_from_unknowns * z;
      CHECK(coulomb_cone::natural_map<2>(r, u, mu).norm() <= 1e-14 * (1.0 + r.norm()));
    }
    for (const int count : kinds) CHECK(count > 0);
  }

  SECTION("enumerating the 8 complementary bases of the local LCP gives law solutions") {
    int solved_by_enumeration = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      // Not the ill-conditioned kind: enumeration's own solves would be the weak point.
      const RandomCase c = random_case(generator, trial % 5 == 4 ? trial - 1 : trial);
      const auto form = law.lcp_form(c.mu);
      REQUIRE(form);
      const LocalLcp lcp = local_lcp(*form, c.w, c.q);
      const double scale = std::max(1.0, lcp.vector.norm());
      int feasible = 0;
      for (int basis = 0; basis < 8; ++basis) {
        // basis bit k set: z_k free and w_k = 0; unset: z_k = 0.
        int index[3], size = 0;
        for (int k = 0; k < 3; ++k)
          if (basis & (1 << k)) index[size++] = k;
        Vector3d z = Vector3d::Zero();
        if (size > 0) {
          Eigen::MatrixXd block(size, size);
          Eigen::VectorXd rhs(size);
          for (int i = 0; i < size; ++i) {
            rhs(i) = -lcp.vector(index[i]);
            for (int j = 0; j < size; ++j) block(i, j) = lcp.matrix(index[i], index[j]);
          }
          const Eigen::FullPivLU<Eigen::MatrixXd> lu(block);
          if (!lu.isInvertible()) continue;
          const Eigen::VectorXd solution = lu.solve(rhs);
          for (int i = 0; i < size; ++i) z(index[i]) = solution(i);
        }
        const Vector3d w = lcp.matrix * z + lcp.vector;
        if (z.minCoeff() < -1e-12 * scale || w.minCoeff() < -1e-12 * scale) continue;
        ++feasible;
        const Vector2d r = form->impulse_from_unknowns * z;
        CHECK(error_of(c.w, c.q, r, c.mu) <= 1e-10);
      }
      CHECK(feasible >= 1);
      solved_by_enumeration += feasible >= 1;
    }
    CHECK(solved_by_enumeration == 2000);
  }
}
