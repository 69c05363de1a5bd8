// Lemke's complementary pivoting method for LCP(M, q) (Lemke 1965; Cottle, Pang, Stone, "The
// Linear Complementarity Problem", 1992, §4.4; Murty, "Linear Complementarity, Linear and
// Nonlinear Programming", 1988, ch. 2). The system
//     w − M z − d z₀ = q,   w, z, z₀ ≥ 0,   wᵀz = 0,
// with the covering vector d = (1, …, 1), starts from the basis of all w, brings in z₀ at the
// value that makes w = q + d z₀ ≥ 0, and then pivots along the path of almost complementary
// bases: the entering variable is always the complement of the one that just left, until z₀
// leaves (a solution, z₀ = 0) or the entering column has no positive entry (ray termination).
//
// Kept in revised form: an explicit dense B⁻¹ (n²) and the basic values B⁻¹q, so that a pivot
// costs one product B⁻¹·column and one rank-one update, about 2 n² flops. The ratio test is
// lexicographic on the rows of [B⁻¹q, B⁻¹] (the classical anti-cycling rule for degenerate
// problems, CPS §4.9), with a relative pivot tolerance and a relative tie tolerance because the
// arithmetic is not exact. After the path ends, the final basis is solved once more from the
// original columns with a dense LU (refinement) and the better of the two answers is kept.
// Two guards against degenerate wandering: z₀ leaves whenever it ties for leaving, and a z₀
// that is still basic but has fallen to rounding level (relative to the other basic values)
// ends the path, since the point is then already a solution ("degenerate exit").
//
// Ray termination proves that no solution exists only for some classes of M (copositive-plus
// matrices with a feasible LCP, P-matrices never reach a ray; CPS Theorem 4.4.13); for other M
// the LCP may still have a solution that Lemke's path does not reach, and the message says so.
//
// Options: -cs_lemke_max_size N (dense guard), -cs_lemke_pivot_tol, -cs_lemke_tie_tol,
//          -cs_lemke_refine; -cs_max_it is the pivot budget.

#include "solvers/error.hpp"
#include "solvers/forms/dense_lcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace delassus {

