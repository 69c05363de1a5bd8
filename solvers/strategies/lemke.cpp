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
#include <string>
#include <vector>

namespace delassus {

namespace {

std::string pivot_count(int pivots) {
  return std::to_string(pivots) + (pivots == 1 ? " pivot" : " pivots");
}

// The revised tableau along Lemke's path: B⁻¹, the basic values B⁻¹q, the variable basic in
// each row, and the column B⁻¹a of the variable about to enter. Variables of the augmented
// system [I, −M, −d], by index: w_i = i, z_j = n + j, z₀ = 2n.
class LemkePath {
 public:
  LemkePath(const DenseLcp& lcp, double tie_tolerance)
      : lcp_(lcp),
        n_(lcp.constant.size()),
        tie_tolerance_(tie_tolerance),
        inverse_(Eigen::MatrixXd::Identity(n_, n_)),
        values_(lcp.constant),
        basis_(n_),
        column_(n_),
        pivot_row_(n_) {
    for (Eigen::Index i = 0; i < n_; ++i) basis_[i] = i;
  }

  Eigen::Index artificial() const { return 2 * n_; }
  Eigen::Index basic(Eigen::Index row) const { return basis_[row]; }
  // w_i ↔ z_i: who enters after a variable left.
  Eigen::Index complement(Eigen::Index variable) const {
    return variable < n_ ? variable + n_ : variable - n_;
  }

  // First pivot: z₀ enters where it makes every w nonnegative, the lexicographic maximum of
  // row_i / column_i over the (all negative) entries of −d. Returns the variable that left.
  Eigen::Index enter_artificial() {
    load_column(artificial());
    Eigen::Index leaving_row = 0;
    for (Eigen::Index i = 1; i < n_; ++i)
      if (compare(i, leaving_row) > 0) leaving_row = i;
    const Eigen::Index leaving = basis_[leaving_row];
    exchange(leaving_row, artificial());
    return leaving;
  }

  // B⁻¹ times the original column of `variable`.
  void load_column(Eigen::Index variable) {
    if (variable < n_)
      column_ = inverse_.col(variable);
    else if (variable < artificial()) {
      column_.noalias() = inverse_ * lcp_.matrix.col(variable - n_);
      column_ = -column_;
    } else
      column_ = -inverse_.rowwise().sum();
  }

  // The lexicographic ratio test on the loaded column: the row that leaves, or −1 when no entry
  // exceeds `pivot_tolerance` × max|column| (ray termination).
  Eigen::Index leaving_row(double pivot_tolerance) const {
    const double threshold = pivot_tolerance * column_.cwiseAbs().maxCoeff();
    Eigen::Index leaving_row = -1;
    Eigen::Index artificial_row = -1;
    for (Eigen::Index i = 0; i < n_; ++i) {
      if (!(column_[i] > threshold)) continue;
      if (basis_[i] == artificial()) artificial_row = i;
      if (leaving_row < 0 || compare(i, leaving_row) < 0) leaving_row = i;
    }
    // When z₀ ties for leaving, it leaves: the basis that follows is complementary, so the
    // path ends here instead of wandering through degenerate pivots at z₀ = 0.
    if (artificial_row >= 0 && leaving_row != artificial_row) {
      const double best = values_[leaving_row] / column_[leaving_row];
      const double candidate = values_[artificial_row] / column_[artificial_row];
      if (std::abs(candidate - best) <=
          tie_tolerance_ * std::max(std::abs(candidate), std::abs(best)))
        leaving_row = artificial_row;
    }
    return leaving_row;
  }

  // The loaded column's variable enters the basis in `row`.
  void exchange(Eigen::Index row, Eigen::Index variable) {
    const double pivot_value = column_[row];
    pivot_row_ = inverse_.row(row) / pivot_value;
    const double pivoted_value = values_[row] / pivot_value;
    inverse_.noalias() -= column_ * pivot_row_;
    values_ -= column_ * pivoted_value;
    inverse_.row(row) = pivot_row_;
    values_[row] = pivoted_value;
    basis_[row] = variable;
  }

