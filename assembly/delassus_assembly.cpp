#include "assembly/delassus_assembly.hpp"

#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace delassus {

namespace {

constexpr PetscInt kBlock = 2;  // (n, t): the contact dimension in 2D

void check_bodies(PetscInt bodies, std::span<const ContactJacobian> contacts) {
  if (bodies < 0) throw Error("a contact set needs a non-negative number of bodies");
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactJacobian& contact = contacts[alpha];
    const bool a_valid = contact.body_a >= 0 && contact.body_a < bodies;
    const bool b_valid =
        contact.body_b == kFixedBody || (contact.body_b >= 0 && contact.body_b < bodies);
    if (!a_valid || !b_valid || contact.body_a == contact.body_b)
      throw Error("contact " + std::to_string(alpha) + " is between bodies " +
                  std::to_string(contact.body_a) + " and " + std::to_string(contact.body_b) +
                  "; body a must be one of the " + std::to_string(bodies) +
                  " bodies, body b another one or fixed (" + std::to_string(kFixedBody) + ")");
  }
}

// s_αk H_α,k: the signed block of contact α for body k on side a or b.
ContactJacobianBlock signed_block(const ContactJacobian& contact, bool side_a) {
  return side_a ? contact.block_a : ContactJacobianBlock(-contact.block_b);
}

}  // namespace

DelassusAssembly::DelassusAssembly(PetscInt bodies, std::span<const ContactJacobian> contacts)
    : bodies_(bodies) {
  check_bodies(bodies, contacts);
  const auto count = static_cast<PetscInt>(contacts.size());
  pairs_.reserve(contacts.size());
  for (const ContactJacobian& contact : contacts)
    pairs_.push_back({contact.body_a, contact.body_b});

  // Body → (contact, side) incidence, as CSR.
  struct Incidence {
    PetscInt contact;
    bool side_a;
  };
  std::vector<PetscInt> body_start(static_cast<std::size_t>(bodies) + 1, 0);
  for (const auto& [a, b] : pairs_) {
    ++body_start[a + 1];
    if (b != kFixedBody) ++body_start[b + 1];
  }
  for (PetscInt k = 0; k < bodies; ++k) body_start[k + 1] += body_start[k];
  std::vector<Incidence> incidence(body_start[bodies]);
  {
    std::vector<PetscInt> next(body_start.begin(), body_start.end() - 1);
    for (PetscInt alpha = 0; alpha < count; ++alpha) {
      const auto [a, b] = pairs_[alpha];
      incidence[next[a]++] = {alpha, true};
      if (b != kFixedBody) incidence[next[b]++] = {alpha, false};
    }
  }

  // Block row α: every β that meets α on a shared body, with all the bodies they share (two
  // when the same pair of bodies carries two contacts).
  struct Candidate {
    PetscInt column;
    Coupling coupling;
  };
  std::vector<Candidate> candidates;
  row_start_.assign(static_cast<std::size_t>(count) + 1, 0);
  for (PetscInt alpha = 0; alpha < count; ++alpha) {
    candidates.clear();
    const auto [a, b] = pairs_[alpha];
    for (const PetscInt body : {a, b}) {
      if (body == kFixedBody) continue;
      for (PetscInt i = body_start[body]; i < body_start[body + 1]; ++i)
        candidates.push_back({incidence[i].contact, {body, body == a, incidence[i].side_a}});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.column < y.column; });
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (i == 0 || candidates[i].column != candidates[i - 1].column) {
        columns_.push_back(candidates[i].column);
        coupling_start_.push_back(static_cast<PetscInt>(couplings_.size()));
      }
      couplings_.push_back(candidates[i].coupling);
    }
    row_start_[alpha + 1] = static_cast<PetscInt>(columns_.size());
  }
  coupling_start_.push_back(static_cast<PetscInt>(couplings_.size()));

  mirror_.resize(columns_.size());
  point_columns_.resize(kBlock * columns_.size());
  for (PetscInt alpha = 0; alpha < count; ++alpha) {
    for (PetscInt e = row_start_[alpha]; e < row_start_[alpha + 1]; ++e) {
      const PetscInt beta = columns_[e];
      const auto first = columns_.begin() + row_start_[beta];
      const auto last = columns_.begin() + row_start_[beta + 1];
      mirror_[e] = static_cast<PetscInt>(std::lower_bound(first, last, alpha) - columns_.begin());
      point_columns_[kBlock * e] = kBlock * beta;
      point_columns_[kBlock * e + 1] = kBlock * beta + 1;
    }
  }
  blocks_.resize(columns_.size());
}

