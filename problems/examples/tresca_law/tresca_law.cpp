// Example 2: a new interaction law in one file, and a problem solved with it by two strategies.
//
// What it shows: what a law must provide so that every strategy can use it, and how a program
// builds a contact problem of its own and checks the answer.
//   1. SignoriniTresca2D implements delassus::InteractionLaw (laws/interaction_law.hpp): the
//      one-contact solve that NSGS calls, the natural-map residual the framework's common
//      error is made of, and the Alart–Curnier and Fischer–Burmeister residuals with their
//      Jacobians that NSN runs Newton's method on;
//   2. a column of five discs on the ground, pushed sideways, gives W = H M⁻¹ Hᵀ and q = H v;
//   3. the problem's law table is replaced by the new law (ContactProblem::set_laws);
//   4. nsgs and nsn solve it; each answer is compared with the analytic solution.
// Exit status 0 only when both converge to it.
//
// The law: Signorini contact with Tresca friction, whose slip threshold g is given (an
// impulse, not μ r_n): Coulomb friction with the normal impulse frozen, the inner problem of
// fixed-point methods for Coulomb, and a law with a parameter of its own.
//   0 ≤ r_n ⊥ u_n ≥ 0,
//   |r_t| ≤ g,  r_t = −g sign(u_t) where u_t ≠ 0  (sticking, u_t = 0, inside).
// Both parts are projections onto intervals: r_n = P_[0,∞)(r_n − ρ u_n) and
// r_t = P_[−g,g](r_t − ρ u_t) for any ρ > 0.
//
// Run it: ./tresca_law   (options: -nsgs_cs_monitor, -nsn_cs_monitor, -nsn_cs_nsn_formulation fb)

#include "laws/interaction_law.hpp"
#include "solvers/contact_problem.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <petscsys.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// ---- The law ---------------------------------------------------------------------------------

// The Fischer–Burmeister function φ(a, b) = a + b − √(a² + b²), zero exactly when
// a ≥ 0, b ≥ 0, ab = 0, and its partial derivatives (at a = b = 0, the limit along a = b).
struct FischerBurmeister {
  double value, by_a, by_b;
};

FischerBurmeister scalar_fischer_burmeister(double a, double b) {
  const double norm = std::hypot(a, b);
  if (norm == 0.0) return {0.0, 1.0 - M_SQRT1_2, 1.0 - M_SQRT1_2};
  return {a + b - norm, 1.0 - a / norm, 1.0 - b / norm};
}

class SignoriniTresca2D final : public delassus::InteractionLaw {
 public:
  explicit SignoriniTresca2D(double threshold) : InteractionLaw(2), threshold_(threshold) {
    if (!(threshold >= 0.0) || !std::isfinite(threshold))
      throw std::invalid_argument("Tresca threshold g = " + std::to_string(threshold) +
                                  " is not allowed; must be finite and >= 0");
  }
  std::string_view name() const override { return "signorini_tresca_2d"; }
  // μ is not read: the friction bound is g. The base class checks μ ≥ 0.

 protected:
  // Projected Gauss–Seidel on the two components of the block: each step is the exact
  // one-component solve, and for a symmetric positive definite W_αα the sweeps converge
  // (in one sweep when W_αα is diagonal, as in the problem below).
  delassus::LocalSolveResult do_solve_local(const double* delassus_block,
                                            const double* free_velocity, double /*mu*/,
                                            double* impulse) const override {
    const Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>> w(delassus_block);
    const Eigen::Map<const Eigen::Vector2d> q(free_velocity);
    Eigen::Map<Eigen::Vector2d> r(impulse);
    delassus::LocalSolveResult result;
    if (!(w(0, 0) > 0.0) || !(w(1, 1) > 0.0)) return {false, delassus::ContactStatus::separated, 0};
    for (result.iterations = 1; result.iterations <= kMaxSweeps; ++result.iterations) {
      r(0) = std::max(0.0, r(0) - (w.row(0).dot(r) + q(0)) / w(0, 0));
      r(1) = std::clamp(r(1) - (w.row(1).dot(r) + q(1)) / w(1, 1), -threshold_, threshold_);
      Eigen::Vector2d residual;
      const Eigen::Vector2d u = w * r + q;
      do_natural_map_residual(r.data(), u.data(), 0.0, residual.data());
      const double scale = std::max({1.0, q.lpNorm<Eigen::Infinity>(), threshold_});
      if (residual.lpNorm<Eigen::Infinity>() <= kLocalTolerance * scale) break;
    }
    result.converged = result.iterations <= kMaxSweeps;
    result.status = r(0) == 0.0                    ? delassus::ContactStatus::separated
                    : std::abs(r(1)) == threshold_ ? delassus::ContactStatus::sliding
                                                   : delassus::ContactStatus::sticking;
    return result;
  }