  double artificial_value() const {
    double value = 0.0;
    for (Eigen::Index i = 0; i < n_; ++i)
      if (basis_[i] == artificial()) value = values_[i];
    return value;
  }

  // z₀ still basic but at zero relative to the other basic values (degenerate pivots): the
  // point is already a solution up to rounding. The basis with z₀ replaced by the next entering
  // variable is complementary (and the refinement solves it). True, with `note` said, if so.
  bool degenerate_exit(Eigen::Index leaving, std::string& note) {
    const Eigen::Index z0_row =
        std::find(basis_.begin(), basis_.end(), artificial()) - basis_.begin();
    if (!(values_[z0_row] <= tie_tolerance_ * values_.cwiseAbs().maxCoeff())) return false;
    note = " (z0 fell to " + format_value(values_[z0_row]) + " while basic: degenerate exit)";
    basis_[z0_row] = complement(leaving);
    values_[z0_row] = 0.0;
    return true;
  }

  bool finite() const { return values_.allFinite(); }

  // z of the current basis.
  Eigen::VectorXd unknowns() const { return unknowns_of(values_); }

  // z of the current basis solved once more from the original columns with a dense LU: it
  // removes the rounding that the product-form updates of B⁻¹ accumulated along the path.
  Eigen::VectorXd refined_unknowns() const {
    Eigen::MatrixXd basis_matrix(n_, n_);
    for (Eigen::Index i = 0; i < n_; ++i) {
      if (basis_[i] < n_)
        basis_matrix.col(i) = Eigen::VectorXd::Unit(n_, basis_[i]);
      else
        basis_matrix.col(i) = -lcp_.matrix.col(basis_[i] - n_);
    }
    return unknowns_of(basis_matrix.partialPivLu().solve(lcp_.constant));
  }

 private:
  // Lexicographic comparison of rows i and k of [B⁻¹q, B⁻¹] divided by their pivots:
  // negative if row i is smaller. Entries within the tie tolerance of each other are equal.
  int compare(Eigen::Index i, Eigen::Index k) const {
    for (Eigen::Index c = 0; c <= n_; ++c) {
      const double a = (c == 0 ? values_[i] : inverse_(i, c - 1)) / column_[i];
      const double b = (c == 0 ? values_[k] : inverse_(k, c - 1)) / column_[k];
      if (std::abs(a - b) <= tie_tolerance_ * std::max(std::abs(a), std::abs(b))) continue;
      return a < b ? -1 : 1;
    }
    return 0;
  }

  Eigen::VectorXd unknowns_of(const Eigen::VectorXd& basic) const {
    Eigen::VectorXd result = Eigen::VectorXd::Zero(n_);
    for (Eigen::Index i = 0; i < n_; ++i)
      if (basis_[i] >= n_ && basis_[i] < artificial()) result[basis_[i] - n_] = basic[i];
    // (after a degenerate exit the replaced row holds the next entering variable at 0)
    return result.cwiseMax(0.0);  // a basic value of −1e-17 is a rounded zero
  }

  const DenseLcp& lcp_;
  Eigen::Index n_;
  double tie_tolerance_;
  Eigen::MatrixXd inverse_;  // B⁻¹
  Eigen::VectorXd values_;   // B⁻¹ q, the basic values
  std::vector<Eigen::Index> basis_;
  Eigen::VectorXd column_;
  Eigen::RowVectorXd pivot_row_;
};

class LemkeStrategy final : public DenseLcpStrategy {
 public:
  LemkeStrategy() : DenseLcpStrategy(default_max_size) {}

