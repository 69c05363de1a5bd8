// The exact LCP form of the 2D cohesive zone law (laws/cohesive_zone_law.hpp, "LCP form") and
// the slack offset c of solvers/forms/contact_lcp.hpp that carries its predicted jump: law
// solutions map to LCP solutions and every LCP solution (all of them, by enumeration of the bases
// of a one-contact LCP) maps back to a law solution, on every branch of the law. The strategies
// that use the form (lemke, enum, vi, tao) are run on the multi-contact problem of
// tests/test_cohesive_zone_law.cpp.

#include "laws/cohesive_zone_law.hpp"
#include "problem_builders.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/forms/contact_lcp.hpp"
#include "solvers/forms/dense_lcp.hpp"

#include "law_checks.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace delassus;
using Eigen::Matrix2d;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using RowMajor2d = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

using delassus::testing::relative_residual;

namespace {

CohesiveZoneParameters parameters(double friction, double tangential_stiffness) {
  CohesiveZoneParameters p;
  p.normal_stiffness = 2.0;
  p.tangential_stiffness = tangential_stiffness;
  p.decohesion_energy = 1.0;
  p.friction = friction;
  p.breaking_adhesion = 1e-4;
  return p;
}

// Unit scales (h S β² C θh ~ 1: spring and W comparable, so every branch occurs).
CohesiveBondStep bond_step(std::mt19937& generator, double adhesion, double jump_rate) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  CohesiveBondStep step;
  step.adhesion = adhesion;
  step.area = 1.0 + 0.5 * uniform(generator);
  step.predicted_jump = Vector2d(uniform(generator), uniform(generator));
  step.time_step = 1.0;
  step.jump_rate = jump_rate;
  return step;
}

Matrix2d random_delassus(std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix2d f;
  f << uniform(generator), uniform(generator), uniform(generator), uniform(generator);
  return f * f.transpose() + 0.05 * Matrix2d::Identity();
}

// The one-contact LCP of the form: M = C W P + D, q̂ = C (q + W e) + c (contact_lcp.hpp).
struct LocalLcp {
  MatrixXd matrix;
  VectorXd constant;
};

LocalLcp local_lcp(const LcpForm& form, const Matrix2d& w, const Vector2d& q) {
  Vector2d shifted = q;
  if (form.impulse_offset.size() > 0) shifted += w * form.impulse_offset;
  LocalLcp lcp{form.slack_from_velocity * w * form.impulse_from_unknowns + form.slack_from_unknowns,
               form.slack_from_velocity * shifted};
  if (form.slack_offset.size() > 0) lcp.constant += form.slack_offset;
  return lcp;
}

Vector2d impulse_of(const LcpForm& form, const VectorXd& z) {
  Vector2d r = form.impulse_from_unknowns * z;
  if (form.impulse_offset.size() > 0) r += form.impulse_offset;
  return r;
}

// All solutions of a small LCP with a complementary basis: for every S, M_SS z_S = −q̂_S
// (full-pivot LU, kept only when consistent), z_S ≥ 0 and w_S̄ ≥ 0 up to `tolerance`.
std::vector<VectorXd> enumerate_solutions(const LocalLcp& lcp, double tolerance) {
  const int n = static_cast<int>(lcp.constant.size());
  std::vector<VectorXd> solutions;
  for (unsigned subset = 0; subset < (1u << n); ++subset) {
    std::vector<int> basic;
    for (int i = 0; i < n; ++i)
      if (subset & (1u << i)) basic.push_back(i);
    const int k = static_cast<int>(basic.size());
    VectorXd z = VectorXd::Zero(n);
    if (k > 0) {
      MatrixXd block(k, k);
      VectorXd right(k);
      for (int a = 0; a < k; ++a) {
        right(a) = -lcp.constant(basic[a]);
        for (int b = 0; b < k; ++b) block(a, b) = lcp.matrix(basic[a], basic[b]);
      }
      const Eigen::FullPivLU<MatrixXd> lu(block);
      const VectorXd local = lu.solve(right);
      if (!local.allFinite() || (block * local - right).norm() > tolerance * (1.0 + right.norm()))
        continue;
      for (int a = 0; a < k; ++a) z(basic[a]) = local(a);
    }
    const VectorXd slack = lcp.matrix * z + lcp.constant;
    if (z.minCoeff() >= -tolerance && slack.minCoeff() >= -tolerance) solutions.push_back(z);
  }
  return solutions;
}

// ‖min(z, w)‖∞ relative to the size of the terms of w: 0 exactly at a solution of the LCP.
double complementarity_error(const LocalLcp& lcp, const VectorXd& z) {
  const VectorXd slack = lcp.matrix * z + lcp.constant;
  const VectorXd terms = lcp.matrix.cwiseAbs() * z.cwiseAbs() + lcp.constant.cwiseAbs();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double scale = 1.0 + terms(i) + std::abs(z(i));
    worst = std::max(worst, std::abs(std::min(z(i), slack(i))) / scale);
  }
  return worst;
}

}  // namespace