  // F = r − P(r − u) with ρ = 1: zero exactly at a solution of the law.
  void do_natural_map_residual(const double* r, const double* u, double /*mu*/,
                               double* residual) const override {
    residual[0] = r[0] - std::max(0.0, r[0] - u[0]);
    residual[1] = r[1] - std::clamp(r[1] - u[1], -threshold_, threshold_);
  }

  // φ = r − P(r − ρ u), component by component: the two are independent, so A and B are
  // diagonal, and on each branch one of them is the derivative.
  void do_alart_curnier(const double* r, const double* u, double /*mu*/, const double* rho,
                        double* residual, double* jacobian_impulse,
                        double* jacobian_velocity) const override {
    std::fill_n(jacobian_impulse, 4, 0.0);
    std::fill_n(jacobian_velocity, 4, 0.0);
    // Closed (r_n − ρ u_n > 0): φ_n = ρ_n u_n; else open: φ_n = r_n.
    const double normal_trial = r[0] - rho[0] * u[0];
    if (normal_trial > 0.0) {
      residual[0] = rho[0] * u[0];
      jacobian_velocity[0] = rho[0];
    } else {
      residual[0] = r[0];
      jacobian_impulse[0] = 1.0;
    }
    // Sticking (|r_t − ρ u_t| < g): φ_t = ρ_t u_t; else sliding: φ_t = r_t ∓ g.
    const double tangent_trial = r[1] - rho[1] * u[1];
    if (std::abs(tangent_trial) < threshold_) {
      residual[1] = rho[1] * u[1];
      jacobian_velocity[3] = rho[1];
    } else {
      residual[1] = r[1] - std::copysign(threshold_, tangent_trial);
      jacobian_impulse[3] = 1.0;
    }
  }

  // Normal: φ_FB(r_n, u_n). Tangential, the box −g ≤ r_t ≤ g with u_t ≥ 0 at −g, u_t ≤ 0 at g
  // and u_t = 0 inside: Billups' composition φ_FB(r_t + g, −φ_FB(g − r_t, −u_t)), zero exactly
  // there, and its Jacobian by the chain rule.
  void do_fischer_burmeister(const double* r, const double* u, double /*mu*/, double* residual,
                             double* jacobian_impulse, double* jacobian_velocity) const override {
    std::fill_n(jacobian_impulse, 4, 0.0);
    std::fill_n(jacobian_velocity, 4, 0.0);
    const FischerBurmeister normal = scalar_fischer_burmeister(r[0], u[0]);
    residual[0] = normal.value;
    jacobian_impulse[0] = normal.by_a;
    jacobian_velocity[0] = normal.by_b;
    const FischerBurmeister upper = scalar_fischer_burmeister(threshold_ - r[1], -u[1]);
    const FischerBurmeister lower = scalar_fischer_burmeister(r[1] + threshold_, -upper.value);
    residual[1] = lower.value;
    jacobian_impulse[3] = lower.by_a + lower.by_b * upper.by_a;
    jacobian_velocity[3] = lower.by_b * upper.by_b;
  }

 private:
  static constexpr int kMaxSweeps = 100;
  static constexpr double kLocalTolerance = 1e-14;
  double threshold_;  // g, the largest tangential impulse
};

// ---- The problem -----------------------------------------------------------------------------

// Five discs of mass m stacked on the ground, one time step h under gravity, all moving
// sideways at speed V. Contact k touches disc k and the one below it (the ground for k = 0);
// its relative velocity is u_k = v_k − v_{k−1}, normal (vertical) component first. With M the
// masses and H the contacts' map from disc velocities, W = H M⁻¹ Hᵀ and q = H v_free.
constexpr int kDiscs = 5;
constexpr double kMass = 1.0;             // m, kg
constexpr double kTimeStep = 0.01;        // h, s
constexpr double kGravity = 9.81;         // m/s²
constexpr double kSidewaysSpeed = 0.1;    // V, m/s
constexpr double kTrescaThreshold = 0.2;  // g, N·s per step: below kDiscs·m·V, so the base slides

struct ColumnProblem {
  delassus::ContactProblem problem;
  Eigen::VectorXd solution;  // the analytic r
};

// The analytic solution. Every disc comes to rest vertically: contact k carries the weight of
// the N − k discs above it, r_n,k = (N − k) m h g₀. Stopping the column would take N m V > g,
// so the ground contact slides, r_t,0 = −g, and the column decelerates as one: each disc loses
// g/(N m) of speed, so contact k ≥ 1 carries r_t,k = −(N − k) g/N, inside [−g, g] (sticking).
Eigen::VectorXd analytic_impulse() {
  Eigen::VectorXd impulse(2 * kDiscs);
  for (int k = 0; k < kDiscs; ++k) {
    impulse(2 * k) = (kDiscs - k) * kMass * kTimeStep * kGravity;
    impulse(2 * k + 1) = -(kDiscs - k) * kTrescaThreshold / kDiscs;
  }
  return impulse;
}

