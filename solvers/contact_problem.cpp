#include "solvers/contact_problem.hpp"

#include "laws/signorini_coulomb_2d.hpp"
#include "laws/signorini_coulomb_3d.hpp"
#include "solvers/error.hpp"

#include <cmath>
#include <stdexcept>

namespace delassus {

namespace {

// First non-finite entry of an array, or -1.
PetscInt first_non_finite(const PetscScalar* values, PetscInt count) {
  for (PetscInt k = 0; k < count; ++k)
    if (!std::isfinite(PetscRealPart(values[k]))) return k;
  return -1;
}

void check_vector_finite(Vec vector, const char* what) {
  PetscInt length = 0;
  const PetscScalar* values = nullptr;
  DELASSUS_PETSC(VecGetLocalSize(vector, &length));
  DELASSUS_PETSC(VecGetArrayRead(vector, &values));
  const PetscInt bad = first_non_finite(values, length);
  const double value = bad >= 0 ? PetscRealPart(values[bad]) : 0.0;
  DELASSUS_PETSC(VecRestoreArrayRead(vector, &values));
  if (bad >= 0)
    throw Error(std::string(what) + " has a non-finite entry (" + std::to_string(value) +
                ") at index " + std::to_string(bad));
}

}  // namespace

std::shared_ptr<const InteractionLaw> ContactProblem::signorini_coulomb(int dimension) {
  static const auto law_2d = std::make_shared<const SignoriniCoulomb2D>();
  static const auto law_3d = std::make_shared<const SignoriniCoulomb3D>();
  if (dimension == 2) return law_2d;
  if (dimension == 3) return law_3d;
  throw Error("contact dimension " + std::to_string(dimension) + " is not allowed; must be 2 or 3");
}

ContactProblem::ContactProblem(int dimension, OwnedMat delassus, OwnedVec free_velocity,
                               std::vector<double> friction)
    : dimension_(dimension),
      delassus_(std::move(delassus)),
      free_velocity_(std::move(free_velocity)),
      friction_(std::move(friction)) {
  if (dimension != 2 && dimension != 3)
    throw Error("contact dimension " + std::to_string(dimension) +
                " is not allowed; must be 2 or 3");
  if (!delassus_ || !free_velocity_) throw Error("contact problem needs both W and q");
  PetscInt rows = 0, columns = 0, length = 0, block = 0;
  DELASSUS_PETSC(MatGetSize(delassus_, &rows, &columns));
  DELASSUS_PETSC(VecGetSize(free_velocity_, &length));
  DELASSUS_PETSC(MatGetBlockSize(delassus_, &block));
  const PetscInt expected = static_cast<PetscInt>(friction_.size()) * dimension;
  if (rows != columns)
    throw Error("W is " + std::to_string(rows) + " x " + std::to_string(columns) +
                "; it must be square");
  if (rows != expected)
    throw Error("W has " + std::to_string(rows) + " rows but " + std::to_string(friction_.size()) +
                " contacts in dimension " + std::to_string(dimension) + " need " +
                std::to_string(expected));
  if (length != expected)
    throw Error("q has length " + std::to_string(length) + " but W has " + std::to_string(rows) +
                " rows");
  if (block != dimension)
    throw Error("W has block size " + std::to_string(block) + "; it must equal the dimension " +
                std::to_string(dimension));
  laws_ = {signorini_coulomb(dimension)};
  law_index_.assign(friction_.size(), 0);
}

void ContactProblem::set_laws(LawTable laws, std::vector<int> law_index) {
  if (law_index.size() != friction_.size())
    throw Error("law index has " + std::to_string(law_index.size()) + " entries for " +
                std::to_string(friction_.size()) + " contacts");
  for (std::size_t k = 0; k < laws.size(); ++k) {
    if (!laws[k]) throw Error("law table entry " + std::to_string(k) + " is empty");
    if (laws[k]->dimension() != dimension_)
      throw Error("law " + std::string(laws[k]->name()) + " is of dimension " +
                  std::to_string(laws[k]->dimension()) + ", the problem of dimension " +
                  std::to_string(dimension_));
  }
  for (std::size_t alpha = 0; alpha < law_index.size(); ++alpha)
    if (law_index[alpha] < 0 || law_index[alpha] >= static_cast<int>(laws.size()))
      throw Error("contact " + std::to_string(alpha) + " has law index " +
                  std::to_string(law_index[alpha]) + "; the table has " +
                  std::to_string(laws.size()) + " laws");
  laws_ = std::move(laws);
  law_index_ = std::move(law_index);
}

void ContactProblem::set_initial_guess(OwnedVec guess) {
  if (guess) {
    PetscInt length = 0;
    DELASSUS_PETSC(VecGetSize(guess, &length));
    if (length != size())
      throw Error("initial guess has length " + std::to_string(length) + "; the problem has " +
                  std::to_string(size()) + " unknowns");
  }
  initial_guess_ = std::move(guess);
}

void ContactProblem::set_factors(std::shared_ptr<const FactoredDelassus> factors) {
  if (factors && (factors->dimension() != dimension_ || factors->contacts() != contacts()))
    throw Error("W's factors are of " + std::to_string(factors->contacts()) +
                " contacts in dimension " + std::to_string(factors->dimension()) +
                "; the problem has " + std::to_string(contacts()) + " in dimension " +
                std::to_string(dimension_));
  factors_ = std::move(factors);
}

bool ContactProblem::matrix_free() const {
  return is_matrix_free(delassus_);
}

PetscInt ContactProblem::stored_nonzeros() const {
  if (matrix_free()) return factors_ ? factors_->stored_values() : 0;
  MatInfo info;
  DELASSUS_PETSC(MatGetInfo(delassus_, MAT_GLOBAL_SUM, &info));
  return static_cast<PetscInt>(info.nz_used);
}

void ContactProblem::validate() const {
  check_vector_finite(free_velocity_, "q");
  if (initial_guess_) check_vector_finite(initial_guess_, "initial guess");
  PetscInt first_row = 0, end_row = 0;
  DELASSUS_PETSC(MatGetOwnershipRange(delassus_, &first_row, &end_row));
  // A matrix-free W has no entries to read; its factors were checked when they were built.
  if (matrix_free()) end_row = first_row;
  for (PetscInt row = first_row; row < end_row; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    DELASSUS_PETSC(MatGetRow(delassus_, row, &count, &columns, &values));
    const PetscInt bad = first_non_finite(values, count);
    const PetscInt bad_column = bad >= 0 ? columns[bad] : -1;
    const double value = bad >= 0 ? PetscRealPart(values[bad]) : 0.0;
    DELASSUS_PETSC(MatRestoreRow(delassus_, row, &count, &columns, &values));
    if (bad >= 0)
      throw Error("W has a non-finite entry (" + std::to_string(value) + ") at row " +
                  std::to_string(row) + ", column " + std::to_string(bad_column));
  }
  for (PetscInt alpha = 0; alpha < contacts(); ++alpha) {
    try {
      law(alpha).check_friction_coefficient(friction_[alpha]);
    } catch (const std::invalid_argument& error) {
      throw Error("contact " + std::to_string(alpha) + ": " + error.what());
    }
  }
}

OwnedVec create_impulse_vector(const ContactProblem& problem) {
  OwnedVec vector;
  DELASSUS_PETSC(VecCreate(PETSC_COMM_SELF, vector.receive()));
  DELASSUS_PETSC(VecSetSizes(vector, problem.size(), problem.size()));
  DELASSUS_PETSC(VecSetBlockSize(vector, problem.dimension()));
  DELASSUS_PETSC(VecSetType(vector, VECSEQ));
  DELASSUS_PETSC(VecSet(vector, 0.0));
  return vector;
}

}  // namespace delassus