  std::string_view type() const override { return "lemke"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    PetscBool refine = refine_ ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(read_max_size(PetscOptionsObject,
                            "Largest LCP (unknowns) accepted: B^-1 is dense, n^2 doubles",
                            "Lemke"));
    PetscCall(PetscOptionsReal(option_name("pivot_tol").c_str(),
                               "Ratio-test candidates need a pivot > tol * max|column|", "Lemke",
                               pivot_tolerance_, &pivot_tolerance_, &flag));
    PetscCall(PetscOptionsReal(option_name("tie_tol").c_str(),
                               "Relative tolerance under which two ratios tie (lexicographic rule)",
                               "Lemke", tie_tolerance_, &tie_tolerance_, &flag));
    PetscCall(PetscOptionsBool(option_name("refine").c_str(),
                               "Re-solve the final basis with a dense LU and keep the better z",
                               "Lemke", refine, &refine, &flag));
    refine_ = refine;
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    check_max_size();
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
                           pivot_tolerance_, tie_tolerance_, static_cast<long long>(max_size()),
                           refine_ ? "on" : "off");
  }

 private:
  // B⁻¹ holds n² doubles: 2000 unknowns are 32 MB and about 8 Gflop per 1000 pivots.
  static constexpr PetscInt default_max_size = 2000;

  StrategyOutcome solve_dense(const DenseLcp& lcp, Eigen::VectorXd& z,
                              SolveContext& context) const override {
    const Eigen::Index n = lcp.constant.size();
    StrategyOutcome outcome;
    z.setZero(n);
    if (n == 0 || lcp.constant.minCoeff() >= 0.0) {  // z = 0, w = q ≥ 0 solves it
      outcome.reason = ConvergedReason::converged_error_tol;
      outcome.message = "q >= 0: z = 0 is a solution";
      return outcome;
    }
    LemkePath path(lcp, tie_tolerance_);
    std::string degenerate_exit;
    const bool solved = follow_path(path, context, outcome, degenerate_exit);
    z = path.unknowns();
    if (!solved) return outcome;
    outcome.reason = ConvergedReason::converged_error_tol;
    outcome.message =
        "complementary basis after " + pivot_count(outcome.iterations) + degenerate_exit;
    if (refine_) {
      const Eigen::VectorXd refined = path.refined_unknowns();
      if (refined.allFinite() && dense_lcp_error(lcp, refined) < dense_lcp_error(lcp, z)) {
        z = refined;
        outcome.message += ", refined by an LU solve of the final basis";
      }
    }
    return outcome;
  }

  // Pivots from the first basis until z₀ leaves (true: a complementary basis) or the path ends
  // (false, with the reason and message in `outcome`); outcome.iterations counts the pivots.
  bool follow_path(LemkePath& path, SolveContext& context, StrategyOutcome& outcome,
                   std::string& degenerate_exit) const {
    Eigen::Index leaving = path.enter_artificial();
    int pivots = 1;
    bool solved = false;
    while (true) {
      const Eigen::Index entering = path.complement(leaving);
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
      path.load_column(entering);
      const Eigen::Index leaving_row = path.leaving_row(pivot_tolerance_);
      if (leaving_row < 0) {
        outcome.reason = ConvergedReason::diverged_breakdown;
        outcome.message =
            "ray termination after " + pivot_count(pivots) +
            " (z0 = " + format_value(path.artificial_value()) +
            "): no solution found (Lemke's method proves that none exists only for some "
            "classes of M, e.g. copositive-plus; otherwise one may still exist)";
        break;
      }
      leaving = path.basic(leaving_row);
      path.exchange(leaving_row, entering);
      ++pivots;
      if (leaving == path.artificial() || path.degenerate_exit(leaving, degenerate_exit)) {
        solved = true;
        break;
      }
      if (!path.finite()) {
        outcome.reason = ConvergedReason::diverged_nan;
        outcome.message = "NaN or Inf in the basic values after " + pivot_count(pivots);
        break;
      }
    }
    outcome.iterations = pivots;
    return solved;
  }

  double pivot_tolerance_ = 1e-12;
  double tie_tolerance_ = 1e-12;
  bool refine_ = true;
};

}  // namespace

extern const StrategyRegistration lemke_strategy = {
    "lemke", "Lemke's complementary pivoting (lexicographic, dense) for LCPs and 2D friction",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<LemkeStrategy>()); }};

}  // namespace delassus
