// The cohesive zone law (laws/cohesive_zone_law.hpp): parameters, the exact local solve on
// every branch, the Newton residuals' Jacobians, the β update, the single-bond curves of the
// paper's section 2.2.1 at law level, and the strategies on a small problem with these laws.

#include "laws/cohesive_zone_law.hpp"
#include "problem_builders.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/forms/contact_lcp.hpp"

#include "law_checks.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

using namespace delassus;
using Eigen::Matrix2d;
using Eigen::Vector2d;
using RowMajor2d = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

using delassus::testing::relative_residual;

namespace {

CohesiveZoneParameters unit_parameters(double friction = 0.0) {
  CohesiveZoneParameters p;
  p.normal_stiffness = 2.0;
  p.tangential_stiffness = 1.5;
  p.decohesion_energy = 1.0;
  p.viscosity = 0.0;
  p.friction = friction;
  p.breaking_adhesion = 1e-4;
  return p;
}

// dφ = A dr + B du against central differences; false when (r, u) is near a kink (forward and
// backward differences disagree), in which case nothing is checked.
using Residual =
    std::function<void(const Vector2d&, const Vector2d&, Vector2d*, Matrix2d*, Matrix2d*)>;
bool check_jacobian(const Residual& phi, const Vector2d& r, const Vector2d& u) {
  Vector2d value;
  Matrix2d a, b;
  phi(r, u, &value, &a, &b);
  const double step = 1e-7;
  for (int k = 0; k < 4; ++k) {
    Vector2d dr = Vector2d::Zero(), du = Vector2d::Zero();
    (k < 2 ? dr : du)(k % 2) = step;
    Vector2d plus, minus;
    Matrix2d unused_a, unused_b;
    phi(r + dr, u + du, &plus, &unused_a, &unused_b);
    phi(r - dr, u - du, &minus, &unused_a, &unused_b);
    const Vector2d forward = (plus - value) / step, backward = (value - minus) / step;
    if ((forward - backward).norm() > 1e-4 * (1.0 + forward.norm())) return false;
  }
  for (int k = 0; k < 4; ++k) {
    Vector2d dr = Vector2d::Zero(), du = Vector2d::Zero();
    (k < 2 ? dr : du)(k % 2) = step;
    Vector2d plus, minus;
    Matrix2d unused_a, unused_b;
    phi(r + dr, u + du, &plus, &unused_a, &unused_b);
    phi(r - dr, u - du, &minus, &unused_a, &unused_b);
    const Vector2d central = (plus - minus) / (2.0 * step);
    const Vector2d analytic = k < 2 ? Vector2d(a.col(k % 2)) : Vector2d(b.col(k % 2));
    INFO("column " << k << " r " << r.transpose() << " u " << u.transpose());
    CHECK((central - analytic).norm() <= 1e-6 * (1.0 + analytic.norm()));
  }
  return true;
}

// A random bond state of unit scales (h S β² C τ ~ 1, so that spring and W are comparable).
CohesiveBondStep random_step(std::mt19937& generator, double adhesion) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  CohesiveBondStep step;
  step.adhesion = adhesion;
  step.area = 1.0 + 0.5 * uniform(generator);
  step.predicted_jump = Vector2d(uniform(generator), uniform(generator));
  step.time_step = 1.0;
  step.jump_rate = 0.5 + 0.4 * uniform(generator);
  return step;
}

Matrix2d random_delassus(std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix2d f;
  f << uniform(generator), uniform(generator), uniform(generator), uniform(generator);
  return f * f.transpose() + 0.05 * Matrix2d::Identity();
}

}  // namespace

