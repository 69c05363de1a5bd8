#pragma once
// The explicit Delassus matrix W = H M⁻¹ Hᵀ and the free velocity q = H v_free + max(g, 0)/h e_n
// of a set of 2D contacts between rigid bodies of diagonal mass (DESIGN.md, data flow).
//
// H is never formed. With u_α = H_α,a v_a − H_α,b v_b (contact_kinematics.hpp),
//   W_αβ = Σ over the bodies k shared by α and β of  s_αk s_βk H_α,k M⁻¹_k H_β,kᵀ,
// s = +1 where k is the contact's body a, −1 where it is body b. Fixed walls have no dofs, so
// they couple nothing. W is a MATSEQAIJ of block size 2 (one block row per contact), allocated
// exactly from that pattern, with W_βα the transpose of W_αβ bit for bit (MAT_SYMMETRIC is set).
//
// Two phases, so that a time-stepping loop can keep the matrix while the contact set persists:
// `DelassusAssembly` computes the pattern from the contacts' bodies once; `fill` rewrites the
// values of a matrix of that pattern in place, as often as positions (hence H) change.
//
// Values go straight into the SeqAIJ value array (MatSeqAIJGetArray), in the order of
// `point_columns_`: create_matrix sets the whole pattern at once (MatSeqAIJSetPreallocationCSR),
// so no fill pays MatSetValues' sorted search per entry, which would cost more than the 2 × 3
// block products themselves. The pattern (incidence, one sort per block row, mirror index) is
// redone only when the contact set changes. Timings per disc: docs/dynamics-benchmark.md.

#include "assembly/contact_kinematics.hpp"
#include "assembly/disc.hpp"
#include "solvers/factored_delassus.hpp"
#include "solvers/petsc_handle.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <span>
#include <vector>

namespace delassus {

// The body index of a fixed obstacle: no dofs, infinite mass.
inline constexpr PetscInt kFixedBody = -1;

// One contact's block row of H: body a's and body b's blocks (block_b unused when b is fixed).
struct ContactJacobian {
  PetscInt body_a = 0;
  PetscInt body_b = kFixedBody;
  ContactJacobianBlock block_a = ContactJacobianBlock::Zero();
  ContactJacobianBlock block_b = ContactJacobianBlock::Zero();
};

class DelassusAssembly {
 public:
  // The pattern of W for these contacts between `bodies` bodies (only their body indices are
  // read). Throws Error for a body index out of range or a contact of a body with itself.
  DelassusAssembly(PetscInt bodies, std::span<const ContactJacobian> contacts);

  PetscInt bodies() const { return bodies_; }
  PetscInt contacts() const { return static_cast<PetscInt>(pairs_.size()); }
  PetscInt block_nonzeros() const { return static_cast<PetscInt>(columns_.size()); }
  PetscInt nonzeros() const { return 4 * block_nonzeros(); }

  // A new matrix of this pattern (2·contacts square, block size 2), values not yet set.
  OwnedMat create_matrix() const;

  // Writes W's values into `delassus` (a matrix from create_matrix) and assembles it.
  // `inverse_masses[k]` is the diagonal of M⁻¹_k; `contacts` must have the bodies of the
  // pattern, in the same order (checked), the blocks may have changed.
  void fill(Mat delassus, std::span<const DiscVector> inverse_masses,
            std::span<const ContactJacobian> contacts);

 private:
  // Body k couples entry (α, β); whether k is body a (not b) of α and of β.
  struct Coupling {
    PetscInt body;
    bool row_side_a;
    bool column_side_a;
  };

  PetscInt bodies_;
  std::vector<std::array<PetscInt, 2>> pairs_;  // (body a, body b) of each contact
  // Block CSR: entries of block row α are row_start_[α] .. row_start_[α + 1], β ascending.
  std::vector<PetscInt> row_start_;
  std::vector<PetscInt> columns_;
  std::vector<PetscInt> mirror_;  // index of entry (β, α)
  std::vector<PetscInt> coupling_start_;
  std::vector<Coupling> couplings_;
  std::vector<PetscInt> point_columns_;  // 2β, 2β + 1 of every entry, row after row
  // Workspace of fill, kept so a refill allocates nothing.
  std::vector<Eigen::Matrix2d> blocks_;
};

// Pattern, matrix and values in one call, for a contact set used once.
OwnedMat assemble_delassus(std::span<const DiscVector> inverse_masses,
                           std::span<const ContactJacobian> contacts);

// The same W as its factors H and M⁻¹ (solvers/factored_delassus.hpp), body b's block with its
// sign: what NSGS's velocity form and a matrix-free W use instead of the entries.
std::shared_ptr<const FactoredDelassus> factored_delassus(
    std::span<const DiscVector> inverse_masses, std::span<const ContactJacobian> contacts);

// q_α = H_α v_free + max(g_α, 0)/h e_n (the gap term of the θ-method, DESIGN.md, law 1), into a
// Vec of length 2·contacts. `body_free_velocities[k]` is v_free of body k; `gaps[α]` is g_α.
void fill_contact_free_velocity(Vec free_velocity, std::span<const ContactJacobian> contacts,
                                std::span<const double> gaps,
                                std::span<const DiscVector> body_free_velocities, double time_step);

// The same into a new sequential Vec of block size 2.
OwnedVec assemble_contact_free_velocity(std::span<const ContactJacobian> contacts,
                                        std::span<const double> gaps,
                                        std::span<const DiscVector> body_free_velocities,
                                        double time_step);

}  // namespace delassus
