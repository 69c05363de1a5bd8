// Semismooth Newton on the Alart–Curnier or Fischer–Burmeister equation (Alart & Curnier 1991;
// Fukushima, Luo & Tseng 2002; Siconos numerics fc3d_nonsmooth_Newton_AlartCurnier and
// fc3d_nonsmooth_Newton_FischerBurmeister):
//   Φ(r) = φ(r, W r + q) = 0,   φ_α the per-contact residual of the law (alart_curnier or
//   fischer_burmeister, laws/interaction_law.hpp).
// Each step solves J d = −Φ with J an element of the generalized Jacobian,
//   J = A + B W,   block rows  J_αβ = δ_αβ A_α + B_α W_αβ,
// assembled as a PETSc Mat on W's block pattern plus the diagonal blocks. The pattern is built
// once per pattern of W and kept FIXED (INSERT_VALUES, MAT_NEW_NONZERO_LOCATION_ERR): a direct
// solver then refactors numerically on its first symbolic analysis (DESIGN.md's measured
// lessons), and the Jacobian and its KSP are kept between solves of problems with the same block
// pattern (the proximal strategy's inner solves).
// The linear solve is a KSP with the options prefix "<prefix>nsn_" (-cs_nsn_ksp_type,
// -cs_nsn_pc_type, -cs_nsn_pc_factor_mat_solver_type umfpack|klu|mumps|petsc …); default
// preonly + LU with PETSc's own sparse LU (MATSOLVERPETSC, present in every PETSc build) and
// a shift of zero pivots (MAT_SHIFT_NONZERO; see set_up_linear_solver).
//
// Globalisation: a line search on the merit θ(r) = ½‖Φ(r)‖² along d, with the slope
// Φᵀ(J d) (= −‖Φ‖² for an exact solve); when an inexact KSP answer is not a descent direction
// the step falls back to d = −JᵀΦ, the steepest descent of θ for this element of ∂Φ.
//   armijo       backtracking by ½ until θ(r + t d) ≤ θ(r) + c t slope;
//   nonmonotone  the same against max of the last M merits (Grippo, Lampariello & Lucidi 1986),
//                which lets Newton cross the valleys that stick/slide flips make in θ;
//   goldstein    two-sided test θ(r) + (1−c) t slope ≤ θ(r + t d) ≤ θ(r) + c t slope, by
//                bisection of [0, 1] (t = 1 is always accepted on the lower side: a full Newton
//                step is never lengthened).
// ρ of Alart–Curnier (-cs_nsn_rho_kind):
//   fixed     ρ_n = ρ_t = -cs_nsn_rho for every contact;
//   diagonal  ρ_n = ρ / W_nn, ρ_t = ρ / mean(W_tt diagonal) per contact (one tangential weight:
//             two different ones change the friction law, laws/interaction_law.hpp), which makes
//             φ invariant to the units of each contact; a non-positive diagonal falls back to
//             ρ / ‖W_αα‖_F, and a zero block to ρ.
// Formulation (-cs_nsn_formulation): Alart–Curnier "ac" (InteractionLaw::alart_curnier, weights ρ
// above) or Fischer–Burmeister "fb" (InteractionLaw::fischer_burmeister, De Saxcé's change of
// variable, no ρ; its merit ½‖Φ‖² is C¹, so the line search rests on firmer ground).
//
// Stopping: the framework's common error is measured after every Newton step (one product with
// W and a pass over the contacts, cheap next to a factorization); iterations are Newton steps.

#include "solvers/direct_solver_defaults.hpp"
#include "solvers/error.hpp"
#include "solvers/forms/block_row_matrix.hpp"
#include "solvers/solver_strategy.hpp"

#include <petscksp.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <sstream>
#include <vector>