TEST_CASE("cohesive zone parameters are validated by name", "[czm]") {
  CohesiveZoneParameters p = unit_parameters();
  REQUIRE_NOTHROW(p.validate());
  p.normal_stiffness = 0.0;
  CHECK_THROWS_WITH(p.validate(),
                    Catch::Contains("normal_stiffness = 0") && Catch::Contains("> 0"));
  p = unit_parameters();
  p.viscosity = -1.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("viscosity = -1"));
  p = unit_parameters();
  p.breaking_adhesion = 1.0;
  CHECK_THROWS_WITH(p.validate(),
                    Catch::Contains("breaking_adhesion") && Catch::Contains("[0, 1)"));
  p = unit_parameters();
  p.decohesion_energy = std::nan("");
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
  CohesiveBondStep step;
  step.area = 1.0;
  step.time_step = 1.0;
  step.adhesion = 1.5;
  CHECK_THROWS_WITH(CohesiveZoneLaw2D(unit_parameters(), step), Catch::Contains("adhesion = 1.5"));
  step.adhesion = 1.0;
  step.area = 0.0;
  CHECK_THROWS_WITH(CohesiveZoneLaw2D(unit_parameters(), step), Catch::Contains("area = 0"));
  step.area = 1.0;
  const CohesiveZoneLaw2D law(unit_parameters(0.3), step);
  CHECK(law.name() == "cohesive_zone_2d");
  CHECK_NOTHROW(law.check_friction_coefficient(0.3));
  CHECK_THROWS_WITH(law.check_friction_coefficient(0.5), Catch::Contains("friction = 0.3"));
  CHECK_THROWS_AS(law.check_friction_coefficient(-1.0), std::invalid_argument);
  CHECK(law.lcp_form(0.3).has_value());  // exact: tests/test_cohesive_zone_lcp.cpp
}

TEST_CASE("cohesive zone local solve is exact on every branch", "[czm]") {
  std::mt19937 generator(2014);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int tension = 0, compression = 0, sliding = 0, spring_only = 0, broken = 0, inactive_spring = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double mu = trial % 4 == 0 ? 0.0 : 0.6 * (1.0 + uniform(generator));
    const double adhesion =
        trial % 7 == 0 ? 0.0 : (trial % 2 ? 1.0 : 0.5 + 0.4 * uniform(generator));
    const CohesiveZoneLaw2D law(unit_parameters(mu), random_step(generator, adhesion));
    const Matrix2d w = random_delassus(generator);
    const Vector2d q(2.0 * uniform(generator), 2.0 * uniform(generator));
    const RowMajor2d block = w;
    Vector2d r = Vector2d::Zero();
    const LocalSolveResult result = law.solve_local(block.data(), q.data(), mu, r.data());
    INFO("trial " << trial << " q " << q.transpose() << " mu " << mu << " beta " << adhesion);
    REQUIRE(result.converged);
    const double residual = relative_residual(law, w, q, r, mu);
    CHECK(residual <= 1e-12);
    // Away from the answer the residual is not zero.
    const Vector2d perturbed = r + Vector2d(1e-3, -1e-3);
    CHECK(relative_residual(law, w, q, perturbed, mu) > 1e-7);
    const Vector2d u = w * r + q;
    const Vector2d spring = law.cohesive_impulse(u);
    const Vector2d s = r - spring;
    if (adhesion == 0.0) {
      // β = 0: plain Signorini–Coulomb, the same answer.
      const SignoriniCoulomb2D signorini;
      Vector2d plain = Vector2d::Zero();
      signorini.solve_local(block.data(), q.data(), mu, plain.data());
      CHECK((plain - r).norm() <= 1e-12 * (1.0 + r.norm()));
      ++broken;
      continue;
    }
    if (law.jump_at_end(u)(0) <= 0.0) ++inactive_spring;
    if (r(0) < 0.0) ++tension;
    if (s(0) > 0.0) ++compression;
    if (result.status == ContactStatus::sliding) ++sliding;
    if (s.isZero(0.0) && !spring.isZero(0.0)) ++spring_only;
  }
  INFO("tension " << tension << " compression " << compression << " sliding " << sliding
                  << " spring only " << spring_only << " beta=0 " << broken << " spring inactive "
                  << inactive_spring);
  CHECK(tension > 100);
  CHECK(compression > 100);
  CHECK(sliding > 100);
  CHECK(spring_only > 100);
  CHECK(broken > 100);
  CHECK(inactive_spring > 100);
}

