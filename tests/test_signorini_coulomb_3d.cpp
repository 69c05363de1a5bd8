// Signorini–Coulomb in 3D: the one-contact solve on each branch (slide in many directions) and on
// degenerate blocks, the natural map and the Alart–Curnier Jacobians
// (laws/signorini_coulomb_3d).

#include "laws/coulomb_cone.hpp"
#include "laws/signorini_coulomb_3d.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using namespace delassus;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

using RowMajor3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

struct Solved {
  Vector3d impulse;
  LocalSolveResult result;
};

Solved solve(const Matrix3d& w, const Vector3d& q, double mu,
             const Vector3d& start = Vector3d::Zero()) {
  static const SignoriniCoulomb3D law;
  const RowMajor3d block = w;
  Solved solved{start, {}};
  solved.result = law.solve_local(block.data(), q.data(), mu, solved.impulse.data());
  return solved;
}

// The common error of one contact: ‖F‖ / max(‖q‖, ‖r‖, ‖u‖).
double error_of(const Matrix3d& w, const Vector3d& q, const Vector3d& r, double mu) {
  const Vector3d u = w * r + q;
  const Vector3d residual = coulomb_cone::natural_map<3>(r, u, mu);
  const double scale = std::max({q.norm(), r.norm(), u.norm()});
  return scale > 0.0 ? residual.norm() / scale : residual.norm();
}

double relative_difference(const Vector3d& a, const Vector3d& b) {
  return (a - b).norm() / std::max(b.norm(), std::numeric_limits<double>::min());
}

// Non-symmetric, non-diagonal; its symmetric part is positive definite.
Matrix3d coupled_block() {
  Matrix3d w;
  w << 2.0, 0.3, -0.2,  //
      0.1, 1.5, 0.25,   //
      -0.3, 0.2, 1.2;
  return w;
}

struct RandomCase {
  Matrix3d w;
  Vector3d q;
  double mu;
};

// Random SPD (60 %), non-symmetric with a positive definite symmetric part (20 %) and
// ill-conditioned SPD, condition number up to 1e12 (20 %) blocks; μ ∈ [0, 2], 5 % exactly 0.
RandomCase random_case(std::mt19937_64& generator, int trial) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  Matrix3d a;
  for (int k = 0; k < 9; ++k) a.data()[k] = uniform(generator);
  RandomCase c;
  c.w = a * a.transpose() + 0.05 * Matrix3d::Identity();
  const int kind = trial % 5;
  if (kind == 3) {
    Matrix3d b;
    for (int k = 0; k < 9; ++k) b.data()[k] = uniform(generator);
    c.w += 0.5 * (b - b.transpose());
  } else if (kind == 4) {
    const Eigen::JacobiSVD<Matrix3d> svd(a, Eigen::ComputeFullU);
    const Vector3d sigma(1.0, std::pow(10.0, -6.0 * std::abs(uniform(generator))),
                         std::pow(10.0, -12.0 * std::abs(uniform(generator))));
    c.w = svd.matrixU() * sigma.asDiagonal() * svd.matrixU().transpose();
  }
  c.q = Vector3d(uniform(generator), uniform(generator), uniform(generator));
  c.mu = trial % 20 == 0 ? 0.0 : friction(generator);
  return c;
}

Vector3d alart_curnier_residual(const Vector3d& r, const Vector3d& u, double mu,
                                const Vector3d& rho) {
  static const SignoriniCoulomb3D law;
  Vector3d phi;
  RowMajor3d a, b;
  law.alart_curnier(r.data(), u.data(), mu, rho.data(), phi.data(), a.data(), b.data());
  return phi;
}

}  // namespace

TEST_CASE("signorini coulomb 3d: name, dimension, no LCP form", "[laws]") {
  const SignoriniCoulomb3D law;
  CHECK(law.dimension() == 3);
  CHECK(law.name() == "signorini_coulomb_3d");
  CHECK_FALSE(law.lcp_form(0.3));
  CHECK_THROWS_AS(law.check_friction_coefficient(-1.0), std::invalid_argument);
}

TEST_CASE("signorini coulomb 3d: local solve, separation", "[laws]") {
  const Matrix3d w = coupled_block();
  for (const Vector3d& q : {Vector3d(0.5, -0.3, 2.0), Vector3d(0.0, 1.0, -1.0)}) {
    const Solved s = solve(w, q, 0.5, Vector3d(1.0, 0.1, 0.1));
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::separated);
    CHECK(s.result.iterations == 0);
    CHECK(s.impulse == Vector3d::Zero());
    CHECK(error_of(w, q, s.impulse, 0.5) == 0.0);
  }
}

