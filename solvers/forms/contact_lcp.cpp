#include "solvers/forms/contact_lcp.hpp"

#include "solvers/error.hpp"
#include "solvers/forms/block_row_matrix.hpp"
#include "solvers/vector_values.hpp"

#include <algorithm>

namespace delassus {

namespace {

// Each contact's LcpForm, and offset[α], the first of contact α's unknowns (offset[contacts] = n).
struct LawForms {
  std::vector<LcpForm> forms;
  std::vector<PetscInt> offset;
};

LawForms law_lcp_forms(const ContactProblem& problem) {
  const PetscInt contacts = problem.contacts();
  const auto friction = problem.friction();
  LawForms result;
  result.forms.reserve(contacts);
  result.offset.assign(contacts + 1, 0);
  for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
    auto form = problem.law(alpha).lcp_form(friction[alpha]);
    if (!form)
      throw Error("contact " + std::to_string(alpha) + ": law " +
                  std::string(problem.law(alpha).name()) +
                  " with mu = " + std::to_string(friction[alpha]) +
                  " has no LCP form (the law is not polyhedral, as a 3D friction cone, or its form "
                  "would overflow, as a cohesive zone spring with 1/(k jump_rate) beyond range)");
    const Eigen::Index slack_entries = form->slack_offset.size();
    if (slack_entries != 0 && slack_entries != form->unknowns())
      throw Error("contact " + std::to_string(alpha) + ": law " +
                  std::string(problem.law(alpha).name()) + " gives a slack offset of " +
                  std::to_string(slack_entries) + " entries; must be empty or " +
                  std::to_string(form->unknowns()) + " (its unknowns)");
    result.offset[alpha + 1] = result.offset[alpha] + form->unknowns();
    result.forms.push_back(std::move(*form));
  }
  return result;
}

// M_αβ = C_α W_αβ P_β (+ D_α on the diagonal); the blocks of W, dense per contact pair, give
// the pattern of M block for block.
OwnedMat lcp_matrix(const ContactProblem& problem, const LawForms& laws) {
  const int d = problem.dimension();
  const PetscInt contacts = problem.contacts();
  const auto& forms = laws.forms;
  const auto& offset = laws.offset;
  const PetscInt n = offset[contacts];
  const BlockRowMatrix delassus(problem.delassus(), d);
  std::vector<PetscInt> row_nonzeros(n, 0);
  for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
    PetscInt width = forms[alpha].unknowns();
    for (PetscInt k = delassus.row_begin(alpha); k < delassus.row_end(alpha); ++k)
      width += forms[delassus.block_column(k)].unknowns();
    for (PetscInt i = offset[alpha]; i < offset[alpha + 1]; ++i) row_nonzeros[i] = width;
  }
  OwnedMat matrix;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix.receive()));
  DELASSUS_PETSC(MatSetSizes(matrix, n, n, n, n));
  DELASSUS_PETSC(MatSetType(matrix, MATSEQAIJ));
  DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix, 0, row_nonzeros.data()));

  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto add_block = [&](PetscInt alpha, PetscInt beta, const RowMajor& block) {
    std::vector<PetscInt> rows(block.rows()), columns(block.cols());
    for (Eigen::Index i = 0; i < block.rows(); ++i) rows[i] = offset[alpha] + i;
    for (Eigen::Index j = 0; j < block.cols(); ++j) columns[j] = offset[beta] + j;
    DELASSUS_PETSC(MatSetValues(matrix, static_cast<PetscInt>(rows.size()), rows.data(),
                                static_cast<PetscInt>(columns.size()), columns.data(), block.data(),
                                INSERT_VALUES));
  };
  for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
    const Eigen::Map<const RowMajor> diagonal(delassus.diagonal_block(alpha), d, d);
    add_block(alpha, alpha,
              forms[alpha].slack_from_velocity * diagonal * forms[alpha].impulse_from_unknowns +
                  forms[alpha].slack_from_unknowns);
    for (PetscInt k = delassus.row_begin(alpha); k < delassus.row_end(alpha); ++k) {
      const PetscInt beta = delassus.block_column(k);
      const Eigen::Map<const RowMajor> block(delassus.block(k), d, d);
      add_block(alpha, beta,
                forms[alpha].slack_from_velocity * block * forms[beta].impulse_from_unknowns);
    }
  }
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  return matrix;
}