TEST_CASE("cohesive zone Alart-Curnier and Fischer-Burmeister Jacobians match differences",
          "[czm]") {
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int checked_ac = 0, checked_fb = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double mu = trial % 3 == 0 ? 0.0 : 0.5 + 0.3 * uniform(generator);
    const auto law =
        std::make_shared<CohesiveZoneLaw2D>(unit_parameters(mu), random_step(generator, 0.8));
    const Vector2d r(uniform(generator), uniform(generator));
    const Vector2d u(uniform(generator), uniform(generator));
    const double rho[2] = {0.7, 1.3};
    const Residual ac = [&](const Vector2d& rr, const Vector2d& uu, Vector2d* phi, Matrix2d* a,
                            Matrix2d* b) {
      RowMajor2d ja, jb;
      law->alart_curnier(rr.data(), uu.data(), mu, rho, phi->data(), ja.data(), jb.data());
      *a = ja;
      *b = jb;
    };
    const Residual fb = [&](const Vector2d& rr, const Vector2d& uu, Vector2d* phi, Matrix2d* a,
                            Matrix2d* b) {
      RowMajor2d ja, jb;
      law->fischer_burmeister(rr.data(), uu.data(), mu, phi->data(), ja.data(), jb.data());
      *a = ja;
      *b = jb;
    };
    if (check_jacobian(ac, r, u)) ++checked_ac;
    if (check_jacobian(fb, r, u)) ++checked_fb;
  }
  // Kinks are a set of measure zero: nearly every sample is checked.
  CHECK(checked_ac > 300);
  CHECK(checked_fb > 300);
  // Both residuals vanish at a local solution.
  std::mt19937 again(9);
  for (int trial = 0; trial < 200; ++trial) {
    const double mu = 0.4;
    const CohesiveZoneLaw2D law(unit_parameters(mu), random_step(again, 1.0));
    const Matrix2d w = random_delassus(again);
    const Vector2d q(2.0 * uniform(again), 2.0 * uniform(again));
    const RowMajor2d block = w;
    Vector2d r = Vector2d::Zero();
    REQUIRE(law.solve_local(block.data(), q.data(), mu, r.data()).converged);
    const Vector2d u = w * r + q;
    const double rho[2] = {1.0, 1.0};
    Vector2d phi;
    RowMajor2d ja, jb;
    law.alart_curnier(r.data(), u.data(), mu, rho, phi.data(), ja.data(), jb.data());
    CHECK(phi.norm() <= 1e-11 * (1.0 + r.norm()));
    law.fischer_burmeister(r.data(), u.data(), mu, phi.data(), ja.data(), jb.data());
    CHECK(phi.norm() <= 1e-7 * (1.0 + r.norm()));
  }
}

