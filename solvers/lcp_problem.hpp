#pragma once
// A linear complementarity problem LCP(M, q): find z ≥ 0 with w = M z + q ≥ 0 and zᵀw = 0.
// The exact reference form of polyhedral contact laws (2D friction, frictionless contact), and
// the problem of the Siconos LCP test files (problems/files/lcp_file.hpp).

#include "solvers/petsc_handle.hpp"

#include <string>

namespace delassus {

class LcpProblem {
 public:
  // Takes ownership of M (n × n) and q (length n); throws Error when the sizes disagree.
  LcpProblem(OwnedMat matrix, OwnedVec constant);

  LcpProblem(LcpProblem&&) noexcept = default;
  LcpProblem& operator=(LcpProblem&&) noexcept = default;

  Mat matrix() const { return matrix_; }      // M
  Vec constant() const { return constant_; }  // q
  PetscInt size() const { return size_; }     // n

  // Throws Error naming the first non-finite entry of M or q.
  void validate() const;

  std::string title, description;

 private:
  OwnedMat matrix_;
  OwnedVec constant_;
  PetscInt size_ = 0;
};

// A zero Vec of the LCP's size (for z or w).
OwnedVec create_lcp_vector(const LcpProblem& problem);

struct LcpErrorBreakdown {
  double error = 0.0;  // ‖z − max(0, z − w)‖ / (1 + ‖q‖): the verdict of every LCP solve
  double siconos_error = 0.0;  // ‖z − max(0, z − w)‖ / ‖q‖ (Siconos numerics' lcp_compute_error)
  bool finite = true;
};

// The LCP error of `unknowns` (z); computes w = M z + q into `slack`. The natural map
// z − max(0, z − w) is zero exactly at solutions; dividing by 1 + ‖q‖ keeps the number
// meaningful when q is small or zero, where Siconos' division by ‖q‖ is not.
LcpErrorBreakdown lcp_error(const LcpProblem& problem, Vec unknowns, Vec slack);

}  // namespace delassus