TEST_CASE("the cohesive zone LCP form is the law both ways on every branch", "[czm_lcp]") {
  std::mt19937 generator(1999);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int tension = 0, compression = 0, sliding = 0, broken = 0, inactive_spring = 0, frozen = 0,
      no_tangential = 0, spring_only = 0, lcp_solutions = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double mu = trial % 4 == 0 ? 0.0 : 0.6 * (1.0 + uniform(generator));
    const double adhesion =
        trial % 7 == 0 ? 0.0 : (trial % 2 ? 1.0 : 0.5 + 0.4 * uniform(generator));
    const double tangential_stiffness = trial % 5 == 0 ? 0.0 : 1.5;
    const double jump_rate = trial % 11 == 0 ? 0.0 : 0.5 + 0.4 * uniform(generator);
    const CohesiveZoneLaw2D law(parameters(mu, tangential_stiffness),
                                bond_step(generator, adhesion, jump_rate));
    const Matrix2d w = random_delassus(generator);
    const Vector2d q(2.0 * uniform(generator), 2.0 * uniform(generator));
    INFO("trial " << trial << " q " << q.transpose() << " mu " << mu << " beta " << adhesion
                  << " Ct " << tangential_stiffness << " jump rate " << jump_rate);
    const auto form = law.lcp_form(mu);
    REQUIRE(form.has_value());
    // Unknowns (s_n, [σ, λ], [π], [η⁺, η⁻]) as the header lays out.
    const bool moving = adhesion > 0.0 && jump_rate > 0.0;
    const int expected =
        (mu > 0.0 ? 3 : 1) + (moving ? 1 : 0) + (moving && tangential_stiffness > 0.0 ? 2 : 0);
    REQUIRE(form->unknowns() == expected);
    REQUIRE(form->impulse_from_unknowns.rows() == 2);
    REQUIRE(form->slack_from_velocity.cols() == 2);
    REQUIRE(form->slack_offset.size() == expected);
    const LocalLcp lcp = local_lcp(*form, w, q);

    // Law → LCP: z built from the law's answer solves the LCP and gives back r.
    const RowMajor2d block = w;
    Vector2d r = Vector2d::Zero();
    const LocalSolveResult result = law.solve_local(block.data(), q.data(), mu, r.data());
    REQUIRE(result.converged);
    const Vector2d u = w * r + q;
    const Vector2d spring = law.cohesive_impulse(u);
    const Vector2d s = r - spring;
    VectorXd z = VectorXd::Zero(expected);
    z(0) = s(0);
    if (mu > 0.0) {
      z(1) = s(1) + mu * s(0);
      z(2) = std::max(-u(1), 0.0);
    }
    const int first_spring = mu > 0.0 ? 3 : 1;
    if (moving) {
      z(first_spring) = -spring(0);  // π = k_n ⟨δ_end,n⟩₊
      if (tangential_stiffness > 0.0) {
        z(first_spring + 1) = std::max(-spring(1), 0.0);  // η⁺ = ⟨k_t δ_end,t⟩₊
        z(first_spring + 2) = std::max(spring(1), 0.0);   // η⁻
      }
    }
    const double z_scale = 1.0 + z.lpNorm<Eigen::Infinity>();
    CHECK(z.minCoeff() >= -1e-12 * z_scale);
    const VectorXd slack = lcp.matrix * z + lcp.constant;
    const VectorXd terms = lcp.matrix.cwiseAbs() * z.cwiseAbs() + lcp.constant.cwiseAbs();
    for (int i = 0; i < expected; ++i) {
      INFO("row " << i << " z " << z(i) << " w " << slack(i));
      CHECK(slack(i) >= -1e-10 * (1.0 + terms(i)));
      CHECK(std::abs(z(i) * slack(i)) <= 1e-10 * (1.0 + terms(i)) * z_scale);
    }
    CHECK((impulse_of(*form, z) - r).norm() <= 1e-12 * (1.0 + r.norm()));
    // A wrong impulse's z is no solution of the LCP.
    {
      const Vector2d wrong = r + Vector2d(1e-3, -1e-3);
      const Vector2d wrong_u = w * wrong + q;
      const Vector2d wrong_s = wrong - law.cohesive_impulse(wrong_u);
      VectorXd wrong_z = z;
      wrong_z(0) = wrong_s(0);
      if (mu > 0.0) wrong_z(1) = wrong_s(1) + mu * wrong_s(0);
      CHECK(complementarity_error(lcp, wrong_z) > 1e-7);
    }

    // LCP → law: every solution of the one-contact LCP is a solution of the law.
    const std::vector<VectorXd> solutions = enumerate_solutions(lcp, 1e-11);
    CHECK(!solutions.empty());
    for (const VectorXd& solution : solutions) {
      CHECK(complementarity_error(lcp, solution) <= 1e-10);
      CHECK(relative_residual(law, w, q, impulse_of(*form, solution), mu) <= 1e-10);
      ++lcp_solutions;
    }

    if (adhesion == 0.0) {
      ++broken;
      continue;
    }
    if (!moving) ++frozen;
    if (tangential_stiffness == 0.0) ++no_tangential;
    if (law.jump_at_end(u)(0) <= 0.0) ++inactive_spring;
    if (r(0) < 0.0) ++tension;
    if (s(0) > 0.0) ++compression;
    if (result.status == ContactStatus::sliding) ++sliding;
    if (s.isZero(0.0) && !spring.isZero(0.0)) ++spring_only;
  }
  INFO("tension " << tension << " compression " << compression << " sliding " << sliding
                  << " spring only " << spring_only << " beta=0 " << broken << " spring inactive "
                  << inactive_spring << " jump rate 0 " << frozen << " Ct=0 " << no_tangential
                  << " LCP solutions " << lcp_solutions);
  CHECK(tension > 100);
  CHECK(compression > 100);
  CHECK(sliding > 100);
  CHECK(spring_only > 100);
  CHECK(broken > 100);
  CHECK(inactive_spring > 100);
  CHECK(frozen > 100);
  CHECK(no_tangential > 100);
  CHECK(lcp_solutions >= 3000);
}