TEST_CASE("updated_adhesion is rate independent or viscous, irreversible and cut off", "[czm]") {
  CohesiveZoneParameters p = unit_parameters();  // C_n = 2, C_t = 1.5, w = 1
  p.breaking_adhesion = 0.0;
  const double h = 0.1;
  // Y = C_n δ_n² = 0.5 ≤ w: undamaged.
  CHECK(updated_adhesion(p, 1.0, Vector2d(0.5, 0.0), h) == 1.0);
  // Y = 2·1 + 1.5·1 = 3.5: β = w / Y.
  CHECK(updated_adhesion(p, 1.0, Vector2d(1.0, 1.0), h) == Approx(1.0 / 3.5).epsilon(1e-15));
  // Compression does not damage (⟨δ_n⟩₊).
  CHECK(updated_adhesion(p, 0.7, Vector2d(-10.0, 0.0), h) == 0.7);
  // Irreversible: a smaller jump after damage leaves β where it was; Y = 0 too.
  const double damaged = updated_adhesion(p, 1.0, Vector2d(2.0, 0.0), h);  // w / 8
  CHECK(damaged == Approx(0.125));
  CHECK(updated_adhesion(p, damaged, Vector2d(0.1, 0.0), h) == damaged);
  CHECK(updated_adhesion(p, damaged, Vector2d::Zero(), h) == damaged);
  // Monotone along an opening–closing–reopening path.
  double beta = 1.0;
  for (int k = 0; k <= 300; ++k) {
    const double opening =
        k < 100 ? 0.02 * k : (k < 200 ? 2.0 - 0.015 * (k - 100) : 0.03 * (k - 200) - 0.5);
    const double next = updated_adhesion(p, beta, Vector2d(opening, 0.2 * opening), h);
    CHECK(next <= beta);
    beta = next;
  }
  // Viscous: backward Euler b (β − β_old) = h (w − β Y) when it damages.
  p.viscosity = 0.5;
  const double y = 2.0 * 4.0;  // δ_n = 2
  CHECK(updated_adhesion(p, 1.0, Vector2d(2.0, 0.0), h) ==
        Approx((0.5 * 1.0 + h * 1.0) / (0.5 + h * y)).epsilon(1e-15));
  CHECK(updated_adhesion(p, 1.0, Vector2d(2.0, 0.0), h) > 0.125);  // slower than b = 0
  CHECK(updated_adhesion(p, 0.9, Vector2d(0.5, 0.0), h) == 0.9);   // β Y < w: no change
  // b → 0 tends to the rate-independent value.
  p.viscosity = 1e-12;
  CHECK(updated_adhesion(p, 1.0, Vector2d(2.0, 0.0), h) == Approx(0.125).epsilon(1e-9));
  // Cut-off: below breaking_adhesion, exactly 0.
  p.viscosity = 0.0;
  p.breaking_adhesion = 0.2;
  CHECK(updated_adhesion(p, 1.0, Vector2d(2.0, 0.0), h) == 0.0);
  CHECK(updated_adhesion(p, 1.0, Vector2d(1.5, 0.0), h) == Approx(1.0 / 4.5));
  CHECK(updated_adhesion(p, 0.0, Vector2d(0.0, 0.0), h) == 0.0);
  CHECK_THROWS_WITH(updated_adhesion(p, 1.5, Vector2d::Zero(), h),
                    Catch::Contains("adhesion_old = 1.5"));
  CHECK_THROWS_WITH(updated_adhesion(p, 1.0, Vector2d::Zero(), 0.0),
                    Catch::Contains("time_step = 0"));
}