namespace delassus {

namespace {

using OwnedKsp = PetscOwner<KSP, KSPDestroy>;

enum class RhoKind { fixed, diagonal };
enum class LineSearch { armijo, nonmonotone, goldstein };

const char* const kRhoKinds[] = {"fixed", "diagonal"};
const char* const kLineSearches[] = {"armijo", "nonmonotone", "goldstein"};
const char* const kFormulations[] = {"ac", "fb"};

// J = A + B W on a fixed pattern: W's blocks plus the diagonal blocks, every block dense.
class NewtonJacobian {
 public:
  NewtonJacobian(const BlockRowMatrix& delassus, PetscInt contacts)
      : dimension_(delassus.dimension()) {
    const int d = dimension_;
    const PetscInt m = contacts * d;
    std::vector<PetscInt> per_row(m);
    for (PetscInt alpha = 0; alpha < contacts; ++alpha)
      for (int i = 0; i < d; ++i)
        per_row[alpha * d + i] = d * (delassus.row_end(alpha) - delassus.row_begin(alpha) + 1);
    DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix_.receive()));
    DELASSUS_PETSC(MatSetSizes(matrix_, m, m, m, m));
    // AIJ (not BAIJ) so that every factor package (UMFPACK, KLU, MUMPS, PETSc) takes it.
    DELASSUS_PETSC(MatSetType(matrix_, MATSEQAIJ));
    DELASSUS_PETSC(MatSetBlockSize(matrix_, d));
    DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix_, 0, per_row.data()));
    // Explicit zeros fix the pattern: later fills only overwrite.
    const std::vector<double> zeros(d * d, 0.0);
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
      DELASSUS_PETSC(
          MatSetValuesBlocked(matrix_, 1, &alpha, 1, &alpha, zeros.data(), INSERT_VALUES));
      for (PetscInt k = delassus.row_begin(alpha); k < delassus.row_end(alpha); ++k) {
        const PetscInt beta = delassus.block_column(k);
        DELASSUS_PETSC(
            MatSetValuesBlocked(matrix_, 1, &alpha, 1, &beta, zeros.data(), INSERT_VALUES));
      }
    }
    DELASSUS_PETSC(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
    DELASSUS_PETSC(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
    DELASSUS_PETSC(MatSetOption(matrix_, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
    row_start_.assign(delassus.block_rows() + 1, 0);
    for (PetscInt alpha = 0; alpha < delassus.block_rows(); ++alpha)
      row_start_[alpha + 1] = delassus.row_end(alpha);
    column_.resize(delassus.off_diagonal_blocks());
    for (PetscInt k = 0; k < delassus.off_diagonal_blocks(); ++k)
      column_[k] = delassus.block_column(k);
  }

  // True when `delassus` has exactly the block pattern this Jacobian was built on.
  bool fits(const BlockRowMatrix& delassus) const {
    if (delassus.dimension() != dimension_ ||
        delassus.block_rows() + 1 != static_cast<PetscInt>(row_start_.size()))
      return false;
    for (PetscInt alpha = 0; alpha < delassus.block_rows(); ++alpha)
      if (delassus.row_end(alpha) != row_start_[alpha + 1]) return false;
    for (PetscInt k = 0; k < delassus.off_diagonal_blocks(); ++k)
      if (delassus.block_column(k) != column_[k]) return false;
    return true;
  }

  // J_αβ = δ_αβ A_α + B_α W_αβ, A and B row-major, d² entries per contact.
  template <int Dim>
  void fill(const BlockRowMatrix& delassus, const std::vector<double>& a,
            const std::vector<double>& b) {
    using Block = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;
    using ConstMap = Eigen::Map<const Block>;
    Block block;
    const PetscInt contacts = delassus.block_rows();
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
      const ConstMap a_alpha(a.data() + alpha * Dim * Dim), b_alpha(b.data() + alpha * Dim * Dim);
      block.noalias() = b_alpha * ConstMap(delassus.diagonal_block(alpha));
      block += a_alpha;
      DELASSUS_PETSC(
          MatSetValuesBlocked(matrix_, 1, &alpha, 1, &alpha, block.data(), INSERT_VALUES));
      for (PetscInt k = delassus.row_begin(alpha); k < delassus.row_end(alpha); ++k) {
        const PetscInt beta = delassus.block_column(k);
        block.noalias() = b_alpha * ConstMap(delassus.block(k));
        DELASSUS_PETSC(
            MatSetValuesBlocked(matrix_, 1, &alpha, 1, &beta, block.data(), INSERT_VALUES));
      }
    }
    DELASSUS_PETSC(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
    DELASSUS_PETSC(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
  }

  Mat matrix() const { return matrix_; }

 private:
  int dimension_;
  OwnedMat matrix_;
  std::vector<PetscInt> row_start_;
  std::vector<PetscInt> column_;
};

// Φ(r) = φ(r, W r + q) contact by contact, with the blocks A, B of its generalized Jacobian
// (row-major, Dim² entries per contact) left in `a` and `b` for the Jacobian's fill.
template <int Dim>
class NewtonResidual {
 public:
  NewtonResidual(const ContactProblem& problem, std::vector<double> rho, bool fischer_burmeister)
      : a(static_cast<std::size_t>(problem.contacts()) * Dim * Dim),
        b(static_cast<std::size_t>(problem.contacts()) * Dim * Dim),
        problem_(problem),
        rho_(std::move(rho)),
        fischer_burmeister_(fischer_burmeister),
        velocity_(create_impulse_vector(problem)) {}

  // Φ(r) into `out` (and A, B into a, b); returns θ = ½‖Φ‖².
  double operator()(Vec r_vec, Vec out) {
    const auto friction = problem_.friction();
    DELASSUS_PETSC(MatMultAdd(problem_.delassus(), r_vec, problem_.free_velocity(), velocity_));
    const PetscScalar *r = nullptr, *u = nullptr;
    PetscScalar* phi = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(r_vec, &r));
    DELASSUS_PETSC(VecGetArrayRead(velocity_, &u));
    DELASSUS_PETSC(VecGetArray(out, &phi));
    double squared = 0.0;
    for (PetscInt alpha = 0; alpha < problem_.contacts(); ++alpha) {
      const PetscInt at = alpha * Dim;
      if (fischer_burmeister_)
        problem_.law(alpha).fischer_burmeister(r + at, u + at, friction[alpha], phi + at,
                                               a.data() + at * Dim, b.data() + at * Dim);
      else
        problem_.law(alpha).alart_curnier(r + at, u + at, friction[alpha], rho_.data() + at,
                                          phi + at, a.data() + at * Dim, b.data() + at * Dim);
      for (int k = 0; k < Dim; ++k) squared += phi[at + k] * phi[at + k];
    }
    DELASSUS_PETSC(VecRestoreArray(out, &phi));
    DELASSUS_PETSC(VecRestoreArrayRead(velocity_, &u));
    DELASSUS_PETSC(VecRestoreArrayRead(r_vec, &r));
    return 0.5 * squared;
  }

  std::vector<double> a, b;

 private:
  const ContactProblem& problem_;
  std::vector<double> rho_;
  bool fischer_burmeister_;
  OwnedVec velocity_;
};

class SemismoothNewtonStrategy final : public SolverStrategy {
 public:
  std::string_view type() const override { return "nsn"; }

  PetscErrorCode set_from_options(PetscOptionItems* PetscOptionsObject) override {
    PetscFunctionBeginUser;
    PetscBool flag = PETSC_FALSE;
    // Choices are read as strings and checked in check_options, so that a bad value gets the
    // same one-line message as a bad number.
    PetscCall(read_choice(PetscOptionsObject, "rho_kind",
                          "Alart-Curnier weights: fixed (rho) or diagonal (rho / W_ii)",
                          rho_kind_));
    PetscCall(PetscOptionsReal(option_name("rho").c_str(),
                               "Alart-Curnier weight rho (fixed), or its factor (diagonal)", "NSN",
                               rho_, &rho_, &flag));
    PetscCall(read_choice(PetscOptionsObject, "formulation",
                          "Nonsmooth equation: ac (Alart-Curnier) or fb (Fischer-Burmeister)",
                          formulation_));
    PetscCall(read_choice(PetscOptionsObject, "linesearch",
                          "Line search on 1/2 |Phi|^2: armijo, nonmonotone, goldstein",
                          line_search_name_));
    PetscInt memory = memory_, max_steps = max_line_search_steps_;
    PetscCall(PetscOptionsInt(option_name("linesearch_memory").c_str(),
                              "Non-monotone line search: compare with the max of the last M merits",
                              "NSN", memory, &memory, &flag));
    PetscCall(PetscOptionsReal(option_name("linesearch_c").c_str(),
                               "Sufficient-decrease constant c in (0, 1/2)", "NSN", sufficient_,
                               &sufficient_, &flag));
    PetscCall(PetscOptionsInt(option_name("linesearch_max_it").c_str(),
                              "Maximum step reductions per line search", "NSN", max_steps,
                              &max_steps, &flag));
    memory_ = static_cast<int>(memory);
    max_line_search_steps_ = static_cast<int>(max_steps);
    PetscFunctionReturn(0);
  }

  void check_options() const override {
    auto refuse = [this](const char* name, double value, const char* allowed) {
      throw Error("option " + option_name(name) + ": value " + format_value(value) +
                  " is not allowed; must be " + allowed);
    };
    if (!(rho_ > 0.0) || !std::isfinite(rho_)) refuse("rho", rho_, "a finite number > 0");
    if (memory_ < 1) refuse("linesearch_memory", memory_, "an integer >= 1");
    if (!(sufficient_ > 0.0 && sufficient_ < 0.5))
      refuse("linesearch_c", sufficient_, "in (0, 1/2)");
    if (max_line_search_steps_ < 1)
      refuse("linesearch_max_it", max_line_search_steps_, "an integer >= 1");
    rho_kind();
    line_search();
    choice("formulation", formulation_, kFormulations);
  }

  void list_nested_options() const override {
    OwnedKsp ksp;
    DELASSUS_PETSC(KSPCreate(PETSC_COMM_SELF, ksp.receive()));
    DELASSUS_PETSC(KSPSetOptionsPrefix(ksp, ksp_prefix().c_str()));
    set_direct_solver_defaults(ksp);
    DELASSUS_PETSC(KSPSetFromOptions(ksp));
  }

  void view(PetscViewer viewer) const override {
    const std::string equation = formulation_ == "fb"
                                     ? std::string("Fischer-Burmeister")
                                     : "Alart-Curnier, rho " + rho_kind_ + " " + format_value(rho_);
    // One call per line: each PetscViewerASCIIPrintf starts with the viewer's indentation.
    std::ostringstream line;
    line << "NSN: semismooth Newton on " << equation << ", line search " << line_search_name_
         << " (c " << sufficient_ << ", at most " << max_line_search_steps_ << " reductions";
    if (line_search() == LineSearch::nonmonotone) line << ", memory " << memory_;
    line << "); iterations are Newton steps\n";
    PetscViewerASCIIPrintf(viewer, "%s", line.str().c_str());
    if (ksp_) {
      PetscViewerASCIIPushTab(viewer);
      KSPView(ksp_, viewer);
      PetscViewerASCIIPopTab(viewer);
    } else {
      PetscViewerASCIIPrintf(viewer, "  linear solver: KSP with prefix -%s (not set up yet)\n",
                             ksp_prefix().c_str());
    }
  }

  StrategyOutcome solve(const ContactProblem& problem, Vec impulse,
                        SolveContext& context) override {
    if (problem.dimension() == 2) return run<2>(problem, impulse, context);
    return run<3>(problem, impulse, context);
  }

 private:
  PetscErrorCode read_choice(PetscOptionItems* PetscOptionsObject, const char* name,
                             const char* help, std::string& value) {
    PetscFunctionBeginUser;
    char text[64];
    std::snprintf(text, sizeof text, "%s", value.c_str());
    PetscBool flag = PETSC_FALSE;
    PetscCall(
        PetscOptionsString(option_name(name).c_str(), help, "NSN", text, text, sizeof text, &flag));
    value = text;
    PetscFunctionReturn(0);
  }

  // The index of `value` in `names`, or Error naming the option and the allowed values.
  template <std::size_t N>
  int choice(const char* name, const std::string& value, const char* const (&names)[N]) const {
    std::string allowed;
    for (std::size_t i = 0; i < N; ++i) {
      if (value == names[i]) return static_cast<int>(i);
      allowed += (i ? ", " : "") + std::string(names[i]);
    }
    throw Error("option " + option_name(name) + ": value '" + value +
                "' is not allowed; must be one of: " + allowed);
  }
  RhoKind rho_kind() const {
    return static_cast<RhoKind>(choice("rho_kind", rho_kind_, kRhoKinds));
  }
  LineSearch line_search() const {
    return static_cast<LineSearch>(choice("linesearch", line_search_name_, kLineSearches));
  }

  std::string ksp_prefix() const { return options_prefix() + std::string(type()) + "_"; }

  // A new KSP (or the one kept from the last solve when the block pattern is the same).
  void set_up_linear_solver(const BlockRowMatrix& delassus, PetscInt contacts) {
    if (jacobian_ && ksp_ && jacobian_->fits(delassus)) return;
    jacobian_ = std::make_unique<NewtonJacobian>(delassus, contacts);
    ksp_.reset();
    DELASSUS_PETSC(KSPCreate(PETSC_COMM_SELF, ksp_.receive()));
    DELASSUS_PETSC(KSPSetOptionsPrefix(ksp_, ksp_prefix().c_str()));
    set_direct_solver_defaults(ksp_);
    DELASSUS_PETSC(KSPSetOperators(ksp_, jacobian_->matrix(), jacobian_->matrix()));
    DELASSUS_PETSC(KSPSetFromOptions(ksp_));
  }

  // ρ per contact (2 entries read by the law; `Dim` stored so the law's array has its length).
  template <int Dim>
  std::vector<double> weights(const BlockRowMatrix& delassus) const {
    const PetscInt contacts = delassus.block_rows();
    std::vector<double> rho(static_cast<std::size_t>(contacts) * Dim, rho_);
    if (rho_kind() == RhoKind::fixed) return rho;
    using Block = Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>;
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
      const Eigen::Map<const Block> w(delassus.diagonal_block(alpha));
      const double normal = w(0, 0);
      const double tangential = w.diagonal().template tail<Dim - 1>().mean();
      const double norm = w.norm();
      const double fallback = norm > 0.0 && std::isfinite(norm) ? rho_ / norm : rho_;
      const double rho_n = normal > 0.0 ? rho_ / normal : fallback;
      const double rho_t = tangential > 0.0 ? rho_ / tangential : fallback;
      rho[alpha * Dim] = rho_n;
      for (int k = 1; k < Dim; ++k) rho[alpha * Dim + k] = rho_t;
    }
    return rho;
  }

  template <int Dim>
  StrategyOutcome run(const ContactProblem& problem, Vec impulse, SolveContext& context) {
    const BlockRowMatrix delassus(problem.delassus(), Dim);
    set_up_linear_solver(delassus, problem.contacts());
    NewtonResidual<Dim> residual_at(problem, weights<Dim>(delassus),
                                    choice("formulation", formulation_, kFormulations) == 1);
    OwnedVec residual = create_impulse_vector(problem), direction = create_impulse_vector(problem),
             trial = create_impulse_vector(problem), work = create_impulse_vector(problem);

    StrategyOutcome outcome;
    outcome.reason = ConvergedReason::diverged_max_it;
    if (context.measure_error(impulse, 0) <= context.tolerance()) {
      outcome.reason = ConvergedReason::converged_error_tol;
      return outcome;
    }
    const LineSearch line_search_kind = line_search();
    std::deque<double> recent;  // last merits, for the non-monotone test
    for (int iteration = 1; iteration <= context.max_iterations(); ++iteration) {
      const double merit = residual_at(impulse, residual);
      if (!std::isfinite(merit)) {
        outcome.reason = ConvergedReason::diverged_nan;
        outcome.message = "NaN or Inf in the residual at iteration " + std::to_string(iteration);
        return outcome;
      }
      recent.push_back(merit);
      while (static_cast<int>(recent.size()) > memory_) recent.pop_front();

      jacobian_->fill<Dim>(delassus, residual_at.a, residual_at.b);
      if (!newton_direction(residual, direction, iteration, outcome)) return outcome;
      const double slope = descent_slope(residual, direction, work);
      const double reference = line_search_kind == LineSearch::nonmonotone
                                   ? *std::max_element(recent.begin(), recent.end())
                                   : merit;
      const LineSearchResult step =
          search_line(residual_at, impulse, direction, trial, work, merit, reference, slope);
      if (!step.accepted) {
        outcome.reason = ConvergedReason::diverged_breakdown;
        std::ostringstream text;
        text << "line search failed at iteration " << iteration << ", merit " << merit << ", slope "
             << slope << ", last trial merit " << step.trial_merit << " at step " << step.step;
        outcome.message = text.str();
        return outcome;
      }
      DELASSUS_PETSC(VecCopy(trial, impulse));
      outcome.iterations = iteration;
      if (context.measure_error(impulse, iteration) <= context.tolerance()) {
        outcome.reason = ConvergedReason::converged_error_tol;
        return outcome;
      }
      if (context.out_of_time()) {
        outcome.reason = ConvergedReason::diverged_max_time;
        outcome.message = "time budget spent after " + std::to_string(iteration) + " Newton steps";
        return outcome;
      }
    }
    outcome.message = "no convergence in " + std::to_string(outcome.iterations) + " Newton steps";
    return outcome;
  }

  // d from J d = −Φ (`residual` holds Φ, and holds it again on return). False, with the reason
  // in `outcome`, when the linear solve fails.
  bool newton_direction(Vec residual, Vec direction, int iteration, StrategyOutcome& outcome) {
    DELASSUS_PETSC(VecScale(residual, -1.0));  // right-hand side −Φ
    // Some factor packages (KLU) report a singular matrix as an error, not as a PC failure.
    try {
      DELASSUS_PETSC(KSPSolve(ksp_, residual, direction));
    } catch (const Error& failure) {
      outcome.reason = ConvergedReason::diverged_breakdown;
      outcome.message =
          "linear solve failed at iteration " + std::to_string(iteration) + ": " + failure.what();
      return false;
    }
    DELASSUS_PETSC(VecScale(residual, -1.0));
    KSPConvergedReason ksp_reason = KSP_CONVERGED_ITERATING;
    DELASSUS_PETSC(KSPGetConvergedReason(ksp_, &ksp_reason));
    if (ksp_reason >= 0) return true;
    outcome.reason = ConvergedReason::diverged_breakdown;
    outcome.message = "linear solve failed at iteration " + std::to_string(iteration) +
                      ": KSP reason " + KSPConvergedReasons[ksp_reason];
    if (ksp_reason == KSP_DIVERGED_PC_FAILED) {
      PC pc = nullptr;
      PCFailedReason pc_reason = PC_NOERROR;
      DELASSUS_PETSC(KSPGetPC(ksp_, &pc));
      DELASSUS_PETSC(PCGetFailedReason(pc, &pc_reason));
      outcome.message += std::string(" (") + PCFailedReasons[pc_reason] + ")";
    }
    return false;
  }

  // The slope Φᵀ J d of θ along d; where d is no descent direction (an inexact KSP answer), d
  // becomes −JᵀΦ, the steepest descent of θ, with slope −‖JᵀΦ‖².
  double descent_slope(Vec residual, Vec direction, Vec work) const {
    PetscScalar slope = 0.0;
    DELASSUS_PETSC(MatMult(jacobian_->matrix(), direction, work));
    DELASSUS_PETSC(VecDot(work, residual, &slope));
    if (!(slope < 0.0)) {
      DELASSUS_PETSC(MatMultTranspose(jacobian_->matrix(), residual, direction));
      DELASSUS_PETSC(VecScale(direction, -1.0));
      PetscReal norm = 0.0;
      DELASSUS_PETSC(VecNorm(direction, NORM_2, &norm));
      slope = -norm * norm;
    }
    return PetscRealPart(slope);
  }

  struct LineSearchResult {
    bool accepted = false;
    double step = 1.0;
    double trial_merit = 0.0;
  };

  // trial = r + t d with t from the chosen rule against `reference` (θ(r), or the max of the
  // recent merits for the non-monotone rule); `work` takes the trial residual.
  template <int Dim>
  LineSearchResult search_line(NewtonResidual<Dim>& residual_at, Vec impulse, Vec direction,
                               Vec trial, Vec work, double merit, double reference,
                               double slope) const {
    const bool goldstein = line_search() == LineSearch::goldstein;
    LineSearchResult result;
    result.trial_merit = merit;
    double low = 0.0, high = 1.0;
    for (int reduction = 0; reduction <= max_line_search_steps_; ++reduction) {
      DELASSUS_PETSC(VecWAXPY(trial, result.step, direction, impulse));
      result.trial_merit = residual_at(trial, work);
      const double step = result.step, trial_merit = result.trial_merit;
      if (std::isfinite(trial_merit) && trial_merit <= reference + sufficient_ * step * slope) {
        if (!goldstein || step == 1.0 ||
            trial_merit >= merit + (1.0 - sufficient_) * step * slope) {
          result.accepted = true;
          return result;
        }
        low = step;  // Goldstein: too short a step, move up towards the last too-long one
      } else {
        high = step;
      }
      result.step = goldstein ? 0.5 * (low + high) : 0.5 * step;
    }
    return result;
  }

  std::string rho_kind_ = "diagonal";
  double rho_ = 1.0;
  std::string formulation_ = "ac";
  std::string line_search_name_ = "armijo";
  int memory_ = 5;
  double sufficient_ = 1e-4;
  int max_line_search_steps_ = 40;
  std::unique_ptr<NewtonJacobian> jacobian_;
  OwnedKsp ksp_;
};

}  // namespace

extern const StrategyRegistration nsn_strategy = {
    "nsn", "semismooth Newton on Alart-Curnier, Jacobian as a PETSc Mat, KSP solves, line search",
    [] { return std::unique_ptr<SolverStrategy>(std::make_unique<SemismoothNewtonStrategy>()); }};

}  // namespace delassus
