#pragma once
// W = H M⁻¹ Hᵀ kept as its factors, for sweeps in the velocity form and for a matrix-free W.
//
// A contact α touches at most two bodies, a and b; its row of H holds two dense blocks H_αa and
// H_αb (dimension × body dofs, each with its sign already in, so u_α = H_αa v_a + H_αb v_b) and
// every body k has a diagonal M⁻¹_k (0 on a blocked dof). This is what LMGC90's nlgs sweeps in
// its "exchange local-global" mode and what the Moreau–Jean stepper has in hand before it
// assembles W (assembly/delassus_assembly.hpp); solvers/ sees it as plain arrays, so it knows
// nothing of discs.
//
// The velocity form of a Gauss–Seidel step keeps w = M⁻¹ Hᵀ r, one vector per body: then
//   (W r)_α = H_αa w_a + H_αb w_b,   and a change Δr_α moves only w_a and w_b by M⁻¹ H_αᵀ Δr_α,
// so a sweep costs two small products per contact whatever the number of neighbours, and W is
// never formed.

#include "solvers/petsc_handle.hpp"

#include <memory>
#include <span>
#include <vector>

namespace delassus {

class FactoredDelassus {
 public:
  static constexpr PetscInt kNoBody = -1;  // a fixed obstacle: no dofs, infinite mass

  // `inverse_masses` is bodies × body_dofs (the diagonals of M⁻¹), `body_a`/`body_b` one entry
  // per contact (body_b kNoBody for a fixed obstacle), `blocks_a`/`blocks_b` contacts ×
  // dimension × body_dofs, row-major (blocks_b ignored where body_b is kNoBody). Throws Error for
  // inconsistent sizes, a body out of range, a contact of a body with itself, a non-finite value
  // or a negative inverse mass.
  FactoredDelassus(int dimension, int body_dofs, std::vector<double> inverse_masses,
                   std::vector<PetscInt> body_a, std::vector<PetscInt> body_b,
                   std::vector<double> blocks_a, std::vector<double> blocks_b);

  int dimension() const { return dimension_; }
  int body_dofs() const { return body_dofs_; }
  PetscInt bodies() const { return static_cast<PetscInt>(inverse_masses_.size()) / body_dofs_; }
  PetscInt contacts() const { return static_cast<PetscInt>(body_a_.size()); }
  PetscInt body_a(PetscInt alpha) const { return body_a_[alpha]; }
  PetscInt body_b(PetscInt alpha) const { return body_b_[alpha]; }
  const double* block_a(PetscInt alpha) const { return blocks_a_.data() + alpha * block_size(); }
  const double* block_b(PetscInt alpha) const { return blocks_b_.data() + alpha * block_size(); }
  const double* inverse_mass(PetscInt body) const {
    return inverse_masses_.data() + body * body_dofs_;
  }
  // Stored numbers of the factors (H's blocks and M⁻¹'s diagonal), against W's non-zeros.
  PetscInt stored_values() const;

  // W_αα (dimension × dimension, row-major) into `block`.
  void diagonal_block(PetscInt alpha, double* block) const;
  // w = M⁻¹ Hᵀ r, into `body_velocity` (bodies × body_dofs).
  void body_velocity(const double* impulse, double* body_velocity) const;
  // u = W r = H (M⁻¹ Hᵀ r); `body_velocity` is workspace of bodies × body_dofs.
  void multiply(const double* impulse, double* velocity, double* body_velocity) const;

 private:
  int block_size() const { return dimension_ * body_dofs_; }

  int dimension_;
  int body_dofs_;
  std::vector<double> inverse_masses_;
  std::vector<PetscInt> body_a_, body_b_;
  std::vector<double> blocks_a_, blocks_b_;
};

// W as a PETSc MATSHELL that multiplies through the factors (MatMult, MatMultAdd,
// MatGetDiagonal), block size = dimension. Strategies that read W's entries (MatGetRow) cannot
// use it; ContactSolver refuses them by name (SolverStrategy::reads_delassus_entries).
OwnedMat create_matrix_free_delassus(std::shared_ptr<const FactoredDelassus> factors);

// True when `delassus` is such a shell (or any MATSHELL).
bool is_matrix_free(Mat delassus);

}  // namespace delassus
