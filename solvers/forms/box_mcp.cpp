#include "solvers/forms/box_mcp.hpp"

#include "solvers/error.hpp"
#include "solvers/forms/block_row_matrix.hpp"
#include "solvers/vector_values.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace delassus {

OwnedVec BoxMcp::create_unknowns() const {
  OwnedVec vector;
  DELASSUS_PETSC(VecCreateSeq(PETSC_COMM_SELF, size_, vector.receive()));
  DELASSUS_PETSC(VecSet(vector, 0.0));
  return vector;
}

void BoxMcp::bounds(Vec lower, Vec upper) const {
  PetscScalar *l = nullptr, *u = nullptr;
  DELASSUS_PETSC(VecGetArray(lower, &l));
  DELASSUS_PETSC(VecGetArray(upper, &u));
  for (PetscInt i = 0; i < size_; ++i) {
    l[i] = lower_.empty() ? 0.0 : lower_[i];
    u[i] = upper_.empty() ? PETSC_INFINITY : upper_[i];
  }
  DELASSUS_PETSC(VecRestoreArray(upper, &u));
  DELASSUS_PETSC(VecRestoreArray(lower, &l));
}

namespace {

// F(x) = M x + q on [0, ∞), the Jacobian is M. The solvers get a copy of M, refreshed at every
// Jacobian evaluation: the semismooth methods (vinewtonssls, Tao ssils/ssfls) turn the Jacobian
// of F into that of their Fischer–Burmeister reformulation in place (row scaling plus a
// diagonal), which must touch neither the problem's M nor the next iteration's Jacobian. The
// copy also carries every diagonal entry, explicit zeros included, as PETSc's LU requires.
class LinearMcp : public BoxMcp {
 public:
  void function(Vec unknowns, Vec function) override {
    DELASSUS_PETSC(MatMultAdd(matrix(), unknowns, constant(), function));
  }
  Mat jacobian_matrix() override {
    if (!jacobian_) {
      DELASSUS_PETSC(MatDuplicate(matrix(), MAT_COPY_VALUES, jacobian_.receive()));
      DELASSUS_PETSC(MatSetOption(jacobian_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
      OwnedVec zero;
      DELASSUS_PETSC(MatCreateVecs(jacobian_, zero.receive(), nullptr));
      DELASSUS_PETSC(VecSet(zero, 0.0));
      DELASSUS_PETSC(MatDiagonalSet(jacobian_, zero, ADD_VALUES));
    }
    return jacobian_;
  }
  void jacobian(Vec) override {
    DELASSUS_PETSC(MatCopy(matrix(), jacobian_matrix(), SUBSET_NONZERO_PATTERN));
  }
  bool is_linear() const override { return true; }
  Vec linear_constant() const override { return constant(); }
  Mat linear_matrix() const override { return matrix(); }

 protected:
  virtual Mat matrix() const = 0;
  virtual Vec constant() const = 0;

 private:
  OwnedMat jacobian_;
};

class LcpMcp final : public LinearMcp {
 public:
  explicit LcpMcp(const LcpProblem& problem) : problem_(problem) { size_ = problem.size(); }
  std::string_view form() const override { return "lcp"; }
  void unknowns_from_driver(Vec driver, Vec unknowns) const override {
    DELASSUS_PETSC(VecCopy(driver, unknowns));
  }
  void driver_from_unknowns(Vec unknowns, Vec driver) const override {
    DELASSUS_PETSC(VecCopy(unknowns, driver));
  }

 private:
  Mat matrix() const override { return problem_.matrix(); }
  Vec constant() const override { return problem_.constant(); }
  const LcpProblem& problem_;
};

// 2D friction through the exact LCP of contact_lcp.hpp.
class ContactLcpMcp final : public LinearMcp {
 public:
  explicit ContactLcpMcp(ContactLcp form) : form_(std::move(form)) { size_ = form_.lcp.size(); }
  std::string_view form() const override { return "lcp"; }
  void unknowns_from_driver(Vec driver, Vec unknowns) const override {
    lcp_unknowns_from_impulse(form_, driver, unknowns);
  }
  void driver_from_unknowns(Vec unknowns, Vec driver) const override {
    impulse_from_lcp_unknowns(form_, unknowns, driver);
  }

 private:
  Mat matrix() const override { return form_.lcp.matrix(); }
  Vec constant() const override { return form_.lcp.constant(); }
  ContactLcp form_;
};

// Frictionless Signorini: r_n ⊥ W_nn r_n + q_n, r_t = 0. Smaller than the 3-unknown 2D LCP and
// free of its μ = 0 degeneracy; symmetric, so also the bound-constrained QP.
class NormalMcp final : public LinearMcp {
 public:
  explicit NormalMcp(const ContactProblem& problem) : dimension_(problem.dimension()) {
    size_ = problem.contacts();
    OwnedIS normals;
    DELASSUS_PETSC(ISCreateStride(PETSC_COMM_SELF, size_, 0, dimension_, normals.receive()));
    DELASSUS_PETSC(MatCreateSubMatrix(problem.delassus(), normals, normals, MAT_INITIAL_MATRIX,
                                      normal_delassus_.receive()));
    const std::vector<double> q = vector_values(problem.free_velocity());
    std::vector<double> normal_q(size_);
    for (PetscInt alpha = 0; alpha < size_; ++alpha) normal_q[alpha] = q[alpha * dimension_];
    normal_free_velocity_ = vector_from_values(normal_q, 1);
  }
  std::string_view form() const override { return "normal"; }
  void unknowns_from_driver(Vec driver, Vec unknowns) const override {
    const PetscScalar* r = nullptr;
    PetscScalar* x = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(driver, &r));
    DELASSUS_PETSC(VecGetArray(unknowns, &x));
    for (PetscInt alpha = 0; alpha < size_; ++alpha)
      x[alpha] = std::max(0.0, PetscRealPart(r[alpha * dimension_]));
    DELASSUS_PETSC(VecRestoreArray(unknowns, &x));
    DELASSUS_PETSC(VecRestoreArrayRead(driver, &r));
  }
  void driver_from_unknowns(Vec unknowns, Vec driver) const override {
    const PetscScalar* x = nullptr;
    PetscScalar* r = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(unknowns, &x));
    DELASSUS_PETSC(VecGetArray(driver, &r));
    for (PetscInt alpha = 0; alpha < size_; ++alpha) {
      r[alpha * dimension_] = x[alpha];
      for (int k = 1; k < dimension_; ++k) r[alpha * dimension_ + k] = 0.0;
    }
    DELASSUS_PETSC(VecRestoreArray(driver, &r));
    DELASSUS_PETSC(VecRestoreArrayRead(unknowns, &x));
  }