TEST_CASE("signorini coulomb 3d: local solve, stick", "[laws]") {
  const Matrix3d w = coupled_block();
  const double mu = 0.5;
  const Vector3d expected(1.5, 0.3, -0.4);  // ‖r_t‖ = 0.5 < μ r_n = 0.75
  const Vector3d q = -w * expected;
  const Solved s = solve(w, q, mu);
  CHECK(s.result.converged);
  CHECK(s.result.status == ContactStatus::sticking);
  CHECK(s.result.iterations == 0);
  CHECK(relative_difference(s.impulse, expected) <= 1e-14);
  CHECK((w * s.impulse + q).norm() <= 1e-14 * q.norm());
  CHECK(error_of(w, q, s.impulse, mu) <= 1e-14);
}

TEST_CASE("signorini coulomb 3d: local solve, slide in many directions", "[laws]") {
  const Matrix3d w = coupled_block();
  const double mu = 0.3, slip = 0.8, normal = 1.25;
  for (const double theta : {0.0, 0.7, std::numbers::pi / 2, 2.5, std::numbers::pi, 4.0,
                             3 * std::numbers::pi / 2, 5.9, 2 * std::numbers::pi - 1e-9}) {
    INFO("slip angle " << theta);
    const Vector2d e(std::cos(theta), std::sin(theta));
    // r* = r_n (1, −μ e), u* = (0, λ e), q = u* − W r*.
    const Vector3d expected(normal, -mu * normal * e(0), -mu * normal * e(1));
    const Vector3d velocity(0.0, slip * e(0), slip * e(1));
    const Vector3d q = velocity - w * expected;
    // The analytic sliding formula r_n = −q_n / (W_nn − μ W_nt·e).
    CHECK(-q(0) / (w(0, 0) - mu * (w(0, 1) * e(0) + w(0, 2) * e(1))) ==
          Approx(normal).epsilon(1e-14));
    const Solved s = solve(w, q, mu);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(s.result.iterations > 0);
    CHECK(relative_difference(s.impulse, expected) <= 1e-12);
    const Vector3d u = w * s.impulse + q;
    CHECK(std::abs(u(0)) <= 1e-13);
    CHECK(relative_difference(u, velocity) <= 1e-12);
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-12);
    // From the answer as start value: the same answer, for a fraction of the root search.
    const Solved warm = solve(w, q, mu, s.impulse);
    CHECK(warm.result.converged);
    CHECK(relative_difference(warm.impulse, expected) <= 1e-12);
    CHECK(warm.result.iterations < s.result.iterations);
    // A misleading start value costs time, not the answer.
    const Solved misled = solve(w, q, mu, Vector3d(1.0, 0.3 * e(0), 0.3 * e(1)));
    CHECK(misled.result.converged);
    CHECK(relative_difference(misled.impulse, expected) <= 1e-12);
  }
}

TEST_CASE("signorini coulomb 3d: local solve, frictionless and branch boundaries", "[laws]") {
  const Matrix3d w = coupled_block();
  SECTION("mu = 0: r = (−q_n / W_nn, 0, 0)") {
    const Solved s = solve(w, Vector3d(-1.0, 0.4, -0.2), 0.0);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sliding);
    CHECK(s.impulse == Vector3d(0.5, 0.0, 0.0));
  }
  SECTION("on the stick/slide boundary: r on the cone's edge, u = 0") {
    const double mu = 0.4;
    const Vector3d r(2.0, -0.48, -0.64);  // ‖r_t‖ = 0.8 = μ r_n
    const Vector3d q = -w * r;
    const Solved s = solve(w, q, mu);
    CHECK(s.result.converged);
    CHECK(relative_difference(s.impulse, r) <= 1e-12);
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-13);
  }
  SECTION("slide with a tiny slip") {
    const double mu = 0.6;
    const Vector3d r(1.0, -0.6, 0.0), velocity(0.0, 1e-9, 0.0);
    const Vector3d q = velocity - w * r;
    const Solved s = solve(w, q, mu);
    CHECK(s.result.converged);
    CHECK(relative_difference(s.impulse, r) <= 1e-8);
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-12);
  }
}