namespace {

// One bond of area S driven at an imposed relative velocity (law level: W = 0, so u = q), with
// θ = 1 (δ_predicted = δ, jump_rate = h) and, as a stepper would, the free velocity shifted by
// the open gap g⁺/h (g = δ_n: the bond formed at zero gap) and δ_predicted by −g⁺ to keep δ_end
// the true jump. Records the traction, the work −r·u_true and β.
struct BondRun {
  std::vector<Vector2d> jump, traction;
  std::vector<double> adhesion;
  double work = 0.0;
  int local_failures = 0;  // local solves that did not meet their tolerance
  double peak_norm = 0.0;
  Vector2d jump_at_peak = Vector2d::Zero();
};

constexpr double kArea = 3.75e-10;  // m²: 0.375 µm × 1 mm depth

CohesiveZoneParameters physical_parameters() {
  CohesiveZoneParameters p;
  p.normal_stiffness = 1e16;      // Pa/m
  p.tangential_stiffness = 1e16;  // C_t = C_n (paper)
  p.decohesion_energy = 1.0;      // J/m² → δ_c = 10 nm, peak 100 MPa
  p.breaking_adhesion = 1e-4;     // tail beyond the cut-off: β_c w / 2 = 5e-5 w
  return p;
}

// Drives the bond with the velocity velocity_of(step) until it breaks or max_steps pass.
BondRun drive_bond(const CohesiveZoneParameters& p, double h,
                   const std::function<Vector2d(int, const Vector2d&)>& velocity_of, int max_steps,
                   double adhesion = 1.0, Vector2d jump = Vector2d::Zero()) {
  BondRun run;
  const RowMajor2d zero = RowMajor2d::Zero();
  for (int k = 0; k < max_steps && adhesion > 0.0; ++k) {
    const Vector2d velocity = velocity_of(k, jump);
    const double gap_shift = std::max(jump(0), 0.0);
    CohesiveBondStep step;
    step.adhesion = adhesion;
    step.area = kArea;
    step.time_step = h;
    step.jump_rate = h;
    step.predicted_jump = jump - Vector2d(gap_shift, 0.0);
    const CohesiveZoneLaw2D law(p, step);
    const Vector2d q = velocity + Vector2d(gap_shift / h, 0.0);
    Vector2d r = Vector2d::Zero();
    const LocalSolveResult local = law.solve_local(zero.data(), q.data(), p.friction, r.data());
    if (!local.converged) ++run.local_failures;
    jump = law.jump_at_end(q);
    const Vector2d traction = r / (h * kArea);  // the bond's traction, cohesive_traction()
    run.work += -r.dot(velocity);
    run.jump.push_back(jump);
    run.traction.push_back(traction);
    if (traction.norm() > run.peak_norm) {
      run.peak_norm = traction.norm();
      run.jump_at_peak = jump;
    }
    adhesion = updated_adhesion(p, adhesion, jump, h);
    run.adhesion.push_back(adhesion);
  }
  return run;
}

// Opening along `direction` (unit) at speed V with h V = δ_c · ratio.
BondRun open_bond(const CohesiveZoneParameters& p, const Vector2d& direction, double ratio) {
  const double stiffness = direction(0) != 0.0 ? p.normal_stiffness : p.tangential_stiffness;
  const double critical = std::sqrt(p.decohesion_energy / stiffness);
  const double speed = 1.0;  // m/s
  const double h = ratio * critical / speed;
  const int steps = static_cast<int>(2.0 / std::sqrt(p.breaking_adhesion) / ratio) + 10;
  return drive_bond(
      p, h, [&](int, const Vector2d&) { return Vector2d(speed * direction); }, steps);
}

void check_curve(const CohesiveZoneParameters& p, const BondRun& run, double stiffness,
                 const Vector2d& direction) {
  const double w = p.decohesion_energy;
  const double peak = std::sqrt(w * stiffness), critical = std::sqrt(w / stiffness);
  CHECK(run.local_failures == 0);
  REQUIRE(run.adhesion.back() == 0.0);  // broken, exactly
  CHECK(std::abs(run.peak_norm / peak - 1.0) <= 0.01);
  CHECK(std::abs(run.jump_at_peak.norm() / critical - 1.0) <= 0.01);
  // Softening branch: w² / (C δ³), checked from 1.5 δ_c on.
  int softening = 0;
  double worst = 0.0, worst_alignment = 0.0;
  for (std::size_t k = 0; k < run.jump.size(); ++k) {
    const double opening = run.jump[k].norm();
    if (opening < 1.5 * critical || run.adhesion[k] == 0.0) continue;
    const double expected = w * w / (stiffness * opening * opening * opening);
    worst = std::max(worst, std::abs(run.traction[k].norm() / expected - 1.0));
    // The traction opposes the opening: its cosine with −direction is 1.
    worst_alignment = std::max(
        worst_alignment, std::abs(1.0 + run.traction[k].dot(direction) / run.traction[k].norm()));
    ++softening;
  }
  CHECK(softening > 100);
  CHECK(worst <= 0.01);
  CHECK(worst_alignment <= 1e-12);
  // Work to full separation = dissipated energy (nothing stored once β = 0) = w S.
  CHECK(std::abs(run.work / (w * kArea) - 1.0) <= 0.01);
}

}  // namespace

