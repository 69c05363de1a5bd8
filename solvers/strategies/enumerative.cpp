// Enumeration of the complementary bases of LCP(M, q), the exact reference for tiny problems
// (Siconos numerics' lcp_enum does the same). For every subset S of {1..n}, the basis with
// z_S basic and w_{S̄} basic gives
//     M_SS z_S = −q_S,   z_S̄ = 0,   w_S̄ = M_S̄S z_S + q_S̄,   w_S = 0,
// and S is a solution when z_S ≥ −tol and w_S̄ ≥ −tol. A singular M_SS is solved by a full-pivot
// LU and kept only if the system is consistent. Every solution of an LCP with a nondegenerate
// basis is one of these 2ⁿ candidates, so "none" is a statement about M and q, not about the
// method — up to the sign tolerance. Cost 2ⁿ small LUs: guarded by -cs_enum_max_size.
//
// Subsets are visited in binary order (S = ∅ first: q ≥ 0 gives z = 0 at once); a candidate is
// returned as soon as its LCP error (the framework's formula) is ≤ -cs_tol, else the best one.
//
// Options: -cs_enum_max_size N (≤ 30), -cs_enum_sign_tol; -cs_max_it caps the bases examined.

#include "solvers/error.hpp"
#include "solvers/forms/dense_lcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace delassus {

namespace {

constexpr int largest_enumeration = 30;  // 2³⁰ bases is already hours of LU factorisations

// Fixed maximum sizes: the per-basis matrices live on the stack, no heap traffic per basis.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, largest_enumeration,
                                  largest_enumeration>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, largest_enumeration, 1>;

// One complementary basis at a time: z_S from M_SS z_S = −q_S, the rest of z zero.
class BasisCandidate {
 public:
  // For subset S (bit i set: z_i basic): true when z_S solves its system and z, w pass the sign
  // test within `tolerance`; then `candidate` holds z (negative rounding clipped to 0).
  bool solve(const DenseLcp& lcp, std::uint64_t subset, double tolerance,
             Eigen::VectorXd& candidate) {
    const int n = static_cast<int>(lcp.constant.size());
    size_ = 0;
    for (int i = 0; i < n; ++i)
      if (subset >> i & 1) members_[size_++] = i;
    block_.resize(size_, size_);
    right_.resize(size_);
    for (int a = 0; a < size_; ++a) {
      right_[a] = -lcp.constant[members_[a]];
      for (int b = 0; b < size_; ++b) block_(a, b) = lcp.matrix(members_[a], members_[b]);
    }
    if (size_ > 0) {
      factorisation_.compute(block_);
      solution_ = factorisation_.solve(right_);
      // A singular M_SS counts only if M_SS z_S = −q_S really holds.
      if (!solution_.allFinite() ||
          (block_ * solution_ - right_).norm() > tolerance * (1.0 + solution_.norm()))
        return false;
    } else {
      solution_.resize(0);
    }
    bool feasible = true;
    for (int a = 0; a < size_ && feasible; ++a) feasible = solution_[a] >= -tolerance;
    candidate.setZero();
    for (int a = 0; a < size_; ++a) candidate[members_[a]] = std::max(solution_[a], 0.0);
    for (int i = 0, a = 0; i < n && feasible; ++i) {
      if (a < size_ && members_[a] == i) {
        ++a;
        continue;
      }
      double slack = lcp.constant[i];
      for (int b = 0; b < size_; ++b) slack += lcp.matrix(i, members_[b]) * solution_[b];
      feasible = slack >= -tolerance;
    }
    return feasible;
  }

  // |S| of the last basis solved.
  int size() const { return size_; }

 private:
  int members_[largest_enumeration];
  int size_ = 0;
  SmallMatrix block_;
  SmallVector right_, solution_;
  Eigen::FullPivLU<SmallMatrix> factorisation_;
};

class EnumerativeStrategy final : public DenseLcpStrategy {
 public:
  EnumerativeStrategy() : DenseLcpStrategy(default_max_size) {}