 private:
  using OwnedIS = PetscOwner<IS, ISDestroy>;
  Mat matrix() const override { return normal_delassus_; }
  Vec constant() const override { return normal_free_velocity_; }
  int dimension_;
  OwnedMat normal_delassus_;
  OwnedVec normal_free_velocity_;
};

// 2D friction as an MCP over the box r_n ∈ [0, ∞), s ∈ [−1, 1], with r_t = μ r_n s and
// F = (u_n, u_t), u = W r(x) + q. Why F_s = u_t (not −u_t): at the lower bound s = −1 the MCP
// asks F_s ≥ 0, i.e. u_t ≥ 0, and the law there gives r_t = −μ r_n, which opposes u_t ≥ 0 —
// sliding in +t; at the upper bound s = +1 it asks u_t ≤ 0 with r_t = +μ r_n, sliding in −t;
// inside, u_t = 0 (sticking). With r_n ≥ 0 ⊥ u_n ≥ 0 this is Signorini–Coulomb exactly.
// Degeneracy: at r_n = 0 the impulse does not depend on s (∂r/∂s = 0), so the exact Jacobian
// has a zero column while s is free, and a start from r = 0 has every such column zero. Two
// safeguards: (1) the Jacobian uses μ max(r_n, ε) for ∂r_t/∂s, ε = 1e-10 × the problem's
// impulse scale ‖q‖∞ / max|W|: where r_n < ε the Newton step then drives s to the bound that
// opposes u_t, which is what the law asks of a contact about to close (exact wherever r_n ≥ ε);
// (2) the start point puts s of contacts with r_n = 0 at that bound already, s = −sign(u_t).
// Where μ = 0, s is pinned to [0, 0].
class FrictionBoxMcp final : public BoxMcp {
  // ε of the degeneracy safeguard, relative to the impulse scale ‖q‖∞ / max|W|.
  static constexpr double normal_floor_ratio = 1e-10;