TEST_CASE("single bond opened at constant velocity gives the peak, the softening and w S",
          "[czm]") {
  const CohesiveZoneParameters p = physical_parameters();
  // Default: h V = δ_c / 1000 (h = 1e-11 s at V = 1 m/s here).
  constexpr double kDefaultRatio = 1e-3;
  SECTION("pure opening (C_n)") {
    check_curve(p, open_bond(p, Vector2d(1.0, 0.0), kDefaultRatio), p.normal_stiffness,
                Vector2d(1.0, 0.0));
  }
  SECTION("pure shear (C_t)") {
    CohesiveZoneParameters shear = p;
    shear.tangential_stiffness = 4e16;  // distinct from C_n, so C_t is the one that acts
    check_curve(shear, open_bond(shear, Vector2d(0.0, 1.0), kDefaultRatio),
                shear.tangential_stiffness, Vector2d(0.0, 1.0));
  }
  SECTION("mixed path at 30 degrees (C_t = C_n: the radial curve)") {
    const Vector2d direction(std::cos(M_PI / 6.0), std::sin(M_PI / 6.0));
    check_curve(p, open_bond(p, direction, kDefaultRatio), p.normal_stiffness, direction);
  }
  SECTION("energy error converges as h -> 0") {
    std::printf("CZM single-bond opening, w S = %.6e J\n", p.decohesion_energy * kArea);
    std::printf("%12s %12s %14s %14s %14s\n", "hV/delta_c", "h (s)", "energy error", "peak error",
                "opening error");
    double previous = 1.0;
    for (const double ratio : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3}) {
      const BondRun run = open_bond(p, Vector2d(1.0, 0.0), ratio);
      const double error = std::abs(run.work / (p.decohesion_energy * kArea) - 1.0);
      const double peak_error = std::abs(run.peak_norm / peak_normal_traction(p) - 1.0);
      const double opening_error = std::abs(run.jump_at_peak(0) / critical_normal_opening(p) - 1.0);
      std::printf("%12.0e %12.3e %14.3e %14.3e %14.3e\n", ratio, ratio * critical_normal_opening(p),
                  error, peak_error, opening_error);
      CHECK(error < previous);
      previous = error;
    }
    CHECK(previous <= 0.01);
  }
}

TEST_CASE("unloading after partial damage is elastic with stiffness beta^2 C", "[czm]") {
  const CohesiveZoneParameters p = physical_parameters();
  const double critical = critical_normal_opening(p);
  const double h = 1e-3 * critical;  // V = 1 m/s
  // Open to 2 δ_c (β = w / (C_n 4 δ_c²) = 1/4), close to 0.2 δ_c, reopen to 3 δ_c.
  int phase = 0;
  const auto path = [&](int, const Vector2d& jump) {
    if (phase == 0 && jump(0) >= 2.0 * critical - 1e-3 * h) phase = 1;
    if (phase == 1 && jump(0) <= 0.2 * critical + 1e-3 * h) phase = 2;
    return Vector2d(phase == 1 ? -1.0 : 1.0, 0.0);
  };
  const BondRun run = drive_bond(p, h, path, 7000);
  REQUIRE(run.jump.size() == 7000);
  CHECK(run.local_failures == 0);
  double beta = 1.0;
  int elastic_steps = 0, increases = 0, damaged_while_closing = 0;
  double worst_stiffness = 0.0;
  for (std::size_t k = 0; k < run.jump.size(); ++k) {
    const double beta_before = beta;  // frozen during step k
    beta = run.adhesion[k];
    if (beta > beta_before) ++increases;
    const double opening = run.jump[k](0);
    if (k > 0 && opening < run.jump[k - 1](0)) {  // closing
      // Elastic: traction = −β² C_n δ with the damaged β, and no further damage.
      if (beta != beta_before) ++damaged_while_closing;
      const double stiffness = -run.traction[k](0) / opening;
      worst_stiffness =
          std::max(worst_stiffness,
                   std::abs(stiffness / (beta_before * beta_before * p.normal_stiffness) - 1.0));
      ++elastic_steps;
    }
  }
  CHECK(increases == 0);  // β never increases
  CHECK(damaged_while_closing == 0);
  CHECK(elastic_steps > 1000);
  CHECK(worst_stiffness <= 1e-12);
  CHECK(run.adhesion[2000] == Approx(0.25).epsilon(2e-3));  // after the first opening
  // Reloading is elastic up to the previous maximum 2 δ_c, then damage resumes: at the end,
  // beyond 3 δ_c, β = w / (C_n δ²) again.
  CHECK(run.jump.back()(0) > 2.9 * critical);
  const double last = run.jump.back()(0);
  CHECK(run.adhesion.back() ==
        Approx(p.decohesion_energy / (p.normal_stiffness * last * last)).epsilon(1e-12));
}

