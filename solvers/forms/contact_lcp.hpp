#pragma once
// A contact problem whose laws are all polyhedral (2D Signorini–Coulomb, frictionless 3D, the 2D
// cohesive contact and cohesive zone laws) as one LCP, from each law's per-contact form
// (laws/interaction_law.hpp, LcpForm):
//   z_α ≥ 0,  w_α = C_α u_α + D_α z_α + c_α ≥ 0,  z ⊥ w,  r_α = P_α z_α + e_α,  u = W r + q
// gives LCP(M, q̂) with blocks M_αβ = C_α W_αβ P_β (+ D_α on the diagonal) and
// q̂_α = C_α (q + W e)_α + c_α, e the laws' constant impulse offsets (cohesive contact: −γ h e_n)
// and c their constant slack offsets (cohesive zone: the predicted jump of the spring).
// Pivoting (Lemke), SNES VI and Tao then solve contact problems exactly through it.

#include "solvers/contact_problem.hpp"
#include "solvers/lcp_problem.hpp"

#include <vector>

namespace delassus {

struct ContactLcp {
  LcpProblem lcp;
  std::vector<PetscInt> unknown_offset;  // contact α's unknowns are z[offset[α] .. offset[α+1])
  std::vector<Eigen::MatrixXd> impulse_from_unknowns;  // P_α
  std::vector<Eigen::VectorXd> impulse_offset;         // e_α (empty: none)
};

// Throws Error naming the first contact whose law has no LCP form (e.g. 3D friction, μ > 0) or
// whose offsets have the wrong size.
ContactLcp contact_problem_as_lcp(const ContactProblem& problem);

// r_α = P_α z_α + e_α for every contact.
void impulse_from_lcp_unknowns(const ContactLcp& form, Vec unknowns, Vec impulse);

// A start value z for the impulse r (least-squares z_α = P_α⁺ (r_α − e_α), clipped at 0), for
// warm starts.
void lcp_unknowns_from_impulse(const ContactLcp& form, Vec impulse, Vec unknowns);

}  // namespace delassus