 public:
  explicit FrictionBoxMcp(const ContactProblem& problem)
      : problem_(problem),
        delassus_(problem.delassus(), 2),
        friction_(problem.friction().begin(), problem.friction().end()) {
    const PetscInt contacts = problem.contacts();
    size_ = 2 * contacts;
    lower_.assign(size_, 0.0);
    upper_.assign(size_, PETSC_INFINITY);
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
      const bool frictionless = friction_[alpha] == 0.0;
      lower_[2 * alpha + 1] = frictionless ? 0.0 : -1.0;
      upper_[2 * alpha + 1] = frictionless ? 0.0 : 1.0;
    }
    impulse_ = create_impulse_vector(problem);
    velocity_ = create_impulse_vector(problem);
    PetscReal q_size = 0.0, w_size = 0.0;
    DELASSUS_PETSC(VecNorm(problem.free_velocity(), NORM_INFINITY, &q_size));
    DELASSUS_PETSC(MatNorm(problem.delassus(), NORM_MAX, &w_size));
    normal_floor_ = w_size > 0.0 ? normal_floor_ratio * q_size / w_size : 0.0;

    // The Jacobian's pattern is that of W's 2×2 blocks, complete: J_αβ = W_αβ D_β.
    std::vector<PetscInt> row_nonzeros(size_);
    for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
      const PetscInt width = 2 * (1 + delassus_.row_end(alpha) - delassus_.row_begin(alpha));
      row_nonzeros[2 * alpha] = row_nonzeros[2 * alpha + 1] = width;
    }
    DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, jacobian_.receive()));
    DELASSUS_PETSC(MatSetSizes(jacobian_, size_, size_, size_, size_));
    DELASSUS_PETSC(MatSetType(jacobian_, MATSEQAIJ));
    DELASSUS_PETSC(MatSeqAIJSetPreallocation(jacobian_, 0, row_nonzeros.data()));
    DELASSUS_PETSC(MatSetOption(jacobian_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
    OwnedVec zero = create_unknowns();
    jacobian(zero);
  }

  std::string_view form() const override { return "box"; }
  bool is_linear() const override { return false; }
  Mat jacobian_matrix() override { return jacobian_; }

  void function(Vec unknowns, Vec function) override {
    driver_from_unknowns(unknowns, impulse_);
    // F = u: same layout (r_n, s) ↔ (u_n, u_t), contact by contact.
    DELASSUS_PETSC(MatMultAdd(problem_.delassus(), impulse_, problem_.free_velocity(), function));
  }

  void jacobian(Vec unknowns) override {
    using Block = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;
    const PetscScalar* x = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(unknowns, &x));
    // ∂r_β/∂x_β = [[1, 0], [μ s, μ r_n]].
    auto impulse_derivative = [&](PetscInt beta) {
      Block d;
      const double mu = friction_[beta];
      d << 1.0, 0.0, mu * x[2 * beta + 1], mu * std::max(x[2 * beta], normal_floor_);
      return d;
    };
    for (PetscInt alpha = 0; alpha < problem_.contacts(); ++alpha) {
      const PetscInt rows[2] = {2 * alpha, 2 * alpha + 1};
      auto put = [&](PetscInt beta, const double* w) {
        const Block block = Eigen::Map<const Block>(w) * impulse_derivative(beta);
        const PetscInt columns[2] = {2 * beta, 2 * beta + 1};
        DELASSUS_PETSC(MatSetValues(jacobian_, 2, rows, 2, columns, block.data(), INSERT_VALUES));
      };
      put(alpha, delassus_.diagonal_block(alpha));
      for (PetscInt k = delassus_.row_begin(alpha); k < delassus_.row_end(alpha); ++k)
        put(delassus_.block_column(k), delassus_.block(k));
    }
    DELASSUS_PETSC(VecRestoreArrayRead(unknowns, &x));
    DELASSUS_PETSC(MatAssemblyBegin(jacobian_, MAT_FINAL_ASSEMBLY));
    DELASSUS_PETSC(MatAssemblyEnd(jacobian_, MAT_FINAL_ASSEMBLY));
  }

  // r_n as given (clipped at 0), s = r_t / (μ r_n) clipped to [−1, 1]; where r_n = 0,
  // s = −sign(u_t) (see the degeneracy note above).
  void unknowns_from_driver(Vec driver, Vec unknowns) const override {
    DELASSUS_PETSC(MatMultAdd(problem_.delassus(), driver, problem_.free_velocity(), velocity_));
    const PetscScalar *r = nullptr, *u = nullptr;
    PetscScalar* x = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(driver, &r));
    DELASSUS_PETSC(VecGetArrayRead(velocity_, &u));
    DELASSUS_PETSC(VecGetArray(unknowns, &x));
    for (PetscInt alpha = 0; alpha < problem_.contacts(); ++alpha) {
      const double normal = std::max(0.0, PetscRealPart(r[2 * alpha]));
      const double bound = friction_[alpha] * normal;
      const double slip = PetscRealPart(u[2 * alpha + 1]);
      x[2 * alpha] = normal;
      if (friction_[alpha] == 0.0)
        x[2 * alpha + 1] = 0.0;
      else if (bound > 0.0)
        x[2 * alpha + 1] = std::clamp(PetscRealPart(r[2 * alpha + 1]) / bound, -1.0, 1.0);
      else
        x[2 * alpha + 1] = slip > 0.0 ? -1.0 : (slip < 0.0 ? 1.0 : 0.0);
    }
    DELASSUS_PETSC(VecRestoreArrayRead(velocity_, &u));
    DELASSUS_PETSC(VecRestoreArray(unknowns, &x));
    DELASSUS_PETSC(VecRestoreArrayRead(driver, &r));
  }

  void driver_from_unknowns(Vec unknowns, Vec driver) const override {
    const PetscScalar* x = nullptr;
    PetscScalar* r = nullptr;
    DELASSUS_PETSC(VecGetArrayRead(unknowns, &x));
    DELASSUS_PETSC(VecGetArray(driver, &r));
    for (PetscInt alpha = 0; alpha < problem_.contacts(); ++alpha) {
      r[2 * alpha] = x[2 * alpha];
      r[2 * alpha + 1] = friction_[alpha] * x[2 * alpha] * x[2 * alpha + 1];
    }
    DELASSUS_PETSC(VecRestoreArray(driver, &r));
    DELASSUS_PETSC(VecRestoreArrayRead(unknowns, &x));
  }

 private:
  const ContactProblem& problem_;
  BlockRowMatrix delassus_;
  std::vector<double> friction_;
  OwnedVec impulse_;           // r(x), scratch of function()
  OwnedVec velocity_;          // u of the start value, scratch of unknowns_from_driver()
  double normal_floor_ = 0.0;  // ε of the degeneracy safeguard
  OwnedMat jacobian_;
};