TEST_CASE("signorini coulomb 3d: local solve on degenerate blocks", "[laws]") {
  SECTION("no solution: converged = false and a finite best candidate") {
    const Solved zero = solve(Matrix3d::Zero(), Vector3d(-1.0, 0.5, 0.2), 0.3);
    CHECK_FALSE(zero.result.converged);
    CHECK(zero.impulse.allFinite());
    Matrix3d pulling = Matrix3d::Identity();
    pulling(0, 0) = -1.0;
    const Solved pulled = solve(pulling, Vector3d(-1.0, 0.2, 0.0), 0.3);
    CHECK_FALSE(pulled.result.converged);
    CHECK(pulled.impulse.allFinite());
    const Solved frictionless = solve(pulling, Vector3d(-1.0, 0.2, 0.0), 0.0);
    CHECK_FALSE(frictionless.result.converged);
    CHECK(frictionless.impulse.allFinite());
  }
  SECTION("rank 2, stick on a line") {
    // W = diag(1, 1, 0) rotated so no axis is null; the stick set is a line.
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.7, Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
    const Matrix3d w = rotation * Vector3d(1.0, 2.0, 0.0).asDiagonal() * rotation.transpose();
    const Vector3d r(1.0, 0.2, -0.1);
    const Vector3d q = -w * r;
    const Solved s = solve(w, q, 0.5);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sticking);
    CHECK(error_of(w, q, s.impulse, 0.5) <= 1e-12);
    CHECK(coulomb_cone::contains<3>(s.impulse, 0.5 * (1 + 1e-14)));
  }
  SECTION("rank 1, stick on a plane") {
    const Vector3d v(0.6, -0.8, 0.5);
    const Matrix3d w = v * v.transpose();
    const Vector3d q = -w * Vector3d(1.0, 0.3, 0.1);
    const Solved s = solve(w, q, 0.5);
    CHECK(s.result.converged);
    CHECK(s.result.status == ContactStatus::sticking);
    CHECK(error_of(w, q, s.impulse, 0.5) <= 1e-12);
  }
  SECTION("non-finite data: converged = false, r = 0") {
    Matrix3d w = Matrix3d::Identity();
    w(1, 2) = std::numeric_limits<double>::infinity();
    const Solved s = solve(w, Vector3d(-1.0, 0.0, 0.0), 0.3);
    CHECK_FALSE(s.result.converged);
    CHECK(s.impulse == Vector3d::Zero());
  }
}

TEST_CASE("signorini coulomb 3d: natural map zero at exact solutions, positive away", "[laws]") {
  const SignoriniCoulomb3D law;
  const double mu = 0.5;
  const auto residual = [&](const Vector3d& r, const Vector3d& u) {
    Vector3d f;
    law.natural_map_residual(r.data(), u.data(), mu, f.data());
    return f;
  };
  const Vector3d solutions[3][2] = {
      {Vector3d(0.0, 0.0, 0.0), Vector3d(0.25, 1.0, -2.0)},   // separated
      {Vector3d(4.0, 1.0, -0.5), Vector3d(0.0, 0.0, 0.0)},    // stick
      {Vector3d(2.0, -0.6, -0.8), Vector3d(0.0, 1.5, 2.0)}};  // slide
  std::mt19937_64 generator(13);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const auto& solution : solutions) {
    const Vector3d& r = solution[0];
    const Vector3d& u = solution[1];
    CHECK(residual(r, u).norm() <= 1e-14 * std::max(r.norm(), u.norm()));
    CHECK(residual(r, u) == coulomb_cone::natural_map<3>(r, u, mu));
    for (int k = 0; k < 50; ++k) {
      const Vector3d dr(uniform(generator), uniform(generator), uniform(generator));
      const Vector3d du(uniform(generator), uniform(generator), uniform(generator));
      CHECK(residual(r + 1e-6 * dr, u + 1e-6 * du).norm() > 0.0);
    }
    CHECK(residual(r, u - Vector3d(1.0, 0.0, 0.0)).norm() > 0.1);  // u_n < 0
  }
  // Friction along the slip, not against it.
  CHECK(residual(Vector3d(2.0, 0.6, 0.8), Vector3d(0.0, 1.5, 2.0)).norm() > 1.0);
  // Friction at an angle to the slip.
  CHECK(residual(Vector3d(2.0, -0.8, -0.6), Vector3d(0.0, 1.5, 2.0)).norm() > 0.1);
}