namespace {

std::string format_value(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string pivot_count(int pivots) {
  return std::to_string(pivots) + (pivots == 1 ? " pivot" : " pivots");
}

class LemkeStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "lemke"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscInt max_size = max_size_;
    PetscBool refine = refine_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsInt(option_name("max_size").c_str(),
                              "Largest LCP (unknowns) accepted: B^-1 is dense, n^2 doubles",
                              "Lemke", max_size, &max_size, &flag));
    PetscCall(PetscOptionsReal(option_name("pivot_tol").c_str(),
                               "Ratio-test candidates need a pivot > tol * max|column|", "Lemke",
                               pivot_tolerance_, &pivot_tolerance_, &flag));
    PetscCall(PetscOptionsReal(option_name("tie_tol").c_str(),
                               "Relative tolerance under which two ratios tie (lexicographic rule)",
                               "Lemke", tie_tolerance_, &tie_tolerance_, &flag));
    PetscCall(PetscOptionsBool(option_name("refine").c_str(),
                               "Re-solve the final basis with a dense LU and keep the better z",
                               "Lemke", refine, &refine, &flag));
    max_size_ = max_size;
    refine_ = refine;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    if (max_size_ < 1)
      throw Error("option " + option_name("max_size") + ": value " + std::to_string(max_size_) +
                  " is not allowed; must be >= 1");
    if (!(pivot_tolerance_ >= 0.0 && pivot_tolerance_ < 1.0))
      throw Error("option " + option_name("pivot_tol") + ": value " +
                  format_value(pivot_tolerance_) + " is not allowed; must be in [0, 1)");
    if (!(tie_tolerance_ >= 0.0 && tie_tolerance_ < 1.0))
      throw Error("option " + option_name("tie_tol") + ": value " + format_value(tie_tolerance_) +
                  " is not allowed; must be in [0, 1)");
  }

  void view(PetscViewer viewer) const override {
    PetscViewerASCIIPrintf(viewer,
                           "Lemke: covering vector d = 1, lexicographic ratio test (pivot tol "
                           "%g, tie tol %g), dense B^-1 up to %lld unknowns, refinement %s\n",
                           pivot_tolerance_, tie_tolerance_, static_cast<long long>(max_size_),
                           refine_ ? "on" : "off");
  }

  bool solves_lcp() const override { return true; }

  StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns,
                            SolveContext& context) override {
    return solve_lcp_densely(problem, unknowns, context, max_size_, option_name("max_size"),
                             [this](const DenseLcp& lcp, Eigen::VectorXd& z, SolveContext& c) {
                               return pivot(lcp, z, c);
                             });
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    return solve_contact_problem_densely(problem, impulse, context, max_size_,
                                         option_name("max_size"),
                                         [this](const DenseLcp& lcp, Eigen::VectorXd& z,
                                                SolveContext& c) { return pivot(lcp, z, c); });
  }

 private:
  // Variables of the augmented system, by index: w_i = i, z_j = n + j, z₀ = 2n.
  StrategyOutcome pivot(const DenseLcp& lcp, Eigen::VectorXd& z, SolveContext& context) const {
    const Eigen::Index n = lcp.constant.size();
    const Eigen::Index artificial = 2 * n;
    StrategyOutcome outcome;
    z.setZero(n);
    if (n == 0 || lcp.constant.minCoeff() >= 0.0) {  // z = 0, w = q ≥ 0 solves it
      outcome.reason = ConvergedReason::converged_error_tol;
      outcome.message = "q >= 0: z = 0 is a solution";
      return outcome;
    }

    Eigen::MatrixXd inverse = Eigen::MatrixXd::Identity(n, n);  // B⁻¹
    Eigen::VectorXd values = lcp.constant;                      // B⁻¹ q, the basic values
    std::vector<Eigen::Index> basis(n);
    for (Eigen::Index i = 0; i < n; ++i) basis[i] = i;
    Eigen::VectorXd column(n);
    Eigen::RowVectorXd pivot_row(n);

    // B⁻¹ times the original column of `variable` in [I, −M, −d].
    auto entering_column = [&](Eigen::Index variable) {
      if (variable < n)
        column = inverse.col(variable);
      else if (variable < artificial) {
        column.noalias() = inverse * lcp.matrix.col(variable - n);
        column = -column;
      } else
        column = -inverse.rowwise().sum();
    };
    // Lexicographic comparison of rows i and k of [B⁻¹q, B⁻¹] divided by their pivots:
    // negative if row i is smaller. Entries within the tie tolerance of each other are equal.
    auto compare = [&](Eigen::Index i, Eigen::Index k) {
      for (Eigen::Index c = 0; c <= n; ++c) {
        const double a = (c == 0 ? values[i] : inverse(i, c - 1)) / column[i];
        const double b = (c == 0 ? values[k] : inverse(k, c - 1)) / column[k];
        if (std::abs(a - b) <= tie_tolerance_ * std::max(std::abs(a), std::abs(b))) continue;
        return a < b ? -1 : 1;
      }
      return 0;
    };
    auto exchange = [&](Eigen::Index row, Eigen::Index variable) {
      const double pivot_value = column[row];
      pivot_row = inverse.row(row) / pivot_value;
      const double pivoted_value = values[row] / pivot_value;
      inverse.noalias() -= column * pivot_row;
      values -= column * pivoted_value;
      inverse.row(row) = pivot_row;
      values[row] = pivoted_value;
      basis[row] = variable;
    };

    // First pivot: z₀ enters where it makes every w nonnegative, the lexicographic maximum of
    // row_i / column_i over the (all negative) entries of −d.
    Eigen::Index entering = artificial;
    entering_column(entering);
    Eigen::Index leaving_row = 0;
    for (Eigen::Index i = 1; i < n; ++i)
      if (compare(i, leaving_row) > 0) leaving_row = i;
    Eigen::Index leaving = basis[leaving_row];
    exchange(leaving_row, entering);
    int pivots = 1;

    bool solved = false;
    std::string degenerate_exit;
    while (true) {
      entering = leaving < n ? leaving + n : leaving - n;  // the complement of who left
      if (pivots >= context.max_iterations()) {
        outcome.reason = ConvergedReason::diverged_max_it;
        outcome.message =
            "no complementary basis after " + pivot_count(pivots) + " (the -cs_max_it budget)";
        break;
      }
      if (context.out_of_time()) {
        outcome.reason = ConvergedReason::diverged_max_time;
        outcome.message = "time budget spent after " + pivot_count(pivots);
        break;
      }
      entering_column(entering);
      const double threshold = pivot_tolerance_ * column.cwiseAbs().maxCoeff();
      leaving_row = -1;
      Eigen::Index artificial_row = -1;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!(column[i] > threshold)) continue;
        if (basis[i] == artificial) artificial_row = i;
        if (leaving_row < 0 || compare(i, leaving_row) < 0) leaving_row = i;
      }
      // When z₀ ties for leaving, it leaves: the basis that follows is complementary, so the
      // path ends here instead of wandering through degenerate pivots at z₀ = 0.
      if (artificial_row >= 0 && leaving_row != artificial_row) {
        const double best = values[leaving_row] / column[leaving_row];
        const double candidate = values[artificial_row] / column[artificial_row];
        if (std::abs(candidate - best) <=
            tie_tolerance_ * std::max(std::abs(candidate), std::abs(best)))
          leaving_row = artificial_row;
      }
      if (leaving_row < 0) {
        outcome.reason = ConvergedReason::diverged_breakdown;
        double artificial_value = 0.0;
        for (Eigen::Index i = 0; i < n; ++i)
          if (basis[i] == artificial) artificial_value = values[i];
        outcome.message =
            "ray termination after " + pivot_count(pivots) +
            " (z0 = " + format_value(artificial_value) +
            "): no solution found (Lemke's method proves that none exists only for some "
            "classes of M, e.g. copositive-plus; otherwise one may still exist)";
        break;
      }
      leaving = basis[leaving_row];
      exchange(leaving_row, entering);
      ++pivots;
      if (leaving == artificial) {
        solved = true;
        break;
      }
      // z₀ still basic but at zero relative to the other basic values (degenerate pivots): the
      // point is already a solution up to rounding. The basis with z₀ replaced by the next
      // entering variable is complementary, and the refinement below solves it.
      const Eigen::Index z0_row = std::find(basis.begin(), basis.end(), artificial) - basis.begin();
      if (values[z0_row] <= tie_tolerance_ * values.cwiseAbs().maxCoeff()) {
        degenerate_exit =
            " (z0 fell to " + format_value(values[z0_row]) + " while basic: degenerate exit)";
        basis[z0_row] = leaving < n ? leaving + n : leaving - n;
        values[z0_row] = 0.0;
        solved = true;
        break;
      }
      if (!values.allFinite()) {
        outcome.reason = ConvergedReason::diverged_nan;
        outcome.message = "NaN or Inf in the basic values after " + pivot_count(pivots);
        break;
      }
    }
    outcome.iterations = pivots;

    auto unknowns_of = [&](const Eigen::VectorXd& basic) -> Eigen::VectorXd {
      Eigen::VectorXd result = Eigen::VectorXd::Zero(n);
      for (Eigen::Index i = 0; i < n; ++i)
        if (basis[i] >= n && basis[i] < artificial) result[basis[i] - n] = basic[i];
      // (after a degenerate exit the replaced row holds the next entering variable at 0)
      return result.cwiseMax(0.0);  // a basic value of −1e-17 is a rounded zero
    };
    z = unknowns_of(values);
    if (!solved) return outcome;
    outcome.reason = ConvergedReason::converged_error_tol;
    outcome.message = "complementary basis after " + pivot_count(pivots) + degenerate_exit;
    if (refine_) {
      // B from the original columns of the final basis; its LU solve removes the rounding that
      // the product-form updates of B⁻¹ accumulated along the path.
      Eigen::MatrixXd basis_matrix(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (basis[i] < n)
          basis_matrix.col(i) = Eigen::VectorXd::Unit(n, basis[i]);
        else
          basis_matrix.col(i) = -lcp.matrix.col(basis[i] - n);
      }
      const Eigen::VectorXd refined = unknowns_of(basis_matrix.partialPivLu().solve(lcp.constant));
      if (refined.allFinite() && dense_lcp_error(lcp, refined) < dense_lcp_error(lcp, z)) {
        z = refined;
        outcome.message += ", refined by an LU solve of the final basis";
      }
    }
    return outcome;
  }

  PetscInt max_size_ = 2000;
  double pivot_tolerance_ = 1e-12;
  double tie_tolerance_ = 1e-12;
  bool refine_ = true;
};

}  // namespace

extern const StrategyRegistration lemke_strategy = {
    "lemke", "Lemke's complementary pivoting (lexicographic, dense) for LCPs and 2D friction",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<LemkeStrategy>()); }};

}  // namespace delassus
