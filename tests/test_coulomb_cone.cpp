// The Coulomb cone's projection, natural map and affine-set helpers (laws/coulomb_cone.hpp).

#include "laws/coulomb_cone.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace cone = delassus::coulomb_cone;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// The defining properties of the projection p = P_K(x) (Moreau): p ∈ K, x − p ∈ −K* (the polar
// cone: μ‖y_t‖ ≤ −y_n), pᵀ(x − p) = 0. Together they characterise P_K(x) uniquely.
template <int Dim>
void check_projection_properties(const cone::Vector<Dim>& x, double mu) {
  const cone::Vector<Dim> p = cone::project<Dim>(x, mu);
  const cone::Vector<Dim> y = x - p;
  const double scale = x.norm();
  const double slack = 1e-14 * scale;
  REQUIRE(p.allFinite());
  CHECK(p(0) >= -slack);
  CHECK(cone::tangential_norm<Dim>(p) <= mu * p(0) + slack);
  CHECK(mu * cone::tangential_norm<Dim>(y) <= -y(0) + slack);
  CHECK(std::abs(p.dot(y)) <= 1e-14 * scale * scale);
  CHECK((cone::project<Dim>(p, mu) - p).norm() <= slack);  // idempotent
}

}  // namespace

TEST_CASE("coulomb cone: projection of points inside, in the polar cone and beyond", "[laws]") {
  const double mu = 0.5;
  SECTION("2D") {
    CHECK(cone::project<2>(Vector2d(2.0, 0.5), mu) == Vector2d(2.0, 0.5));    // inside
    CHECK(cone::project<2>(Vector2d(2.0, -1.0), mu) == Vector2d(2.0, -1.0));  // on the edge
    CHECK(cone::project<2>(Vector2d(-1.0, 1.0), mu) == Vector2d(0.0, 0.0));   // polar
    // (0.5, −4): ‖x_t‖ = 4, radial part (0.5 + 0.5·4)/(1 + 0.25) = 2 → (2, −μ·2).
    CHECK((cone::project<2>(Vector2d(0.5, -4.0), mu) - Vector2d(2.0, -1.0)).norm() <= 1e-15);
    CHECK((cone::project<2>(Vector2d(0.0, 5.0), mu) - Vector2d(2.0, 1.0)).norm() <= 1e-15);
  }
  SECTION("3D") {
    CHECK(cone::project<3>(Vector3d(2.0, 0.3, -0.4), mu) == Vector3d(2.0, 0.3, -0.4));
    CHECK(cone::project<3>(Vector3d(-2.0, 0.3, -0.4), mu) == Vector3d::Zero());
    // ‖x_t‖ = 4 along (−0.6, −0.8): → 2 (1, μ(−0.6, −0.8)).
    CHECK((cone::project<3>(Vector3d(0.5, -2.4, -3.2), mu) - Vector3d(2.0, -0.6, -0.8)).norm() <=
          1e-15);
  }
}

TEST_CASE("coulomb cone: mu = 0 is the half-line r_t = 0, r_n >= 0", "[laws]") {
  CHECK(cone::project<2>(Vector2d(-1.0, 0.0), 0.0) == Vector2d::Zero());
  CHECK(cone::project<2>(Vector2d(-1.0, 3.0), 0.0) == Vector2d::Zero());
  CHECK(cone::project<2>(Vector2d(1.0, 3.0), 0.0) == Vector2d(1.0, 0.0));
  CHECK(cone::project<2>(Vector2d(1.0, 0.0), 0.0) == Vector2d(1.0, 0.0));
  CHECK(cone::project<3>(Vector3d(-1.0, 0.0, 0.0), 0.0) == Vector3d::Zero());
  CHECK(cone::project<3>(Vector3d(2.0, -3.0, 4.0), 0.0) == Vector3d(2.0, 0.0, 0.0));
  CHECK_FALSE(cone::contains<2>(Vector2d(-1.0, 0.0), 0.0));
  CHECK(cone::contains<3>(Vector3d(1.0, 0.0, 0.0), 0.0));
  CHECK_FALSE(cone::contains<3>(Vector3d(1.0, 1e-300, 0.0), 0.0));
}

TEST_CASE("coulomb cone: projection properties on random points and extreme scales", "[laws]") {
  std::mt19937_64 generator(20240601);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), friction(0.0, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double mu = trial % 10 == 0 ? 0.0 : friction(generator);
    const Vector2d x2(uniform(generator), uniform(generator));
    const Vector3d x3(uniform(generator), uniform(generator), uniform(generator));
    check_projection_properties<2>(x2, mu);
    check_projection_properties<3>(x3, mu);
    // Nearer to x than random points of K.
    const Vector3d p3 = cone::project<3>(x3, mu);
    for (int k = 0; k < 5; ++k) {
      const double n = std::abs(uniform(generator));
      const double angle = 4.0 * uniform(generator);
      const double radius = mu * n * std::abs(uniform(generator));
      const Vector3d other(n, radius * std::cos(angle), radius * std::sin(angle));
      CHECK((x3 - p3).norm() <= (x3 - other).norm() + 1e-15);
    }
  }
  // Positive homogeneity P(αx) = α P(x) down to subnormal and up to huge scales, no NaN.
  for (const double scale : {1e-310, 1e-200, 1e200}) {
    const Vector3d x(0.3, -2.0, 1.5);
    const Vector3d p = cone::project<3>(Vector3d(scale * x), 0.7);
    REQUIRE(p.allFinite());
    CHECK((p / scale - cone::project<3>(x, 0.7)).norm() <= 1e-13);
  }
  // A tangential part so small that ‖x_t‖² underflows still projects without NaN.
  const Vector3d tiny(-1e-170, 3e-170, 4e-170);
  const Vector3d p = cone::project<3>(tiny, 1.0);
  REQUIRE(p.allFinite());
  CHECK(p(0) == Approx((-1e-170 + 5e-170) / 2.0).epsilon(1e-14));
}