class ScaledMcp final : public BoxMcp {
 public:
  explicit ScaledMcp(BoxMcp& inner) : inner_(inner) {
    size_ = inner.size();
    OwnedVec lower = inner.create_unknowns(), upper = inner.create_unknowns();
    inner.bounds(lower, upper);
    const std::vector<double> l = vector_values(lower), u = vector_values(upper);

    OwnedVec zero = inner.create_unknowns(), f = inner.create_unknowns();
    inner.function(zero, f);
    inner.jacobian(zero);
    PetscReal f_size = 0.0, j_size = 0.0;
    DELASSUS_PETSC(VecNorm(f, NORM_INFINITY, &f_size));
    DELASSUS_PETSC(MatNorm(inner.jacobian_matrix(), NORM_MAX, &j_size));
    function_scale_ = f_size > 0.0 ? f_size : 1.0;
    const double unknown_scale = j_size > 0.0 ? function_scale_ / j_size : 1.0;

    std::vector<double> column_scale(size_);
    lower_.resize(size_);
    upper_.resize(size_);
    for (PetscInt i = 0; i < size_; ++i) {
      column_scale[i] = u[i] >= PETSC_INFINITY ? unknown_scale : 1.0;
      lower_[i] = l[i] / column_scale[i];
      upper_[i] = u[i] >= PETSC_INFINITY ? PETSC_INFINITY : u[i] / column_scale[i];
    }
    column_scale_ = vector_from_values(column_scale, 1);
    DELASSUS_PETSC(VecDuplicate(column_scale_, row_scale_.receive()));
    DELASSUS_PETSC(VecSet(row_scale_, 1.0 / function_scale_));
    DELASSUS_PETSC(VecDuplicate(column_scale_, unscaled_.receive()));
    if (inner.is_linear()) {
      DELASSUS_PETSC(VecDuplicate(inner.linear_constant(), constant_.receive()));
      DELASSUS_PETSC(VecCopy(inner.linear_constant(), constant_));
      DELASSUS_PETSC(VecScale(constant_, 1.0 / function_scale_));
    }
  }

