#pragma once
// The non-smooth cohesive contact law (Champagne, Renouf & Berthier 2014, section 2.2.2, eq. 5),
// the third-body law between detached particles: within the attraction distance (g ≤ d_w)
//   g ≥ 0,  r_n + γ ≥ 0,  g (r_n + γ) = 0,
// i.e. Signorini on the shifted reaction r_n + γ, so the contact holds up to a tensile force γ;
// beyond d_w plain Signorini–Coulomb. At velocity level over a step h (DESIGN.md, "Laws", law 2)
// this is 2D Signorini–Coulomb with friction μ on the shifted impulse
//   s = r + γ h e_n:   r_n ≥ −γ h,  |r_t| ≤ μ (r_n + γ h),
// friction acting on the shifted impulse (so a contact held by cohesion alone, r_n = 0, still
// resists sliding with μ γ h, as in LMGC90's cohesive laws). The local problem u = W r + q is the
// Signorini–Coulomb problem u = W s + (q − γ h W e_n): the closed form of
// laws/signorini_coulomb_2d.hpp applies unchanged.
//
// LocalSolveResult::status is that of s: separated means r = −γ h e_n (the contact pulls with γ
// and opens).
//
// The caller decides which law a contact has in a step: this one when g* ≤ d_w
// (within_attraction), plain Signorini–Coulomb otherwise. The μ a ContactProblem passes must
// equal parameters.friction (check_friction_coefficient). Polyhedral: the exact LCP form is
// Signorini–Coulomb's with the constant impulse offset r = P z − γ h e_n.

#include "laws/interaction_law.hpp"
#include "laws/signorini_coulomb_2d.hpp"

namespace delassus {

struct CohesiveContactParameters {
  double force = 0.0;     // γ, N, ≥ 0 (the pull-off force)
  double distance = 0.0;  // d_w, m, ≥ 0 (the attraction distance)
  double friction = 0.0;  // μ, ≥ 0

  // Throws std::invalid_argument naming the first parameter out of range, its value and what is
  // allowed.
  void validate() const;
};

// g ≤ d_w: the contact is in the attraction zone and the cohesive law applies.
bool within_attraction(const CohesiveContactParameters& parameters, double gap);

// η = γ / (P d t) of eq. (6), with the out-of-plane depth t of the 2D model (DESIGN.md, "Units"):
// P the normal pressure (Pa), d the particle diameter (m), t the depth (m).
double cohesion_number(double force, double pressure, double diameter, double depth);

class CohesiveContactLaw2D final : public InteractionLaw {
 public:
  // The impulse shift is γ h. Validates the parameters and h > 0 (std::invalid_argument).
  CohesiveContactLaw2D(const CohesiveContactParameters& parameters, double time_step);
  static constexpr std::string_view law_name = "cohesive_contact_2d";
  std::string_view name() const override { return law_name; }

  // μ must be finite, ≥ 0 and equal to parameters().friction.
  void check_friction_coefficient(double mu) const override;

  const CohesiveContactParameters& parameters() const { return parameters_; }
  double impulse_shift() const { return shift_; }  // γ h, N·s
  double time_step() const { return time_step_; }  // h, s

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
  std::optional<LcpForm> do_lcp_form(double mu) const override;

 private:
  Eigen::Vector2d shifted(const double* impulse) const;  // s = r + γ h e_n

  CohesiveContactParameters parameters_;
  double time_step_;
  double shift_;
  SignoriniCoulomb2D signorini_;
};

}  // namespace delassus
