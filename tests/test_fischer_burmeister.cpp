// The Fischer–Burmeister residual of the Signorini–Coulomb laws (laws/fischer_burmeister.hpp):
// zero at solutions (known problems' contacts, the laws' own local solves), nonzero away from
// them, its Jacobian against finite differences away from kinks, and valid elements at kinks.

#include "laws/signorini_coulomb_2d.hpp"
#include "laws/signorini_coulomb_3d.hpp"
#include "problem_builders.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace delassus;

namespace {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Matrix = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;

template <int Dim>
struct Evaluation {
  Vector<Dim> phi;
  Matrix<Dim> a, b;
};

template <int Dim>
Evaluation<Dim> evaluate(const InteractionLaw& law, const Vector<Dim>& r, const Vector<Dim>& u,
                         double mu) {
  Evaluation<Dim> e;
  law.fischer_burmeister(r.data(), u.data(), mu, e.phi.data(), e.a.data(), e.b.data());
  return e;
}

const InteractionLaw& law_of(int dimension) {
  static const SignoriniCoulomb2D law2;
  static const SignoriniCoulomb3D law3;
  if (dimension == 2) return law2;
  return law3;
}

// Contacts of known_problem: (r*, u*) with u* = W r* + q satisfy the law by construction.
template <int Dim>
void check_zero_at_known_solutions(unsigned seed) {
  auto [problem, expected] = testing::known_problem(Dim, seed);
  OwnedVec impulse = testing::vector_from(expected, Dim);
  OwnedVec velocity = create_impulse_vector(problem);
  DELASSUS_PETSC(MatMultAdd(problem.delassus(), impulse, problem.free_velocity(), velocity));
  const Eigen::VectorXd u = testing::values_of(velocity);
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    CAPTURE(Dim, seed, alpha);
    const Vector<Dim> r_alpha = expected.segment<Dim>(alpha * Dim);
    const Vector<Dim> u_alpha = u.segment<Dim>(alpha * Dim);
    const auto e = evaluate<Dim>(law_of(Dim), r_alpha, u_alpha, problem.friction()[alpha]);
    const double scale = std::max(1.0, r_alpha.norm() + u_alpha.norm());
    CHECK(e.phi.norm() <= 1e-12 * scale);
  }
}

}  // namespace

TEST_CASE("Fischer-Burmeister is zero at the known problems' solutions", "[fischer_burmeister]") {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    check_zero_at_known_solutions<2>(seed);
    check_zero_at_known_solutions<3>(seed);
  }
}

TEST_CASE("Fischer-Burmeister is zero at the laws' local solves and nonzero away",
          "[fischer_burmeister]") {
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int separated = 0, sticking = 0, sliding = 0;
  const auto run = [&]<int Dim>(const InteractionLaw& law) {
    for (int trial = 0; trial < 300; ++trial) {
      Eigen::Matrix<double, Dim, Dim> f;
      for (int i = 0; i < Dim; ++i)
        for (int j = 0; j < Dim; ++j) f(i, j) = uniform(generator);
      const Matrix<Dim> w = f * f.transpose() + 0.5 * Eigen::Matrix<double, Dim, Dim>::Identity();
      Vector<Dim> q;
      for (int i = 0; i < Dim; ++i) q(i) = uniform(generator);
      const double mu = trial % 7 == 0 ? 0.0 : 0.1 + 0.9 * (uniform(generator) + 1.0);
      Vector<Dim> r = Vector<Dim>::Zero();
      const LocalSolveResult result = law.solve_local(w.data(), q.data(), mu, r.data());
      if (!result.converged) continue;
      switch (result.status) {
        case ContactStatus::separated:
          ++separated;
          break;
        case ContactStatus::sticking:
          ++sticking;
          break;
        case ContactStatus::sliding:
          ++sliding;
          break;
      }
      const Vector<Dim> u = w * r + q;
      CAPTURE(Dim, trial, mu, r.transpose(), u.transpose());
      const double scale = std::max({1.0, r.norm(), u.norm()});
      CHECK(evaluate<Dim>(law, r, u, mu).phi.norm() <= 1e-10 * scale);
      // Away from the solution: a perturbed impulse with the same u is not a solution
      // (unless it stays on the same face, which a random perturbation does not).
      Vector<Dim> away = r;
      for (int i = 0; i < Dim; ++i) away(i) += 0.1 * (1.0 + std::abs(uniform(generator)));
      const Vector<Dim> u_away = w * away + q;
      CHECK(evaluate<Dim>(law, away, u_away, mu).phi.norm() > 1e-6);
    }
  };
  run.template operator()<2>(law_of(2));
  run.template operator()<3>(law_of(3));
  // Every branch was exercised.
  CHECK(separated > 10);
  CHECK(sticking > 10);
  CHECK(sliding > 10);
}