TEST_CASE("coulomb cone: natural map is zero at exact solutions and positive away", "[laws]") {
  const double mu = 0.5;
  // Separation r = 0, u_n ≥ 0 (any u_t); stick r ∈ K, u = 0; slide r = r_n(1, −μe), u = (0, λe):
  // û = (μλ, λe) ⊥ r. Dyadic data, so the residual is exactly zero, not merely small.
  CHECK(cone::natural_map<2>(Vector2d(0.0, 0.0), Vector2d(0.5, -3.0), mu) == Vector2d::Zero());
  CHECK(cone::natural_map<2>(Vector2d(0.0, 0.0), Vector2d(0.0, 2.0), mu) == Vector2d::Zero());
  CHECK(cone::natural_map<2>(Vector2d(2.0, 0.5), Vector2d(0.0, 0.0), mu) == Vector2d::Zero());
  CHECK(cone::natural_map<2>(Vector2d(2.0, -1.0), Vector2d(0.0, 3.0), mu).norm() <= 1e-15);
  CHECK(cone::natural_map<3>(Vector3d(0.0, 0.0, 0.0), Vector3d(0.25, 1.0, -2.0), mu) ==
        Vector3d::Zero());
  CHECK(cone::natural_map<3>(Vector3d(4.0, 1.0, -0.5), Vector3d::Zero(), mu) == Vector3d::Zero());
  CHECK(cone::natural_map<3>(Vector3d(2.0, -0.6, -0.8), Vector3d(0.0, 1.5, 2.0), mu).norm() <=
        1e-15);
  // Away from a solution.
  CHECK(cone::natural_map<2>(Vector2d(0.0, 0.0), Vector2d(-0.5, 1.0), mu).norm() > 0.1);
  CHECK(cone::natural_map<2>(Vector2d(2.0, 1.0), Vector2d(0.0, 3.0), mu).norm() > 0.1);  // pushes
  CHECK(cone::natural_map<2>(Vector2d(2.0, 0.5), Vector2d(0.0, 0.1), mu).norm() > 0.01);
  CHECK(cone::natural_map<3>(Vector3d(2.0, 0.6, 0.8), Vector3d(0.0, 1.5, 2.0), mu).norm() > 0.1);
  CHECK(cone::natural_map<3>(Vector3d(1.0, 0.0, 0.0), Vector3d(0.1, 0.0, 0.0), mu).norm() > 0.05);
}

TEST_CASE("coulomb cone: points of K on lines and hyperplanes", "[laws]") {
  const double mu = 0.5;
  SECTION("line through K: nearest point to p") {
    // {r_n + r_t = 1} in 2D, p = (0.5, 0.5) ∉ K; nearest point in K on the edge r_t = μ r_n.
    const auto x = cone::nearest_point_on_line<2>(Vector2d(0.5, 0.5),
                                                  Vector2d(1.0, -1.0) / std::sqrt(2.0), mu);
    REQUIRE(x);
    CHECK((*x - Vector2d(2.0 / 3.0, 1.0 / 3.0)).norm() <= 1e-15);
    // p ∈ K is its own answer.
    CHECK(*cone::nearest_point_on_line<2>(Vector2d(1.0, 0.1), Vector2d(0.0, 1.0), mu) ==
          Vector2d(1.0, 0.1));
  }
  SECTION("line in 3D, tangent and missing lines") {
    const Vector3d p(1.0, 2.0, 0.0), d(0.0, 1.0, 0.0);  // r = (1, 2 + t, 0): |2 + t| ≤ 0.5
    const auto x = cone::nearest_point_on_line<3>(p, d, mu);
    REQUIRE(x);
    CHECK((*x - Vector3d(1.0, 0.5, 0.0)).norm() <= 1e-15);
    CHECK_FALSE(cone::nearest_point_on_line<3>(Vector3d(-1.0, 0.0, 0.0), d, mu));
    CHECK_FALSE(cone::nearest_point_on_line<3>(Vector3d(1.0, 0.0, 1.0), d, mu));  // |1| > 0.5
    // Tangent: r = (1, t, 0.5) touches K at t = 0 only.
    const auto touch = cone::nearest_point_on_line<3>(Vector3d(1.0, 3.0, 0.5), d, mu);
    REQUIRE(touch);
    CHECK((*touch - Vector3d(1.0, 0.0, 0.5)).norm() <= 1e-7);  // a double root: √ε accuracy
  }
  SECTION("hyperplane") {
    std::mt19937_64 generator(7);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    int met = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const Vector3d v(uniform(generator), uniform(generator), uniform(generator));
      const double beta = uniform(generator);
      const auto x = cone::point_on_hyperplane<3>(v, beta, mu);
      // The hyperplane meets K iff sign(β)v is not in the polar cone.
      const Vector3d signed_v = beta > 0 ? v : Vector3d(-v);
      const bool meets = !(mu * cone::tangential_norm<3>(signed_v) <= -signed_v(0));
      REQUIRE(bool(x) == meets);
      if (!x) continue;
      ++met;
      CHECK(cone::contains<3>(*x, mu * (1.0 + 1e-15)));
      CHECK(std::abs(v.dot(*x) - beta) <= 1e-14 * (1.0 + x->norm()));
    }
    CHECK(met > 100);
  }
}
