#pragma once
// The seam of the framework (DESIGN.md): one contact problem
//   u = W r + q,   law_α(u_α, r_α) for every contact α,
// with the Delassus matrix W as a PETSc Mat of block size = dimension, q as a PETSc Vec, a
// friction coefficient per contact and a law per contact (an index into a small table of law
// objects, so the table can hold one law per pair of phases). What it holds can be written to an
// fclib HDF5 file and read back (problems/files/fclib_file.hpp).

#include "laws/interaction_law.hpp"
#include "solvers/factored_delassus.hpp"
#include "solvers/petsc_handle.hpp"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace delassus {

using LawTable = std::vector<std::shared_ptr<const InteractionLaw>>;

class ContactProblem {
 public:
  // Takes ownership of W (m × m, m = dimension · contacts) and q (length m). Every contact gets
  // Signorini–Coulomb of that dimension with its μ. Throws Error when sizes do not agree.
  ContactProblem(int dimension, OwnedMat delassus, OwnedVec free_velocity,
                 std::vector<double> friction);

  ContactProblem(ContactProblem&&) noexcept = default;
  ContactProblem& operator=(ContactProblem&&) noexcept = default;

  int dimension() const { return dimension_; }
  PetscInt contacts() const { return static_cast<PetscInt>(friction_.size()); }
  PetscInt size() const { return contacts() * dimension_; }  // m, unknowns of r

  Mat delassus() const { return delassus_; }
  Vec free_velocity() const { return free_velocity_; }
  std::span<const double> friction() const { return friction_; }

  const InteractionLaw& law(PetscInt contact) const { return *laws_[law_index_[contact]]; }
  const LawTable& laws() const { return laws_; }
  std::span<const int> law_index() const { return law_index_; }
  // Replaces the law table; `law_index[α]` picks contact α's law. Checked like the constructor.
  void set_laws(LawTable laws, std::vector<int> law_index);

  bool has_initial_guess() const { return static_cast<bool>(initial_guess_); }
  Vec initial_guess() const { return initial_guess_; }  // null when there is none
  void set_initial_guess(OwnedVec guess);

  // W's factors H and M⁻¹ (solvers/factored_delassus.hpp) when the problem comes from an
  // assembly that has them (the Moreau–Jean stepper), null otherwise (fclib files carry only W).
  // With them NSGS can sweep in the velocity form; W itself may then be matrix-free (a shell
  // over them, create_matrix_free_delassus). Throws Error when their dimension or number of
  // contacts is not the problem's.
  const FactoredDelassus* factors() const { return factors_.get(); }
  void set_factors(std::shared_ptr<const FactoredDelassus> factors);
  bool matrix_free() const;  // W is a shell: only products and its diagonal are available

  // Non-zeros stored in W (for a matrix-free W, the values stored in its factors).
  PetscInt stored_nonzeros() const;

  // Throws Error naming the first defect: NaN/Inf in W, q or the guess, a μ the law refuses.
  void validate() const;

  // Free text carried by fclib files (info/title, info/description, info/math_info).
  std::string title, description, math_info;

  // The Signorini–Coulomb law of the given dimension (shared, stateless).
  static std::shared_ptr<const InteractionLaw> signorini_coulomb(int dimension);

 private:
  int dimension_;
  OwnedMat delassus_;
  OwnedVec free_velocity_;
  std::vector<double> friction_;
  LawTable laws_;
  std::vector<int> law_index_;
  OwnedVec initial_guess_;
  std::shared_ptr<const FactoredDelassus> factors_;
};

// A new sequential Vec of the problem's size and block size, set to zero.
OwnedVec create_impulse_vector(const ContactProblem& problem);

}  // namespace delassus