OwnedMat DelassusAssembly::create_matrix() const {
  const PetscInt size = kBlock * contacts();
  // The CSR of the point rows: both rows of block row α hold the point columns of its blocks.
  std::vector<PetscInt> row_pointers(static_cast<std::size_t>(size) + 1, 0);
  std::vector<PetscInt> point_columns(static_cast<std::size_t>(kBlock) * point_columns_.size());
  for (PetscInt alpha = 0; alpha < contacts(); ++alpha) {
    const auto first = point_columns_.begin() + kBlock * row_start_[alpha];
    const auto last = point_columns_.begin() + kBlock * row_start_[alpha + 1];
    const PetscInt length = static_cast<PetscInt>(last - first);
    for (PetscInt i = 0; i < kBlock; ++i) {
      const PetscInt row = kBlock * alpha + i;
      row_pointers[row + 1] = row_pointers[row] + length;
      std::copy(first, last, point_columns.begin() + row_pointers[row]);
    }
  }
  OwnedMat delassus;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, delassus.receive()));
  DELASSUS_PETSC(MatSetSizes(delassus, size, size, size, size));
  DELASSUS_PETSC(MatSetType(delassus, MATSEQAIJ));
  DELASSUS_PETSC(MatSetBlockSize(delassus, kBlock));
  // Pattern and (zero) values in one call: the matrix is assembled with its whole pattern, so
  // fill writes into its value array directly (no MatSetValues search).
  DELASSUS_PETSC(
      MatSeqAIJSetPreallocationCSR(delassus, row_pointers.data(), point_columns.data(), nullptr));
  DELASSUS_PETSC(MatSetOption(delassus, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
  return delassus;
}

void DelassusAssembly::fill(Mat delassus, std::span<const DiscVector> inverse_masses,
                            std::span<const ContactJacobian> contacts) {
  if (static_cast<PetscInt>(inverse_masses.size()) != bodies_)
    throw Error("W of " + std::to_string(bodies_) + " bodies was given " +
                std::to_string(inverse_masses.size()) + " inverse masses");
  if (contacts.size() != pairs_.size())
    throw Error("W's pattern has " + std::to_string(pairs_.size()) + " contacts; fill was given " +
                std::to_string(contacts.size()));
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha)
    if (contacts[alpha].body_a != pairs_[alpha][0] || contacts[alpha].body_b != pairs_[alpha][1])
      throw Error("contact " + std::to_string(alpha) +
                  " is not between the bodies of W's pattern; build a new DelassusAssembly");
  PetscInt rows = 0, columns = 0;
  DELASSUS_PETSC(MatGetSize(delassus, &rows, &columns));
  if (rows != kBlock * static_cast<PetscInt>(pairs_.size()) || columns != rows)
    throw Error("W is " + std::to_string(rows) + " x " + std::to_string(columns) +
                "; the pattern needs " +
                std::to_string(kBlock * static_cast<PetscInt>(pairs_.size())) + " square");

  // Upper blocks (β ≥ α) by their products, lower ones as exact transposes.
  const auto count = static_cast<PetscInt>(contacts.size());
  for (PetscInt alpha = 0; alpha < count; ++alpha) {
    for (PetscInt e = row_start_[alpha]; e < row_start_[alpha + 1]; ++e) {
      const PetscInt beta = columns_[e];
      if (beta < alpha) continue;
      Eigen::Matrix2d block = Eigen::Matrix2d::Zero();
      for (PetscInt c = coupling_start_[e]; c < coupling_start_[e + 1]; ++c) {
        const Coupling& coupling = couplings_[c];
        const ContactJacobianBlock row = signed_block(contacts[alpha], coupling.row_side_a);
        const ContactJacobianBlock column = signed_block(contacts[beta], coupling.column_side_a);
        block.noalias() += row * inverse_masses[coupling.body].asDiagonal() * column.transpose();
      }
      if (beta == alpha) block(1, 0) = block(0, 1);
      blocks_[e] = block;
    }
  }
  for (PetscInt alpha = 0; alpha < count; ++alpha)
    for (PetscInt e = row_start_[alpha]; e < row_start_[alpha + 1]; ++e)
      if (columns_[e] < alpha) blocks_[e] = blocks_[mirror_[e]].transpose();

  // SeqAIJ stores point row 2α + i from 4 row_start_[α] + i · length, its entries in the order
  // of point_columns_: (2β, 2β + 1) for the blocks β of the row, ascending.
  MatInfo info;
  DELASSUS_PETSC(MatGetInfo(delassus, MAT_LOCAL, &info));
  if (static_cast<PetscInt>(info.nz_used) != nonzeros())
    throw Error("W has " + std::to_string(static_cast<long long>(info.nz_used)) +
                " stored entries; the pattern needs " + std::to_string(nonzeros()) +
                ": use a matrix from create_matrix");
  PetscScalar* values = nullptr;
  DELASSUS_PETSC(MatSeqAIJGetArray(delassus, &values));
  for (PetscInt alpha = 0; alpha < count; ++alpha) {
    const PetscInt first = row_start_[alpha];
    const PetscInt length = kBlock * (row_start_[alpha + 1] - first);
    PetscScalar* row = values + kBlock * kBlock * first;
    for (PetscInt e = first; e < row_start_[alpha + 1]; ++e) {
      const PetscInt offset = kBlock * (e - first);
      for (PetscInt i = 0; i < kBlock; ++i)
        for (PetscInt j = 0; j < kBlock; ++j) row[i * length + offset + j] = blocks_[e](i, j);
    }
  }
  DELASSUS_PETSC(MatSeqAIJRestoreArray(delassus, &values));
  DELASSUS_PETSC(MatSetOption(delassus, MAT_SYMMETRIC, PETSC_TRUE));
}