namespace {

struct StrategyRun {
  SolveSummary summary;
  Eigen::VectorXd r;
};

StrategyRun solve_with(const std::string& type, const ContactProblem& problem) {
  ContactSolver solver;
  solver.set_type(type);
  solver.set_from_options();  // -cs_nsn_formulation below
  solver.set_tolerance(1e-10);
  solver.set_max_iterations(20000);
  OwnedVec impulse = create_impulse_vector(problem);
  SolveSummary summary = solver.solve(problem, impulse);
  return {std::move(summary), testing::values_of(impulse)};
}

// Six (or the first `contacts` of them) 2D contacts on a random coupled SPD W:
// Signorini–Coulomb, bonds in several states (β = 1, β = 0.6 with friction, β = 0), so tension,
// compression and sliding all occur.
ContactProblem czm_problem(unsigned seed, int contacts = 6) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int m = 2 * contacts;
  Eigen::MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  const Eigen::MatrixXd w = factor * factor.transpose() / m + 0.5 * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd q(m);
  for (int i = 0; i < m; ++i) q(i) = uniform(generator);
  std::vector<double> friction = {0.3, 0.0, 0.2, 0.0, 0.2, 0.3};
  friction.resize(contacts);
  ContactProblem problem = testing::dense_problem(2, w, q, friction);
  LawTable laws = {ContactProblem::signorini_coulomb(2)};
  std::vector<int> index = {0};
  for (int alpha = 1; alpha < contacts; ++alpha) {
    const double adhesion = alpha == 3 ? 0.0 : (alpha % 2 ? 1.0 : 0.6);
    laws.push_back(std::make_shared<CohesiveZoneLaw2D>(unit_parameters(friction[alpha]),
                                                       random_step(generator, adhesion)));
    index.push_back(alpha);
  }
  problem.set_laws(std::move(laws), std::move(index));
  return problem;
}

}  // namespace

