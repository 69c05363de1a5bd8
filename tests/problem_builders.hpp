#pragma once
// Small contact problems built from dense Eigen data, for tests.

#include "solvers/contact_problem.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <Eigen/Dense>

#include <vector>

namespace delassus::testing {

inline OwnedVec vector_from(const Eigen::VectorXd& values, int block_size) {
  return vector_from_values(std::span<const double>(values.data(), values.size()), block_size);
}

inline Eigen::VectorXd values_of(Vec vector) {
  const std::vector<double> values = vector_values(vector);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), values.size());
}

// The non-zeros of a dense W (exact zeros dropped) as a MATSEQAIJ with block size `dimension`.
inline ContactProblem dense_problem(int dimension, const Eigen::MatrixXd& delassus,
                                    const Eigen::VectorXd& free_velocity,
                                    std::vector<double> friction) {
  const auto m = static_cast<PetscInt>(delassus.rows());
  OwnedMat matrix;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix.receive()));
  DELASSUS_PETSC(MatSetSizes(matrix, m, m, m, m));
  DELASSUS_PETSC(MatSetType(matrix, MATSEQAIJ));
  DELASSUS_PETSC(MatSetBlockSize(matrix, dimension));
  DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix, m, nullptr));
  for (PetscInt i = 0; i < m; ++i)
    for (PetscInt j = 0; j < m; ++j)
      if (delassus(i, j) != 0.0)
        DELASSUS_PETSC(MatSetValue(matrix, i, j, delassus(i, j), INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  return ContactProblem(dimension, std::move(matrix), vector_from(free_velocity, dimension),
                        std::move(friction));
}

// Sets a PETSc option for the lifetime of the object (tests of the options layer).
class ScopedOption {
 public:
  ScopedOption(const char* name, const char* value) : name_(name) {
    DELASSUS_PETSC(PetscOptionsSetValue(nullptr, name, value));
  }
  ~ScopedOption() { PetscOptionsClearValue(nullptr, name_); }
  ScopedOption(const ScopedOption&) = delete;
  ScopedOption& operator=(const ScopedOption&) = delete;

 private:
  const char* name_;
};

}  // namespace delassus::testing