TEST_CASE("signorini coulomb 3d: 2000 random one-contact problems", "[laws]") {
  std::mt19937_64 generator(2025);
  int status_count[3] = {0, 0, 0};
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomCase c = random_case(generator, trial);
    const Solved s = solve(c.w, c.q, c.mu);
    INFO("trial " << trial << " mu " << c.mu << "\nW\n" << c.w << "\nq " << c.q.transpose());
    REQUIRE(s.result.converged);
    REQUIRE(s.impulse.allFinite());
    const double error = error_of(c.w, c.q, s.impulse, c.mu);
    REQUIRE(error <= 1e-10);
    worst = std::max(worst, error);
    ++status_count[static_cast<int>(s.result.status)];
  }
  INFO("worst error " << worst);
  CHECK(worst <= 1e-12);
  CHECK(status_count[0] > 600);  // separated
  CHECK(status_count[1] > 150);  // sticking
  CHECK(status_count[2] > 400);  // sliding
}

TEST_CASE("signorini coulomb 3d: random problems with a known solution on singular blocks",
          "[laws]") {
  std::mt19937_64 generator(77);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3d v1(uniform(generator), uniform(generator), uniform(generator));
    const Vector3d v2(uniform(generator), uniform(generator), uniform(generator));
    Matrix3d w = v1 * v1.transpose();  // rank 1, rank 2 every other trial
    if (trial % 2) w += v2 * v2.transpose();
    if (trial % 5 == 4) w += 1e-13 * Matrix3d::Identity();  // nearly singular
    const double mu = friction(generator);
    Vector3d r = Vector3d::Zero(), u = Vector3d::Zero();
    const double angle = 4.0 * uniform(generator);
    const Vector2d e(std::cos(angle), std::sin(angle));
    switch (trial % 3) {
      case 0:
        u = Vector3d(std::abs(uniform(generator)), uniform(generator), uniform(generator));
        break;
      case 1:
        r(0) = 1.0 + uniform(generator);
        r.tail<2>() = 0.99 * mu * r(0) * std::abs(uniform(generator)) * e;
        break;
      default:
        r(0) = 1.0 + uniform(generator);
        r.tail<2>() = -mu * r(0) * e;
        u.tail<2>() = (0.1 + std::abs(uniform(generator))) * e;
    }
    const Vector3d q = u - w * r;
    const Solved s = solve(w, q, mu);
    INFO("trial " << trial << " mu " << mu << "\nW\n" << w << "\nq " << q.transpose());
    REQUIRE(s.result.converged);
    CHECK(error_of(w, q, s.impulse, mu) <= 1e-10);
  }
}

TEST_CASE("signorini coulomb 3d: reported convergence is honest on arbitrary blocks", "[laws]") {
  std::mt19937_64 generator(8);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 2.0);
  int converged = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Matrix3d w;
    for (int k = 0; k < 9; ++k) w.data()[k] = trial % 7 == 0 ? 0.0 : uniform(generator);
    if (trial % 5 == 0) w.row(2) = 0.7 * w.row(0) - 0.2 * w.row(1);  // rank ≤ 2
    const Vector3d q(uniform(generator), uniform(generator), uniform(generator));
    const double mu = friction(generator);
    const Solved s = solve(w, q, mu);
    REQUIRE(s.impulse.allFinite());
    const double error = coulomb_cone::relative_error<3>(w, q, s.impulse, mu);
    if (s.result.converged) {
      ++converged;
      CHECK(error <= 1e-12 * (1.0 + mu));
    } else {
      CHECK(error > 1e-12 * (1.0 + mu));
    }
  }
  CHECK(converged > 1000);
}

TEST_CASE("signorini coulomb 3d: Alart-Curnier residual vanishes at solutions", "[laws]") {
  std::mt19937_64 generator(19);
  std::uniform_real_distribution<double> weight(0.1, 3.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const RandomCase c = random_case(generator, trial);
    const Solved s = solve(c.w, c.q, c.mu);
    REQUIRE(s.result.converged);
    const Vector3d u = c.w * s.impulse + c.q;
    const Vector3d rho(weight(generator), weight(generator), weight(generator));
    const Vector3d phi = alart_curnier_residual(s.impulse, u, c.mu, rho);
    const double scale = std::max({c.q.norm(), s.impulse.norm(), u.norm()});
    CHECK(phi.norm() <= 1e-11 * (1.0 + rho.maxCoeff()) * scale);
  }
}