TEST_CASE("strategies on a small problem with cohesive zone laws", "[czm][czm_lcp]") {
  bool tensile = false;
  for (const unsigned seed : {1u, 2u, 3u}) {
    const ContactProblem problem = czm_problem(seed);
    REQUIRE_NOTHROW(problem.validate());
    const StrategyRun nsgs = solve_with("nsgs", problem);
    INFO("seed " << seed << " nsgs: " << nsgs.summary.brief_report());
    REQUIRE(nsgs.summary.converged());
    CHECK(nsgs.summary.error <= 1e-10);
    for (int alpha = 1; alpha < 6; ++alpha) tensile = tensile || nsgs.r(2 * alpha) < 0.0;
    for (const std::string type : {"nsn", "prox"}) {
      const StrategyRun run = solve_with(type, problem);
      INFO(type << ": " << run.summary.brief_report());
      CHECK(run.summary.converged());
      CHECK(run.summary.error <= 1e-10);
      CHECK((run.r - nsgs.r).norm() <= 1e-7 * std::max(1.0, nsgs.r.norm()));
    }
    {  // Newton on the Fischer–Burmeister residual (its Jacobian by the chain rule)
      const testing::ScopedOption formulation("-cs_nsn_formulation", "fb");
      const StrategyRun run = solve_with("nsn", problem);
      INFO("nsn fb: " << run.summary.brief_report());
      CHECK(run.summary.converged());
      CHECK((run.r - nsgs.r).norm() <= 1e-7 * std::max(1.0, nsgs.r.norm()));
    }
    // Through the CZM's exact LCP form (laws/cohesive_zone_law.hpp): Lemke, SNES VI and Tao
    // (ssils) on the 26-unknown LCP of the six contacts. VI with vinewtonssls: the default
    // vinewtonrsls (scaled) stops on seed 1 with DIVERGED_LINE_SEARCH after one iteration at
    // framework error 1.07 (friction makes M non-monotone; unscaled, or with a basic line search,
    // it converges).
    {
      const testing::ScopedOption vi_form("-cs_vi_form", "lcp");
      const testing::ScopedOption vi_type("-cs_vi_snes_type", "vinewtonssls");
      const testing::ScopedOption tao_form("-cs_tao_form", "lcp");
      REQUIRE(contact_problem_as_lcp(problem).lcp.size() == 26);
      for (const std::string type : {"lemke", "vi", "tao"}) {
        const StrategyRun run = solve_with(type, problem);
        INFO(type << ": " << run.summary.brief_report() << ": " << run.summary.message);
        CHECK(run.summary.converged());
        CHECK(run.summary.error <= 1e-10);
        CHECK((run.r - nsgs.r).norm() <= 1e-7 * std::max(1.0, nsgs.r.norm()));
      }
    }
    // Enumeration on the first four contacts (3 + 4 + 6 + 1 = 14 unknowns, 2^14 bases).
    {
      const ContactProblem small = czm_problem(seed, 4);
      REQUIRE(contact_problem_as_lcp(small).lcp.size() == 14);
      const StrategyRun reference = solve_with("nsgs", small);
      REQUIRE(reference.summary.converged());
      for (const std::string type : {"enum", "lemke"}) {
        const StrategyRun run = solve_with(type, small);
        INFO(type << " on 4 contacts: " << run.summary.brief_report() << ": "
                  << run.summary.message);
        CHECK(run.summary.converged());
        CHECK(run.summary.error <= 1e-10);
        CHECK((run.r - reference.r).norm() <= 1e-7 * std::max(1.0, reference.r.norm()));
      }
    }
    // The (r_n, s) box form is Signorini–Coulomb's only: refused, pointing to the lcp form.
    {
      const testing::ScopedOption vi_form("-cs_vi_form", "box");
      const testing::ScopedOption tao_form("-cs_tao_form", "box");
      for (const std::string type : {"vi", "tao"}) {
        INFO(type);
        ContactSolver solver;
        solver.set_type(type);
        solver.set_from_options();
        OwnedVec impulse = create_impulse_vector(problem);
        CHECK_THROWS_WITH(solver.solve(problem, impulse),
                          Catch::Contains("cohesive_zone_2d") && Catch::Contains("form lcp"));
      }
    }
  }
  CHECK(tensile);  // some bond is in tension: the problems exercise the spring
  // A friction vector that disagrees with the law's parameter is refused by validate().
  ContactProblem problem = czm_problem(4);
  LawTable laws = {std::make_shared<CohesiveZoneLaw2D>(unit_parameters(0.5), [] {
    CohesiveBondStep step;
    step.area = 1.0;
    step.time_step = 1.0;
    return step;
  }())};
  problem.set_laws(std::move(laws), std::vector<int>(6, 0));
  CHECK_THROWS_WITH(problem.validate(), Catch::Contains("friction"));
}