  std::string_view form() const override { return inner_.form(); }
  bool is_linear() const override { return inner_.is_linear(); }
  Mat linear_matrix() const override { return nullptr; }  // M̂ lives only in jacobian_matrix()
  Vec linear_constant() const override { return constant_; }
  Mat jacobian_matrix() override { return inner_.jacobian_matrix(); }

  void function(Vec unknowns, Vec function) override {
    unscale(unknowns);
    inner_.function(unscaled_, function);
    DELASSUS_PETSC(VecScale(function, 1.0 / function_scale_));
  }
  // Ĵ = J(σ x̂) diag(σ) / φ.
  void jacobian(Vec unknowns) override {
    unscale(unknowns);
    inner_.jacobian(unscaled_);
    DELASSUS_PETSC(MatDiagonalScale(inner_.jacobian_matrix(), row_scale_, column_scale_));
  }
  void unknowns_from_driver(Vec driver, Vec unknowns) const override {
    inner_.unknowns_from_driver(driver, unknowns);
    DELASSUS_PETSC(VecPointwiseDivide(unknowns, unknowns, column_scale_));
  }
  void driver_from_unknowns(Vec unknowns, Vec driver) const override {
    unscale(unknowns);
    inner_.driver_from_unknowns(unscaled_, driver);
  }

 private:
  void unscale(Vec unknowns) const {
    DELASSUS_PETSC(VecPointwiseMult(unscaled_, unknowns, column_scale_));
  }
  BoxMcp& inner_;
  double function_scale_ = 1.0;
  OwnedVec column_scale_, row_scale_, unscaled_, constant_;
};

bool is_signorini_coulomb(const InteractionLaw& law) {
  return law.name() == "signorini_coulomb_2d" || law.name() == "signorini_coulomb_3d";
}

}  // namespace

std::unique_ptr<BoxMcp> make_lcp_mcp(const LcpProblem& problem) {
  return std::make_unique<LcpMcp>(problem);
}

std::unique_ptr<BoxMcp> make_scaled_mcp(BoxMcp& inner) {
  return std::make_unique<ScaledMcp>(inner);
}

bool is_frictionless_signorini(const ContactProblem& problem) {
  const auto friction = problem.friction();
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha)
    if (friction[alpha] != 0.0 || !is_signorini_coulomb(problem.law(alpha))) return false;
  return true;
}

std::unique_ptr<BoxMcp> make_contact_mcp(const ContactProblem& problem, ContactMcpForm form,
                                         const std::string& option_name) {
  if (is_frictionless_signorini(problem)) return std::make_unique<NormalMcp>(problem);
  const auto friction = problem.friction();
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha)
    if (!problem.law(alpha).lcp_form(friction[alpha])) {
      if (!is_signorini_coulomb(problem.law(alpha)))
        throw Error("option " + option_name + ": law " + std::string(problem.law(alpha).name()) +
                    " of contact " + std::to_string(alpha) +
                    " has no box or LCP form; use nsgs, nsn or prox");
      throw Error("option " + option_name + ": " + std::to_string(problem.dimension()) +
                  "D friction (mu > 0) has no box or LCP form; use nsgs, nsn or prox (contact " +
                  std::to_string(alpha) + ", law " + std::string(problem.law(alpha).name()) +
                  ", mu = " + std::to_string(friction[alpha]) + ")");
    }
  if (form == ContactMcpForm::lcp)
    return std::make_unique<ContactLcpMcp>(contact_problem_as_lcp(problem));
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha)
    if (problem.law(alpha).name() != "signorini_coulomb_2d")
      throw Error("option " + option_name +
                  ": value box needs 2D Signorini-Coulomb laws; contact " + std::to_string(alpha) +
                  " has law " + std::string(problem.law(alpha).name()) + "; use " + option_name +
                  " lcp");
  return std::make_unique<FrictionBoxMcp>(problem);
}

McpErrorWatch::McpErrorWatch(const BoxMcp& mcp, SolveContext& context, Vec driver_like)
    : mcp_(mcp), context_(context) {
  DELASSUS_PETSC(VecDuplicate(driver_like, judged_.receive()));
}

double McpErrorWatch::measure(Vec unknowns, PetscInt iteration, bool fresh) {
  if (measured_iteration_ == iteration && !fresh) return error_;
  mcp_.driver_from_unknowns(unknowns, judged_);
  error_ = context_.measure_error(judged_, static_cast<int>(iteration));
  measured_iteration_ = iteration;
  if (error_ <= context_.tolerance()) met_tolerance_ = true;
  return error_;
}

}  // namespace delassus