TEST_CASE("Fischer-Burmeister Jacobian matches finite differences away from kinks",
          "[fischer_burmeister]") {
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto run = [&]<int Dim>(const InteractionLaw& law) {
    int compared = 0;
    for (int trial = 0; trial < 200; ++trial) {
      Vector<Dim> r, u;
      for (int i = 0; i < Dim; ++i) {
        r(i) = uniform(generator);
        u(i) = uniform(generator);
      }
      const double mu = trial % 5 == 0 ? 0.0 : 0.2 + (uniform(generator) + 1.0);
      const auto e = evaluate<Dim>(law, r, u, mu);
      // Random points are away from kinks almost surely (u_t ≠ 0, x² + z² interior); compare
      // central differences with a step far from both rounding and curvature.
      const double h = 1e-6;
      Matrix<Dim> a_fd, b_fd;
      for (int j = 0; j < Dim; ++j) {
        Vector<Dim> dr = Vector<Dim>::Zero();
        dr(j) = h;
        a_fd.col(j) =
            (evaluate<Dim>(law, r + dr, u, mu).phi - evaluate<Dim>(law, r - dr, u, mu).phi) /
            (2 * h);
        b_fd.col(j) =
            (evaluate<Dim>(law, r, u + dr, mu).phi - evaluate<Dim>(law, r, u - dr, mu).phi) /
            (2 * h);
      }
      CAPTURE(Dim, trial, mu, r.transpose(), u.transpose());
      CHECK((e.a - a_fd).norm() <= 1e-6 * (1.0 + e.a.norm()));
      CHECK((e.b - b_fd).norm() <= 1e-6 * (1.0 + e.b.norm()));
      ++compared;
    }
    CHECK(compared == 200);
  };
  run.template operator()<2>(law_of(2));
  run.template operator()<3>(law_of(3));
}

TEST_CASE("Fischer-Burmeister gives a finite generalized Jacobian at kinks",
          "[fischer_burmeister]") {
  // x = z = 0 (r = 0, u = 0), x² + z² on the cone's boundary (r on the boundary of K with
  // u = 0: stick on the cone's edge), u_t = 0 with r inside: φ is not differentiable at these.
  for (int dimension : {2, 3}) {
    CAPTURE(dimension);
    const double mu = 0.5;
    const auto check = [&](auto r, auto u, bool on_boundary) {
      constexpr int Dim = decltype(r)::RowsAtCompileTime;
      const auto e = evaluate<Dim>(law_of(Dim), r, u, mu);
      CHECK(e.phi.allFinite());
      CHECK(e.a.allFinite());
      CHECK(e.b.allFinite());
      CHECK(e.phi.norm() <= 1e-14);  // all three are solutions
      if (on_boundary) {
        // The B-subdifferential element derived in laws/fischer_burmeister.hpp: the limit of
        // Jacobians at interior points (x + t x_n c1, z + t z_n c1) — along this path they are
        // constant, so one interior point (far enough from the kink to be computed accurately)
        // must give the same matrices.
        const double t = 1e-4;
        Vector<Dim> c1 = Vector<Dim>::Zero();
        c1(0) = 0.5;
        c1(1) = -0.5;  // r_t along +e_1 below, so ŵ = e_1
        Vector<Dim> nearby = r;
        // Δx = t x_n c1 with x = (μ r_n, r_t): Δr_n = t x_n c1_n / μ, Δr_t = t x_n c1_t.
        const double x_n = mu * r(0);
        nearby(0) += t * x_n * c1(0) / mu;
        nearby(1) += t * x_n * c1(1);
        const auto near_e = evaluate<Dim>(law_of(Dim), nearby, u, mu);
        CHECK((near_e.a - e.a).norm() <= 1e-5 * (1.0 + e.a.norm()));
        CHECK((near_e.b - e.b).norm() <= 1e-5 * (1.0 + e.b.norm()));
      }
    };
    if (dimension == 2) {
      check(Vector<2>(0, 0), Vector<2>(0, 0), false);
      check(Vector<2>(2.0, mu * 2.0), Vector<2>(0, 0), true);
      check(Vector<2>(2.0, 0.3), Vector<2>(0, 0), false);
    } else {
      check(Vector<3>(0, 0, 0), Vector<3>(0, 0, 0), false);
      check(Vector<3>(2.0, mu * 2.0, 0.0), Vector<3>(0, 0, 0), true);
      check(Vector<3>(2.0, 0.3, -0.2), Vector<3>(0, 0, 0), false);
    }
  }
}