// q + W e, e the stacked impulse offsets (one MatMult, only when some law has one).
std::vector<double> offset_free_velocity(const ContactProblem& problem, const LawForms& laws) {
  const int d = problem.dimension();
  std::vector<double> q = vector_values(problem.free_velocity());
  std::vector<double> offset_values(problem.size(), 0.0);
  bool any_offset = false;
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    const Eigen::VectorXd& e = laws.forms[alpha].impulse_offset;
    if (e.size() == 0) continue;
    if (e.size() != d)
      throw Error("contact " + std::to_string(alpha) + ": law " +
                  std::string(problem.law(alpha).name()) + " gives an impulse offset of " +
                  std::to_string(e.size()) + " entries; must be empty or " + std::to_string(d));
    std::copy(e.data(), e.data() + d, offset_values.begin() + alpha * d);
    any_offset = any_offset || !e.isZero(0.0);
  }
  if (any_offset) {
    const OwnedVec offset_vector = vector_from_values(offset_values, d);
    OwnedVec shift;
    DELASSUS_PETSC(VecDuplicate(offset_vector, shift.receive()));
    DELASSUS_PETSC(MatMult(problem.delassus(), offset_vector, shift));
    const std::vector<double> shift_values = vector_values(shift);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += shift_values[i];
  }
  return q;
}

// q̂_α = C_α (q + W e)_α + c_α.
std::vector<double> lcp_constant(const ContactProblem& problem, const LawForms& laws) {
  const int d = problem.dimension();
  const std::vector<double> q = offset_free_velocity(problem, laws);
  std::vector<double> constant(laws.offset.back());
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    const LcpForm& form = laws.forms[alpha];
    Eigen::VectorXd block =
        form.slack_from_velocity * Eigen::Map<const Eigen::VectorXd>(q.data() + alpha * d, d);
    if (form.slack_offset.size() > 0) block += form.slack_offset;
    std::copy(block.data(), block.data() + block.size(), constant.begin() + laws.offset[alpha]);
  }
  return constant;
}

}  // namespace

ContactLcp contact_problem_as_lcp(const ContactProblem& problem) {
  LawForms laws = law_lcp_forms(problem);
  OwnedMat matrix = lcp_matrix(problem, laws);
  const std::vector<double> constant = lcp_constant(problem, laws);
  ContactLcp form{LcpProblem(std::move(matrix), vector_from_values(constant, 1)),
                  std::move(laws.offset),
                  {},
                  {}};
  form.impulse_from_unknowns.reserve(problem.contacts());
  form.impulse_offset.reserve(problem.contacts());
  for (auto& law_form : laws.forms) {
    form.impulse_from_unknowns.push_back(std::move(law_form.impulse_from_unknowns));
    form.impulse_offset.push_back(std::move(law_form.impulse_offset));
  }
  form.lcp.title = problem.title;
  form.lcp.description = "LCP form of a contact problem: " + problem.description;
  return form;
}

void impulse_from_lcp_unknowns(const ContactLcp& form, Vec unknowns, Vec impulse) {
  const PetscScalar* z = nullptr;
  PetscScalar* r = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(unknowns, &z));
  DELASSUS_PETSC(VecGetArray(impulse, &r));
  for (std::size_t alpha = 0; alpha < form.impulse_from_unknowns.size(); ++alpha) {
    const Eigen::MatrixXd& p = form.impulse_from_unknowns[alpha];
    Eigen::Map<Eigen::VectorXd> r_alpha(r + alpha * p.rows(), p.rows());
    r_alpha = p * Eigen::Map<const Eigen::VectorXd>(z + form.unknown_offset[alpha], p.cols());
    if (alpha < form.impulse_offset.size() && form.impulse_offset[alpha].size() > 0)
      r_alpha += form.impulse_offset[alpha];
  }
  DELASSUS_PETSC(VecRestoreArray(impulse, &r));
  DELASSUS_PETSC(VecRestoreArrayRead(unknowns, &z));
}

void lcp_unknowns_from_impulse(const ContactLcp& form, Vec impulse, Vec unknowns) {
  const PetscScalar* r = nullptr;
  PetscScalar* z = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(impulse, &r));
  DELASSUS_PETSC(VecGetArray(unknowns, &z));
  for (std::size_t alpha = 0; alpha < form.impulse_from_unknowns.size(); ++alpha) {
    const Eigen::MatrixXd& p = form.impulse_from_unknowns[alpha];
    Eigen::VectorXd target = Eigen::Map<const Eigen::VectorXd>(r + alpha * p.rows(), p.rows());
    if (alpha < form.impulse_offset.size() && form.impulse_offset[alpha].size() > 0)
      target -= form.impulse_offset[alpha];
    const Eigen::VectorXd local = p.completeOrthogonalDecomposition().solve(target).cwiseMax(0.0);
    std::copy(local.data(), local.data() + local.size(), z + form.unknown_offset[alpha]);
  }
  DELASSUS_PETSC(VecRestoreArray(unknowns, &z));
  DELASSUS_PETSC(VecRestoreArrayRead(impulse, &r));
}

}  // namespace delassus
