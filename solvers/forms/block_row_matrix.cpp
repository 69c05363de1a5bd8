#include "solvers/forms/block_row_matrix.hpp"

#include "solvers/error.hpp"

#include <algorithm>

namespace delassus {

BlockRowMatrix::BlockRowMatrix(Mat delassus, int dimension) : dimension_(dimension) {
  PetscInt rows = 0, columns = 0;
  DELASSUS_PETSC(MatGetSize(delassus, &rows, &columns));
  const PetscInt contacts = rows / dimension;
  const int block_size = dimension * dimension;
  row_start_.assign(contacts + 1, 0);
  diagonal_.assign(static_cast<std::size_t>(contacts) * block_size, 0.0);

  // slot_of[β] = position of block (α, β) in the current block row, or −1.
  std::vector<PetscInt> slot_of(contacts, -1);
  std::vector<PetscInt> row_columns;
  for (PetscInt alpha = 0; alpha < contacts; ++alpha) {
    row_columns.clear();
    const std::size_t row_first_value = values_.size();
    for (int local_row = 0; local_row < dimension; ++local_row) {
      const PetscInt row = alpha * dimension + local_row;
      PetscInt count = 0;
      const PetscInt* cols = nullptr;
      const PetscScalar* vals = nullptr;
      DELASSUS_PETSC(MatGetRow(delassus, row, &count, &cols, &vals));
      for (PetscInt k = 0; k < count; ++k) {
        const PetscInt beta = cols[k] / dimension;
        const int local_column = static_cast<int>(cols[k] % dimension);
        double* target;
        if (beta == alpha) {
          target = diagonal_.data() + alpha * block_size;
        } else {
          if (slot_of[beta] < 0) {
            slot_of[beta] = static_cast<PetscInt>(row_columns.size());
            row_columns.push_back(beta);
            values_.resize(values_.size() + block_size, 0.0);
          }
          target = values_.data() + row_first_value + slot_of[beta] * block_size;
        }
        target[local_row * dimension + local_column] += PetscRealPart(vals[k]);
      }
      DELASSUS_PETSC(MatRestoreRow(delassus, row, &count, &cols, &vals));
    }
    for (PetscInt beta : row_columns) slot_of[beta] = -1;
    column_.insert(column_.end(), row_columns.begin(), row_columns.end());
    row_start_[alpha + 1] = static_cast<PetscInt>(column_.size());
  }
}

}  // namespace delassus
