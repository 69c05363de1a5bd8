#pragma once
// Small contact problems built from dense Eigen data, for tests.

#include "solvers/contact_problem.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <Eigen/Dense>

#include <random>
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

// A problem whose solution is known by construction: pick (r*, u*) satisfying the law for each
// contact (stick, slide, separation), a random SPD W, and set q = u* − W r*.
struct KnownProblem {
  ContactProblem problem;
  Eigen::VectorXd solution;
};

inline KnownProblem known_problem(int dimension, unsigned seed,
                                  std::vector<double> friction = {0.5, 0.3, 0.0, 0.8, 0.2, 0.4}) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int contacts = static_cast<int>(friction.size());
  const int m = contacts * dimension;
  Eigen::MatrixXd factor(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) factor(i, j) = uniform(generator);
  // Diagonally dominant SPD: a unique solution for small μ.
  const Eigen::MatrixXd delassus =
      0.1 * factor * factor.transpose() + 2.0 * m * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd impulse = Eigen::VectorXd::Zero(m), velocity = Eigen::VectorXd::Zero(m);
  for (int alpha = 0; alpha < contacts; ++alpha) {
    const int base = alpha * dimension;
    const double mu = friction[alpha];
    switch (alpha % 3) {
      case 0:  // stick: r strictly inside the cone, u = 0
        impulse[base] = 1.0 + alpha;
        impulse[base + 1] = 0.3 * mu * impulse[base];
        break;
      case 1: {  // slide: r on the cone's boundary, opposite to u_t; u_n = 0
        impulse[base] = 2.0;
        Eigen::VectorXd slip = Eigen::VectorXd::Zero(dimension - 1);
        slip[0] = 0.4;
        if (dimension == 3) slip[1] = -0.7;
        for (int k = 1; k < dimension; ++k) {
          velocity[base + k] = slip[k - 1];
          impulse[base + k] = -mu * impulse[base] * slip[k - 1] / slip.norm();
        }
        break;
      }
      default:  // separation: r = 0, u_n > 0
        velocity[base] = 0.5;
        velocity[base + 1] = -0.2;
        break;
    }
  }
  const Eigen::VectorXd free_velocity = velocity - delassus * impulse;
  return {dense_problem(dimension, delassus, free_velocity, friction), impulse};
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

// The solver of the dense-packing scenes (packing, wear), as `delassus run` configures it:
// NSGS to 1e-8 with at most 20 000 sweeps, then prox where NSGS stalls.
inline ContactSolver dense_packing_solver() {
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(1e-8);
  solver.set_max_iterations(20000);
  solver.set_fallback_type("prox");
  solver.set_from_options();
  return solver;
}

// The entries of a (small) PETSc matrix, for checks written with Eigen.
inline Eigen::MatrixXd dense(Mat matrix) {
  PetscInt rows = 0, columns = 0;
  MatGetSize(matrix, &rows, &columns);
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(rows, columns);
  for (PetscInt i = 0; i < rows; ++i) {
    PetscInt count = 0;
    const PetscInt* index = nullptr;
    const PetscScalar* values = nullptr;
    MatGetRow(matrix, i, &count, &index, &values);
    for (PetscInt k = 0; k < count; ++k) result(i, index[k]) = values[k];
    MatRestoreRow(matrix, i, &count, &index, &values);
  }
  return result;
}

}  // namespace delassus::testing