OwnedMat assemble_delassus(std::span<const DiscVector> inverse_masses,
                           std::span<const ContactJacobian> contacts) {
  DelassusAssembly assembly(static_cast<PetscInt>(inverse_masses.size()), contacts);
  OwnedMat delassus = assembly.create_matrix();
  assembly.fill(delassus, inverse_masses, contacts);
  return delassus;
}

std::shared_ptr<const FactoredDelassus> factored_delassus(
    std::span<const DiscVector> inverse_masses, std::span<const ContactJacobian> contacts) {
  const auto bodies = static_cast<PetscInt>(inverse_masses.size());
  check_bodies(bodies, contacts);
  std::vector<double> masses(inverse_masses.size() * kDiscDofs);
  for (PetscInt k = 0; k < bodies; ++k)
    for (int i = 0; i < kDiscDofs; ++i) masses[k * kDiscDofs + i] = inverse_masses[k][i];
  const std::size_t values = contacts.size() * kBlock * kDiscDofs;
  std::vector<PetscInt> body_a(contacts.size()), body_b(contacts.size());
  std::vector<double> blocks_a(values, 0.0), blocks_b(values, 0.0);
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactJacobian& contact = contacts[alpha];
    body_a[alpha] = contact.body_a;
    body_b[alpha] = contact.body_b == kFixedBody ? FactoredDelassus::kNoBody : contact.body_b;
    double* a = blocks_a.data() + alpha * kBlock * kDiscDofs;
    double* b = blocks_b.data() + alpha * kBlock * kDiscDofs;
    for (int i = 0; i < kBlock; ++i)
      for (int k = 0; k < kDiscDofs; ++k) {
        a[i * kDiscDofs + k] = contact.block_a(i, k);
        // u_α = H_α,a v_a − H_α,b v_b: the factors carry the sign.
        if (contact.body_b != kFixedBody) b[i * kDiscDofs + k] = -contact.block_b(i, k);
      }
  }
  return std::make_shared<const FactoredDelassus>(2, kDiscDofs, std::move(masses),
                                                  std::move(body_a), std::move(body_b),
                                                  std::move(blocks_a), std::move(blocks_b));
}

void fill_contact_free_velocity(Vec free_velocity, std::span<const ContactJacobian> contacts,
                                std::span<const double> gaps,
                                std::span<const DiscVector> body_free_velocities,
                                double time_step) {
  if (!(time_step > 0.0) || !std::isfinite(time_step))
    throw Error("the time step h = " + std::to_string(time_step) + " must be positive and finite");
  if (gaps.size() != contacts.size())
    throw Error(std::to_string(contacts.size()) + " contacts were given " +
                std::to_string(gaps.size()) + " gaps");
  check_bodies(static_cast<PetscInt>(body_free_velocities.size()), contacts);
  PetscInt length = 0;
  DELASSUS_PETSC(VecGetLocalSize(free_velocity, &length));
  if (length != kBlock * static_cast<PetscInt>(contacts.size()))
    throw Error("q has length " + std::to_string(length) + " for " +
                std::to_string(contacts.size()) + " contacts");
  PetscScalar* values = nullptr;
  DELASSUS_PETSC(VecGetArray(free_velocity, &values));
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactJacobian& contact = contacts[alpha];
    Eigen::Vector2d q = contact.block_a * body_free_velocities[contact.body_a];
    if (contact.body_b != kFixedBody) q -= contact.block_b * body_free_velocities[contact.body_b];
    q.x() += std::max(gaps[alpha], 0.0) / time_step;
    values[kBlock * alpha] = q.x();
    values[kBlock * alpha + 1] = q.y();
  }
  DELASSUS_PETSC(VecRestoreArray(free_velocity, &values));
}

OwnedVec assemble_contact_free_velocity(std::span<const ContactJacobian> contacts,
                                        std::span<const double> gaps,
                                        std::span<const DiscVector> body_free_velocities,
                                        double time_step) {
  const auto size = kBlock * static_cast<PetscInt>(contacts.size());
  OwnedVec free_velocity;
  DELASSUS_PETSC(VecCreate(PETSC_COMM_SELF, free_velocity.receive()));
  DELASSUS_PETSC(VecSetSizes(free_velocity, size, size));
  DELASSUS_PETSC(VecSetBlockSize(free_velocity, kBlock));
  DELASSUS_PETSC(VecSetType(free_velocity, VECSEQ));
  fill_contact_free_velocity(free_velocity, contacts, gaps, body_free_velocities, time_step);
  return free_velocity;
}

}  // namespace delassus