TEST_CASE("the cohesive zone LCP form's reduced cases and symmetric frictionless M", "[czm_lcp]") {
  std::mt19937 generator(7);
  // β = 0 with friction is Signorini–Coulomb's own form.
  const CohesiveZoneLaw2D broken(parameters(0.4, 1.5), bond_step(generator, 0.0, 0.5));
  const auto form = broken.lcp_form(0.4);
  const auto reference = SignoriniCoulomb2D().lcp_form(0.4);
  REQUIRE(form);
  REQUIRE(reference);
  CHECK(form->impulse_from_unknowns == reference->impulse_from_unknowns);
  CHECK(form->slack_from_velocity == reference->slack_from_velocity);
  CHECK(form->slack_from_unknowns == reference->slack_from_unknowns);
  CHECK(form->impulse_offset.size() == 0);
  CHECK(form->slack_offset.isZero(0.0));

  // Jump rate 0: the spring is the constant impulse offset R_coh(δ_predicted).
  CohesiveBondStep step = bond_step(generator, 0.8, 0.0);
  step.predicted_jump = Vector2d(0.3, -0.2);
  const CohesiveZoneLaw2D frozen(parameters(0.0, 1.5), step);
  const auto frozen_form = frozen.lcp_form(0.0);
  REQUIRE(frozen_form);
  CHECK(frozen_form->unknowns() == 1);
  REQUIRE(frozen_form->impulse_offset.size() == 2);
  CHECK((frozen_form->impulse_offset - frozen.cohesive_impulse(Vector2d::Zero())).norm() <= 1e-15);
  CHECK(frozen_form->impulse_offset(0) < 0.0);

  // k θh underflowing to a denormal: 1/(k θh) is not finite, so no form rather than a wrong one,
  // and contact_lcp names the law.
  step = bond_step(generator, 1.0, 1e-160);
  step.area = 1e-160;
  const auto tiny = std::make_shared<CohesiveZoneLaw2D>(parameters(0.0, 1.5), step);
  CHECK_FALSE(tiny->lcp_form(0.0).has_value());
  {
    ContactProblem problem =
        testing::dense_problem(2, MatrixXd::Identity(2, 2), VectorXd::Ones(2), {0.0});
    problem.set_laws({tiny}, {0});
    CHECK_THROWS_WITH(contact_problem_as_lcp(problem),
                      Catch::Contains("contact 0") && Catch::Contains("cohesive_zone_2d"));
  }

  // Frictionless bonds on a coupled W: the global M = Pᵀ W P + D is symmetric positive
  // semidefinite (a convex QP), and contact_lcp's q̂ carries the slack offsets c.
  const int contacts = 3, m = 2 * contacts;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  const MatrixXd w = factor * factor.transpose() / m + 0.1 * MatrixXd::Identity(m, m);
  VectorXd q(m);
  for (int i = 0; i < m; ++i) q(i) = uniform(generator);
  ContactProblem problem = testing::dense_problem(2, w, q, std::vector<double>(contacts, 0.0));
  LawTable laws;
  std::vector<int> index;
  for (int alpha = 0; alpha < contacts; ++alpha) {
    laws.push_back(
        std::make_shared<CohesiveZoneLaw2D>(parameters(0.0, 1.5), bond_step(generator, 0.7, 0.6)));
    index.push_back(alpha);
  }
  problem.set_laws(laws, index);
  const ContactLcp global = contact_problem_as_lcp(problem);
  REQUIRE(global.lcp.size() == 4 * contacts);
  const DenseLcp dense = dense_lcp(global.lcp);
  CHECK((dense.matrix - dense.matrix.transpose()).norm() <= 1e-14 * dense.matrix.norm());
  const Eigen::SelfAdjointEigenSolver<MatrixXd> spectrum(dense.matrix);
  CHECK(spectrum.eigenvalues().minCoeff() >= -1e-12 * spectrum.eigenvalues().maxCoeff());
  // q̂_α = C_α q_α + c_α, block by block (no impulse offsets here).
  for (int alpha = 0; alpha < contacts; ++alpha) {
    const auto law_form = laws[alpha]->lcp_form(0.0);
    const VectorXd expected =
        law_form->slack_from_velocity * q.segment<2>(2 * alpha) + law_form->slack_offset;
    CHECK((dense.constant.segment<4>(4 * alpha) - expected).norm() <=
          1e-15 * (1.0 + expected.norm()));
    CHECK(!law_form->slack_offset.isZero(0.0));
  }
  // So Tao's bound-constrained QP types apply (they refuse a non-symmetric M), and agree with
  // NSGS; so does VI's default vinewtonrsls on this monotone LCP.
  const auto solve = [&](const std::string& type) {
    ContactSolver solver;
    solver.set_type(type);
    solver.set_from_options();
    solver.set_tolerance(1e-10);
    solver.set_max_iterations(5000);
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver.solve(problem, impulse);
    INFO(type << ": " << summary.brief_report() << ": " << summary.message);
    CHECK(summary.converged());
    CHECK(summary.error <= 1e-10);
    return testing::values_of(impulse);
  };
  const VectorXd nsgs = solve("nsgs");
  bool pulls = false;  // some bond is in tension: the normal spring is at work
  for (int alpha = 0; alpha < contacts; ++alpha) pulls = pulls || nsgs(2 * alpha) < 0.0;
  CHECK(pulls);
  const testing::ScopedOption form_option("-cs_tao_form", "lcp");
  for (const char* type : {"tron", "bqpip"}) {
    const testing::ScopedOption type_option("-cs_tao_tao_type", type);
    INFO("tao " << type);
    CHECK((solve("tao") - nsgs).norm() <= 1e-7 * std::max(1.0, nsgs.norm()));
  }
  CHECK((solve("vi") - nsgs).norm() <= 1e-7 * std::max(1.0, nsgs.norm()));
}