ColumnProblem column_problem() {
  const int m = 2 * kDiscs;  // unknowns: (r_n, r_t) per contact; disc velocities (v_y, v_x)
  Eigen::MatrixXd contact_map = Eigen::MatrixXd::Zero(m, m);  // H
  for (int k = 0; k < kDiscs; ++k) {
    contact_map.block<2, 2>(2 * k, 2 * k) = Eigen::Matrix2d::Identity();
    if (k > 0) contact_map.block<2, 2>(2 * k, 2 * (k - 1)) = -Eigen::Matrix2d::Identity();
  }
  const Eigen::MatrixXd delassus = contact_map * contact_map.transpose() / kMass;
  Eigen::VectorXd free_disc_velocity(m);
  for (int i = 0; i < kDiscs; ++i)
    free_disc_velocity.segment<2>(2 * i) << -kTimeStep * kGravity, kSidewaysSpeed;
  const Eigen::VectorXd free_velocity = contact_map * free_disc_velocity;

  // W as a PETSc matrix of block size 2 (its non-zeros only), q as a PETSc vector.
  delassus::OwnedMat matrix;
  DELASSUS_PETSC(MatCreateSeqAIJ(PETSC_COMM_SELF, m, m, m, nullptr, matrix.receive()));
  DELASSUS_PETSC(MatSetBlockSize(matrix, 2));
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      if (delassus(i, j) != 0.0)
        DELASSUS_PETSC(MatSetValue(matrix, i, j, delassus(i, j), INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  delassus::OwnedVec q = delassus::vector_from_values(
      std::vector<double>(free_velocity.data(), free_velocity.data() + m), 2);

  // The constructor gives every contact Signorini–Coulomb (here with μ = 0); one law for all
  // contacts replaces it: a table of one law, and index 0 for each contact.
  delassus::ContactProblem problem(2, std::move(matrix), std::move(q),
                                   std::vector<double>(kDiscs, 0.0));
  problem.set_laws({std::make_shared<const SignoriniTresca2D>(kTrescaThreshold)},
                   std::vector<int>(kDiscs, 0));
  return {std::move(problem), analytic_impulse()};
}

// ---- Solving and checking --------------------------------------------------------------------

// Each strategy stops at this common error; its answer must then match the analytic r to
// kAgreement, relative to the largest entry (the common error bounds the distance to the
// solution up to W's conditioning).
constexpr double kTolerance = 1e-12;
constexpr double kAgreement = 1e-8;
constexpr int kBothAgree = 0;
constexpr int kFailed = 1;
constexpr int kWrongAnswer = 2;

// Solves with `type` (options prefix "<type>_", so -nsgs_cs_monitor reaches this one only) and
// says whether it converged to the analytic solution.
bool solve_and_check(const ColumnProblem& column, const std::string& type) {
  delassus::ContactSolver solver;
  solver.set_options_prefix(type + "_");
  solver.set_type(type);
  solver.set_tolerance(kTolerance);
  solver.set_from_options();
  delassus::OwnedVec impulse = delassus::create_impulse_vector(column.problem);
  const delassus::SolveSummary summary = solver.solve(column.problem, impulse);
  const std::vector<double> values = delassus::vector_values(impulse);
  const Eigen::Map<const Eigen::VectorXd> r(values.data(),
                                            static_cast<Eigen::Index>(values.size()));
  const double difference =
      (r - column.solution).lpNorm<Eigen::Infinity>() / column.solution.lpNorm<Eigen::Infinity>();
  const bool agrees = summary.usable() && difference <= kAgreement;
  std::printf("%s |r - r_exact|/|r_exact| = %.2e %s\n", summary.brief_report().c_str(), difference,
              agrees ? "ok" : "WRONG");
  return agrees;
}

int solve_column() {
  const ColumnProblem column = column_problem();
  std::printf(
      "%d discs on the ground, Tresca threshold %g: analytic r_t = %g at the ground (sliding)\n",
      kDiscs, kTrescaThreshold, column.solution(1));
  const bool nsgs_agrees = solve_and_check(column, "nsgs");
  const bool nsn_agrees = solve_and_check(column, "nsn");
  return nsgs_agrees && nsn_agrees ? kBothAgree : kWrongAnswer;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return kFailed;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  int status = kFailed;
  try {
    status = solve_column();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "tresca_law: error: %s\n", error.what());
  }
  PetscPopErrorHandler();
  PetscFinalize();
  return status;
}
