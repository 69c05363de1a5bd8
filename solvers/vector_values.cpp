#include "solvers/vector_values.hpp"

#include "solvers/error.hpp"

#include <algorithm>

namespace delassus {

std::vector<double> vector_values(Vec vector) {
  PetscInt length = 0;
  const PetscScalar* array = nullptr;
  DELASSUS_PETSC(VecGetLocalSize(vector, &length));
  DELASSUS_PETSC(VecGetArrayRead(vector, &array));
  std::vector<double> values(array, array + length);
  DELASSUS_PETSC(VecRestoreArrayRead(vector, &array));
  return values;
}

OwnedVec vector_from_values(std::span<const double> values, int block_size) {
  OwnedVec vector;
  const auto length = static_cast<PetscInt>(values.size());
  DELASSUS_PETSC(VecCreateSeq(PETSC_COMM_SELF, length, vector.receive()));
  DELASSUS_PETSC(VecSetBlockSize(vector, block_size));
  PetscScalar* array = nullptr;
  DELASSUS_PETSC(VecGetArray(vector, &array));
  std::copy(values.begin(), values.end(), array);
  DELASSUS_PETSC(VecRestoreArray(vector, &array));
  return vector;
}

}  // namespace delassus
