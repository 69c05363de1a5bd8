#pragma once
// W repacked for contact-by-contact sweeps: for each contact α its diagonal block W_αα and the
// list of its off-diagonal blocks W_αβ, each a dense dimension × dimension block, row-major.
// Gauss–Seidel reads one block row at a time; dense blocks in one contiguous array are what
// makes that loop cheap (no MatGetRow, no index arithmetic per entry). Built once per solve
// from the PETSc Mat, whatever its type; entries outside any stored block do not exist.

#include <petscmat.h>

#include <vector>

namespace delassus {

class BlockRowMatrix {
 public:
  BlockRowMatrix(Mat delassus, int dimension);

  int dimension() const { return dimension_; }
  PetscInt block_rows() const { return static_cast<PetscInt>(row_start_.size()) - 1; }

  const double* diagonal_block(PetscInt alpha) const {
    return diagonal_.data() + alpha * dimension_ * dimension_;
  }
  // Off-diagonal blocks of row α are k ∈ [row_begin(α), row_end(α)).
  PetscInt row_begin(PetscInt alpha) const { return row_start_[alpha]; }
  PetscInt row_end(PetscInt alpha) const { return row_start_[alpha + 1]; }
  PetscInt block_column(PetscInt k) const { return column_[k]; }
  const double* block(PetscInt k) const { return values_.data() + k * dimension_ * dimension_; }
  PetscInt off_diagonal_blocks() const { return static_cast<PetscInt>(column_.size()); }

 private:
  int dimension_;
  std::vector<PetscInt> row_start_;
  std::vector<PetscInt> column_;
  std::vector<double> values_;
  std::vector<double> diagonal_;
};

}  // namespace delassus
