#pragma once
// Signorini unilateral contact with Coulomb friction in 3D (μ ≥ 0; μ = 0 is frictionless):
//   0 ≤ r_n ⊥ u_n ≥ 0,  ‖r_t‖ ≤ μ r_n,  u_t = −λ r_t with λ ≥ 0 where ‖r_t‖ = μ r_n, u_t = 0
//   inside,
// i.e. r ∈ K = {‖r_t‖ ≤ μ r_n} and û = u + μ‖u_t‖ e_n ∈ K*, rᵀû = 0 (De Saxcé's form).
// Local solve — 3D: separation and stick in closed form; sliding by a safeguarded one-contact
// solver.

#include "laws/interaction_law.hpp"

namespace delassus {

class SignoriniCoulomb3D final : public InteractionLaw {
 public:
  SignoriniCoulomb3D() : InteractionLaw(3) {}
  static constexpr std::string_view law_name = "signorini_coulomb_3d";
  std::string_view name() const override { return law_name; }

 protected:
  LocalSolveResult do_solve_local(const double* delassus_block, const double* free_velocity,
                                  double mu, double* impulse) const override;
  void do_natural_map_residual(const double* impulse, const double* velocity, double mu,
                               double* residual) const override;
  void do_alart_curnier(const double* impulse, const double* velocity, double mu, const double* rho,
                        double* residual, double* jacobian_impulse,
                        double* jacobian_velocity) const override;
  void do_fischer_burmeister(const double* impulse, const double* velocity, double mu,
                             double* residual, double* jacobian_impulse,
                             double* jacobian_velocity) const override;
  // Only frictionless contact (μ = 0) is polyhedral in 3D: z = r_n, w = u_n, r_t = 0.
  std::optional<LcpForm> do_lcp_form(double mu) const override;
};

}  // namespace delassus