TEST_CASE("signorini coulomb 3d: Alart-Curnier Jacobians match finite differences", "[laws]") {
  const SignoriniCoulomb3D law;
  std::mt19937_64 generator(29);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), weight(0.2, 2.0), friction(0.1, 2.0);
  int branches[2][2] = {{0, 0}, {0, 0}};  // [pressed][outside the disc]
  int tested = 0;
  while (tested < 2000) {
    const Vector3d r(uniform(generator), uniform(generator), uniform(generator));
    const Vector3d u(uniform(generator), uniform(generator), uniform(generator));
    const Vector3d rho(weight(generator), weight(generator), weight(generator));
    const double mu = friction(generator);
    const double normal_trial = r(0) - rho(0) * u(0);
    const Vector2d tangential_trial = r.tail<2>() - rho(1) * u.tail<2>();  // one weight ρ_t
    const double radius = mu * std::max(normal_trial, 0.0);
    // Away from the kinks r_n − ρ_n u_n = 0, ‖x_t‖ = radius, and from x_t = 0.
    if (std::abs(normal_trial) < 1e-2 || std::abs(tangential_trial.norm() - radius) < 1e-2 ||
        tangential_trial.norm() < 1e-2)
      continue;
    ++tested;
    ++branches[normal_trial > 0][tangential_trial.norm() > radius];
    Vector3d phi;
    RowMajor3d a, b;
    law.alart_curnier(r.data(), u.data(), mu, rho.data(), phi.data(), a.data(), b.data());
    CHECK((phi - alart_curnier_residual(r, u, mu, rho)).norm() == 0.0);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Vector3d step = h * Vector3d::Unit(j);
      const Vector3d da = (alart_curnier_residual(r + step, u, mu, rho) -
                           alart_curnier_residual(r - step, u, mu, rho)) /
                          (2 * h);
      const Vector3d db = (alart_curnier_residual(r, u + step, mu, rho) -
                           alart_curnier_residual(r, u - step, mu, rho)) /
                          (2 * h);
      INFO("column " << j << "\nA\n" << a << "\nB\n" << b);
      CHECK((da - a.col(j)).norm() <= 1e-6);
      CHECK((db - b.col(j)).norm() <= 1e-6);
    }
  }
  CHECK(branches[0][0] == 0);  // not pressed: the disc is {0}
  CHECK(branches[0][1] > 100);
  CHECK(branches[1][0] > 100);
  CHECK(branches[1][1] > 100);
}

TEST_CASE("signorini coulomb 3d: Alart-Curnier uses one tangential weight", "[laws]") {
  // Sliding solution r = r_n(1, −μe), u = (0, λe). With ρ_t1 ≠ ρ_t2 read literally, x_t would
  // not be parallel to e and φ_t ≠ 0 at this solution of the law; so rho[2] is not read.
  const double mu = 0.5;
  const Vector3d r(2.0, -0.6, -0.8), u(0.0, 1.5, 2.0);
  Vector3d phi_equal, phi_different;
  RowMajor3d a1, b1, a2, b2;
  const SignoriniCoulomb3D law;
  const Vector3d equal(0.7, 1.3, 1.3), different(0.7, 1.3, 0.2);
  law.alart_curnier(r.data(), u.data(), mu, equal.data(), phi_equal.data(), a1.data(), b1.data());
  law.alart_curnier(r.data(), u.data(), mu, different.data(), phi_different.data(), a2.data(),
                    b2.data());
  CHECK(phi_equal.norm() <= 1e-15);
  CHECK(phi_different == phi_equal);
  CHECK(a2 == a1);
  CHECK(b2 == b1);
}

TEST_CASE("signorini coulomb 3d: Alart-Curnier Jacobian at the degenerate points", "[laws]") {
  // x_t tiny with zero radius, and subnormal x_t with a positive radius: finite entries.
  const SignoriniCoulomb3D law;
  const Vector3d rho(1.0, 1.0, 1.0);
  for (const Vector3d& r : {Vector3d(-1.0, 1e-310, 0.0), Vector3d(1.0, 1e-310, -1e-310)}) {
    const Vector3d u = Vector3d::Zero();
    Vector3d phi;
    RowMajor3d a, b;
    law.alart_curnier(r.data(), u.data(), 0.5, rho.data(), phi.data(), a.data(), b.data());
    CHECK(phi.allFinite());
    CHECK(a.allFinite());
    CHECK(b.allFinite());
  }
}
