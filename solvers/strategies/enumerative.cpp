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

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace delassus {

namespace {

constexpr int largest_enumeration = 30;  // 2³⁰ bases is already hours of LU factorisations

std::string format_value(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Fixed maximum sizes: the per-basis matrices live on the stack, no heap traffic per basis.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, largest_enumeration,
                                  largest_enumeration>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, largest_enumeration, 1>;

class EnumerativeStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "enum"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscInt max_size = max_size_;
    PetscCall(PetscOptionsInt(option_name("max_size").c_str(),
                              "Largest LCP (unknowns) enumerated: 2^n bases, at most 30", "Enum",
                              max_size, &max_size, &flag));
    PetscCall(PetscOptionsReal(option_name("sign_tol").c_str(),
                               "Accept z >= -tol (1 + |q|_inf) and w >= -tol (1 + |q|_inf)", "Enum",
                               sign_tolerance_, &sign_tolerance_, &flag));
    max_size_ = max_size;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    if (max_size_ < 1 || max_size_ > largest_enumeration)
      throw Error("option " + option_name("max_size") + ": value " + std::to_string(max_size_) +
                  " is not allowed; must be in [1, " + std::to_string(largest_enumeration) + "]");
    if (!(sign_tolerance_ >= 0.0 && sign_tolerance_ < 1.0))
      throw Error("option " + option_name("sign_tol") + ": value " + format_value(sign_tolerance_) +
                  " is not allowed; must be in [0, 1)");
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "Enumeration of the 2^n complementary bases: up to %lld unknowns, "
                           "sign tolerance %g (1 + |q|_inf)\n",
                           static_cast<long long>(max_size_), sign_tolerance_);
  }

  bool solves_lcp() const override { return true; }

  StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns,
                            SolveContext& context) override {
    return solve_lcp_densely(problem, unknowns, context, max_size_, option_name("max_size"),
                             [this](const DenseLcp& lcp, Eigen::VectorXd& z, SolveContext& c) {
                               return enumerate(lcp, z, c);
                             });
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    return solve_contact_problem_densely(problem, impulse, context, max_size_,
                                         option_name("max_size"),
                                         [this](const DenseLcp& lcp, Eigen::VectorXd& z,
                                                SolveContext& c) { return enumerate(lcp, z, c); });
  }

 private:
  StrategyOutcome enumerate(const DenseLcp& lcp, Eigen::VectorXd& z, SolveContext& context) const {
    const int n = static_cast<int>(lcp.constant.size());
    const double tolerance =
        sign_tolerance_ * (1.0 + (n > 0 ? lcp.constant.cwiseAbs().maxCoeff() : 0.0));
    const std::uint64_t bases = std::uint64_t{1} << n;
    StrategyOutcome outcome;
    z.setZero(n);
    Eigen::VectorXd candidate(n);
    double best_error = std::numeric_limits<double>::infinity();
    std::uint64_t sign_feasible = 0;
    int members[largest_enumeration];
    SmallMatrix block;
    SmallVector right, solution;
    Eigen::FullPivLU<SmallMatrix> factorisation;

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
      int size = 0;
      for (int i = 0; i < n; ++i)
        if (subset >> i & 1) members[size++] = i;
      block.resize(size, size);
      right.resize(size);
      for (int a = 0; a < size; ++a) {
        right[a] = -lcp.constant[members[a]];
        for (int b = 0; b < size; ++b) block(a, b) = lcp.matrix(members[a], members[b]);
      }
      if (size > 0) {
        factorisation.compute(block);
        solution = factorisation.solve(right);
        // A singular M_SS counts only if M_SS z_S = −q_S really holds.
        if (!solution.allFinite() ||
            (block * solution - right).norm() > tolerance * (1.0 + solution.norm()))
          continue;
      } else {
        solution.resize(0);
      }
      bool feasible = true;
      for (int a = 0; a < size && feasible; ++a) feasible = solution[a] >= -tolerance;
      candidate.setZero();
      for (int a = 0; a < size; ++a) candidate[members[a]] = std::max(solution[a], 0.0);
      for (int i = 0, a = 0; i < n && feasible; ++i) {
        if (a < size && members[a] == i) {
          ++a;
          continue;
        }
        double slack = lcp.constant[i];
        for (int b = 0; b < size; ++b) slack += lcp.matrix(i, members[b]) * solution[b];
        feasible = slack >= -tolerance;
      }
      if (!feasible) continue;
      ++sign_feasible;
      const double error = dense_lcp_error(lcp, candidate);
      if (error < best_error) {
        best_error = error;
        z = candidate;
      }
      if (error <= context.tolerance()) {
        outcome.reason = ConvergedReason::converged_error_tol;
        outcome.message = "complementary basis " + std::to_string(examined) + " of " +
                          std::to_string(bases) + " (|S| = " + std::to_string(size) + ")";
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

  PetscInt max_size_ = 20;
  double sign_tolerance_ = 1e-10;
};

}  // namespace

extern const StrategyRegistration enum_strategy = {
    "enum", "enumeration of the 2^n complementary bases (tiny LCPs and 2D friction, exact)",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<EnumerativeStrategy>()); }};

}  // namespace delassus
