#include "solvers/lcp_problem.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <limits>

namespace delassus {

LcpProblem::LcpProblem(OwnedMat matrix, OwnedVec constant)
    : matrix_(std::move(matrix)), constant_(std::move(constant)) {
  if (!matrix_ || !constant_) throw Error("an LCP needs both M and q");
  PetscInt rows = 0, columns = 0, length = 0;
  DELASSUS_PETSC(MatGetSize(matrix_, &rows, &columns));
  DELASSUS_PETSC(VecGetSize(constant_, &length));
  if (rows != columns)
    throw Error("LCP matrix M is " + std::to_string(rows) + " x " + std::to_string(columns) +
                "; it must be square");
  if (length != rows)
    throw Error("LCP vector q has length " + std::to_string(length) + " but M has " +
                std::to_string(rows) + " rows");
  size_ = rows;
}

void LcpProblem::validate() const {
  const PetscScalar* q = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(constant_, &q));
  PetscInt bad = -1;
  for (PetscInt k = 0; k < size_ && bad < 0; ++k)
    if (!std::isfinite(PetscRealPart(q[k]))) bad = k;
  DELASSUS_PETSC(VecRestoreArrayRead(constant_, &q));
  if (bad >= 0) throw Error("LCP vector q has a non-finite entry at index " + std::to_string(bad));
  for (PetscInt row = 0; row < size_; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    DELASSUS_PETSC(MatGetRow(matrix_, row, &count, &columns, &values));
    PetscInt bad_column = -1;
    for (PetscInt k = 0; k < count && bad_column < 0; ++k)
      if (!std::isfinite(PetscRealPart(values[k]))) bad_column = columns[k];
    DELASSUS_PETSC(MatRestoreRow(matrix_, row, &count, &columns, &values));
    if (bad_column >= 0)
      throw Error("LCP matrix M has a non-finite entry at row " + std::to_string(row) +
                  ", column " + std::to_string(bad_column));
  }
}

OwnedVec create_lcp_vector(const LcpProblem& problem) {
  OwnedVec vector;
  DELASSUS_PETSC(VecCreateSeq(PETSC_COMM_SELF, problem.size(), vector.receive()));
  DELASSUS_PETSC(VecSet(vector, 0.0));
  return vector;
}

LcpErrorBreakdown lcp_error(const LcpProblem& problem, Vec unknowns, Vec slack) {
  DELASSUS_PETSC(MatMultAdd(problem.matrix(), unknowns, problem.constant(), slack));
  const PetscScalar *z = nullptr, *w = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(unknowns, &z));
  DELASSUS_PETSC(VecGetArrayRead(slack, &w));
  double residual_squared = 0.0;
  for (PetscInt k = 0; k < problem.size(); ++k) {
    const double natural = z[k] - std::max(0.0, z[k] - w[k]);
    residual_squared += natural * natural;
  }
  DELASSUS_PETSC(VecRestoreArrayRead(slack, &w));
  DELASSUS_PETSC(VecRestoreArrayRead(unknowns, &z));
  PetscReal q_norm = 0.0;
  DELASSUS_PETSC(VecNorm(problem.constant(), NORM_2, &q_norm));
  LcpErrorBreakdown result;
  result.finite = std::isfinite(residual_squared);
  const double residual = std::sqrt(residual_squared);
  if (!result.finite) {
    result.error = result.siconos_error = std::numeric_limits<double>::infinity();
  } else {
    result.error = residual / (1.0 + q_norm);
    result.siconos_error = q_norm > 0.0 ? residual / q_norm : residual;
  }
  return result;
}

}  // namespace delassus