namespace {

// A Signorini–Coulomb law whose LCP form carries a slack offset of the wrong size, to check that
// contact_lcp refuses it rather than reading past its end.
class WrongSlackOffsetLaw final : public InteractionLaw {
 public:
  WrongSlackOffsetLaw() : InteractionLaw(2) {}
  std::string_view name() const override { return "wrong_slack_offset"; }

 protected:
  LocalSolveResult do_solve_local(const double* block, const double* q, double mu,
                                  double* r) const override {
    return inner_.solve_local(block, q, mu, r);
  }
  void do_natural_map_residual(const double* r, const double* u, double mu,
                               double* f) const override {
    inner_.natural_map_residual(r, u, mu, f);
  }
  void do_alart_curnier(const double* r, const double* u, double mu, const double* rho, double* f,
                        double* a, double* b) const override {
    inner_.alart_curnier(r, u, mu, rho, f, a, b);
  }
  void do_fischer_burmeister(const double* r, const double* u, double mu, double* f, double* a,
                             double* b) const override {
    inner_.fischer_burmeister(r, u, mu, f, a, b);
  }
  std::optional<LcpForm> do_lcp_form(double mu) const override {
    auto form = inner_.lcp_form(mu);
    form->slack_offset = VectorXd::Ones(2);  // 3 unknowns
    return form;
  }

 private:
  SignoriniCoulomb2D inner_;
};

}  // namespace

TEST_CASE("contact_lcp refuses a slack offset of the wrong size", "[czm_lcp]") {
  ContactProblem problem =
      testing::dense_problem(2, MatrixXd::Identity(2, 2), VectorXd::Ones(2), {0.3});
  problem.set_laws({std::make_shared<WrongSlackOffsetLaw>()}, {0});
  CHECK_THROWS_WITH(contact_problem_as_lcp(problem), Catch::Contains("wrong_slack_offset") &&
                                                         Catch::Contains("slack offset of 2") &&
                                                         Catch::Contains("must be empty or 3"));
}