  std::string_view type() const override { return "enum"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscCall(read_max_size(PetscOptionsObject,
                            "Largest LCP (unknowns) enumerated: 2^n bases, at most 30", "Enum"));
    PetscCall(PetscOptionsReal(option_name("sign_tol").c_str(),
                               "Accept z >= -tol (1 + |q|_inf) and w >= -tol (1 + |q|_inf)", "Enum",
                               sign_tolerance_, &sign_tolerance_, &flag));
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    check_max_size(largest_enumeration);
    if (!(sign_tolerance_ >= 0.0 && sign_tolerance_ < 1.0))
      throw Error("option " + option_name("sign_tol") + ": value " + format_value(sign_tolerance_) +
                  " is not allowed; must be in [0, 1)");
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "Enumeration of the 2^n complementary bases: up to %lld unknowns, "
                           "sign tolerance %g (1 + |q|_inf)\n",
                           static_cast<long long>(max_size()), sign_tolerance_);
  }

 private:
  // 2²⁰ ≈ 10⁶ bases, each a small LU.
  static constexpr PetscInt default_max_size = 20;

  StrategyOutcome solve_dense(const DenseLcp& lcp, Eigen::VectorXd& z,
                              SolveContext& context) const override {
    const int n = static_cast<int>(lcp.constant.size());
    const double tolerance =
        sign_tolerance_ * (1.0 + (n > 0 ? lcp.constant.cwiseAbs().maxCoeff() : 0.0));
    const std::uint64_t bases = std::uint64_t{1} << n;
    StrategyOutcome outcome;
    z.setZero(n);
    Eigen::VectorXd candidate(n);
    double best_error = std::numeric_limits<double>::infinity();
    std::uint64_t sign_feasible = 0;
    BasisCandidate basis;

    std::uint64_t examined = 0;
    for (std::uint64_t subset = 0; subset < bases; ++subset) {
      if (examined >= static_cast<std::uint64_t>(context.max_iterations())) {
        outcome.reason = ConvergedReason::diverged_max_it;
        outcome.message = "examined " + std::to_string(examined) + " of " + std::to_string(bases) +
                          " bases (the -cs_max_it budget)";
        break;
      }
      if (context.out_of_time()) {
        outcome.reason = ConvergedReason::diverged_max_time;
        outcome.message = "time budget spent after " + std::to_string(examined) + " of " +
                          std::to_string(bases) + " bases";
        break;
      }
      ++examined;
      if (!basis.solve(lcp, subset, tolerance, candidate)) continue;
      ++sign_feasible;
      const double error = dense_lcp_error(lcp, candidate);
      if (error < best_error) {
        best_error = error;
        z = candidate;
      }
      if (error <= context.tolerance()) {
        outcome.reason = ConvergedReason::converged_error_tol;
        outcome.message = "complementary basis " + std::to_string(examined) + " of " +
                          std::to_string(bases) + " (|S| = " + std::to_string(basis.size()) + ")";
        break;
      }
    }
    outcome.iterations = static_cast<int>(examined);
    if (outcome.reason != ConvergedReason::diverged_breakdown) return outcome;
    if (sign_feasible == 0)
      outcome.message = "no solution among 2^" + std::to_string(n) + " = " + std::to_string(bases) +
                        " complementary bases (sign tolerance " + format_value(tolerance) + ")";
    else
      outcome.message = std::to_string(sign_feasible) +
                        " bases pass the sign test but the best LCP error is " +
                        format_value(best_error);
    return outcome;
  }

  double sign_tolerance_ = 1e-10;
};

}  // namespace

extern const StrategyRegistration enum_strategy = {
    "enum", "enumeration of the 2^n complementary bases (tiny LCPs and 2D friction, exact)",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<EnumerativeStrategy>()); }};

}  // namespace delassus
