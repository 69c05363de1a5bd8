#pragma once
// The cohesive zone model (CZM) of Raous, Cangémi & Cocu (CMAME 177, 1999) with Frémond's
// adhesion β (paper: Champagne, Renouf & Berthier 2014, section 2.2.1, eq. 4), in 2D, as the
// first-body law between bonded particles (DESIGN.md, "Laws", law 3).
//
// Model (Raous et al.): the interface carries an elastic spring whose stiffness is damaged by β,
//   R_coh = −β² (C_n ⟨δ_n⟩₊, C_t δ_t)            (traction, Pa; δ the displacement jump, m),
// in parallel with unilateral contact and Coulomb friction acting on the rest of the reaction:
//   s = R − R_coh satisfies Signorini–Coulomb (μ),   β̇ = −(1/b) (w − β (C_n δ_n² + C_t δ_t²))⁻.
// Raous writes the spring linear in δ_n because his Signorini condition keeps δ_n ≥ 0; here the
// unilateral condition is at velocity level (NSCD) and δ_n may end a step slightly negative, so
// the spring only pulls (⟨·⟩₊) and compression is left to Signorini, which is the same law
// wherever δ_n ≥ 0. Friction acts on the non-cohesive part s (Raous' |s_t| ≤ μ s_n); μ = 0 in
// the paper.
//
// Discretisation (Moreau–Jean, impulses over the step h): β is frozen during the solve (it is
// the adhesion at the start of the step), and the jump is taken at the END of the step, so the
// spring is implicit and piecewise linear in this step's relative velocity u:
//   δ_end = δ_predicted + jump_rate · u        (θ-method: δ_predicted = δ + (1−θ) h u_old,
//                                                jump_rate = θ h),
//   R_coh(u) = −h S β² (C_n ⟨δ_end,n⟩₊, C_t δ_end,t)     (impulse, N·s; S the bond area, m²),
// and the law on the total impulse r is: s = r − R_coh(u) satisfies 2D Signorini–Coulomb with
// (u, s). The local problem u = W r + q becomes, on the branch where the normal spring is
// active (δ_end,n > 0) or not, with R_coh = −c − K u (c, K diagonal and constant on a branch),
//   u = W' s + q',  W' = (I + W K)⁻¹ W,  q' = (I + W K)⁻¹ (q − W c),
// a Signorini–Coulomb problem solved by its closed form (laws/signorini_coulomb_2d.hpp); the
// branch whose answer has the sign it assumed is the solution (I + W K is invertible for
// W ⪰ 0, K ⪰ 0: it is similar to I + K^½ W K^½).
//
// Velocity variable. u is the problem's velocity. When the stepper shifts q_n by max(g*, 0)/h
// (DESIGN.md law 1, so that an open bond may close), u is that shifted velocity ũ = u_true +
// g*⁺/h and the stepper must pass predicted_jump_n − jump_rate · g*⁺/h so that δ_end stays the
// true jump at the end of the step. Without that shift, velocity-level Signorini forbids an
// open bond from closing (no elastic unloading).
//
// Status. LocalSolveResult::status is that of the Signorini–Coulomb part s: separated means
// s = 0 (the spring alone carries the impulse, r = R_coh), sticking / sliding as for
// Signorini–Coulomb.
//
// Friction. The μ a ContactProblem passes per contact is the μ of the Signorini–Coulomb part and
// must equal parameters.friction (check_friction_coefficient refuses any other value, so a
// problem whose friction vector disagrees with its law table fails validate()).
//
// LCP form (lemke, enum, vi and tao through solvers/forms/contact_lcp.hpp). The law is polyhedral,
// so it is an LCP exactly, with the spring impulses as extra unknowns. With k = h S β² (C_n, C_t),
// θh = jump_rate > 0 and x_t = k_t δ_end,t, unknowns z = (s_n, [σ, λ], π, η⁺, η⁻) ≥ 0 and
//   r = (s_n − π,  s_t − (η⁺ − η⁻)),  s_t = −μ s_n + σ          (s_t = 0, no σ, λ, when μ = 0)
//   w_sn = u_n,  w_σ = u_t + λ,  w_λ = 2μ s_n − σ                 (Signorini–Coulomb's form on s)
//   w_π  =  π / (k_n θh) − u_n − δ_pred,n / θh  = (π − k_n δ_end,n) / (k_n θh)
//   w_η+ = η⁺ / (k_t θh) − u_t − δ_pred,t / θh  = (η⁺ − x_t) / (k_t θh)
//   w_η− = η⁻ / (k_t θh) + u_t + δ_pred,t / θh  = (η⁻ + x_t) / (k_t θh).
// Each spring pair y ≥ 0 ⊥ y − x ≥ 0 has the one solution y = ⟨x⟩₊ (y > 0 forces y = x > 0,
// y = 0 needs x ≤ 0), so π = k_n ⟨δ_end,n⟩₊, η⁺ = ⟨x_t⟩₊, η⁻ = ⟨−x_t⟩₊ and η⁺ − η⁻ = x_t
// exactly: r = s + R_coh(u) with s solving Signorini–Coulomb. Conversely every solution of the
// law gives z (π, η± as above; σ, λ as in laws/signorini_coulomb_2d.cpp): the two are the same
// problem. The −δ terms are LcpForm::slack_offset. The slacks are divided by k θh so that they
// are velocities like u_n and C = Pᵀ on the spring rows: for μ = 0 the global
// M = Pᵀ W P + diag(0, 1/(k_n θh), 1/(k_t θh), 1/(k_t θh)) is symmetric positive semidefinite
// (a convex QP), positive definite on the spring unknowns, which are unique. The tangential
// spring is split in two one-sided pairs rather than a free η = η⁺ − η⁻ with two opposite
// inequalities, which would leave η⁺ + η⁻ undetermined and M singular.
// Rows drop out where a spring is constant or absent: β = 0 is Signorini–Coulomb's form; C_t = 0
// drops η±; jump_rate = 0 makes both springs constant, R_coh = −(k_n ⟨δ_pred,n⟩₊, k_t δ_pred,t),
// an LcpForm::impulse_offset. Where 1/(k θh) or δ_pred/θh overflow (k θh below ~1e-308) there
// is no finite form and lcp_form returns std::nullopt.
//
// What the stepper stores per bond: β (adhesion), δ (the jump, 2 components), S (area); per step
// it builds one CohesiveZoneLaw2D from (parameters, CohesiveBondStep{β, S, δ_predicted,
// jump_rate, h}), solves, then sets δ ← δ_end(u) (jump_at_end) and β ← updated_adhesion(…). When
// β reaches 0 the bond is broken: the contact becomes a third-body contact
// (laws/cohesive_contact_law.hpp or plain Signorini–Coulomb).

#include "laws/interaction_law.hpp"
#include "laws/signorini_coulomb_2d.hpp"

namespace delassus {

struct CohesiveZoneParameters {
  double normal_stiffness = 0.0;      // C_n, Pa/m, > 0
  double tangential_stiffness = 0.0;  // C_t, Pa/m, ≥ 0
  double decohesion_energy = 0.0;     // w, J/m², > 0
  double viscosity = 0.0;             // b, J·s/m², ≥ 0; 0 = rate independent
  double friction = 0.0;              // μ of the Signorini–Coulomb part, ≥ 0 (0 in the paper)
  double breaking_adhesion = 0.0;     // β below this becomes exactly 0 (broken), in [0, 1)

  // Throws std::invalid_argument naming the first parameter out of range, its value and what is
  // allowed.
  void validate() const;
};

// The frozen state of one bond for one time step.
struct CohesiveBondStep {
  double adhesion = 1.0;  // β ∈ [0, 1] at the start of the step
  double area = 0.0;      // S, m², > 0
  Eigen::Vector2d predicted_jump = Eigen::Vector2d::Zero();  // δ_predicted (n, t), m
  double jump_rate = 0.0;  // θ h, s: δ_end = δ_predicted + θ h u
  double time_step = 0.0;  // h, s, > 0

  void validate() const;  // std::invalid_argument as CohesiveZoneParameters::validate
};

// Traction of the bond, −β² (C_n ⟨δ_n⟩₊, C_t δ_t) (Pa; negative normal = tensile, as impulses).
Eigen::Vector2d cohesive_traction(const CohesiveZoneParameters& parameters, double adhesion,
                                  const Eigen::Vector2d& jump);

// Elastic energy per area stored in the bond, ½ β² (C_n ⟨δ_n⟩₊² + C_t δ_t²) (J/m²).
double cohesive_elastic_energy(const CohesiveZoneParameters& parameters, double adhesion,
                               const Eigen::Vector2d& jump);

// Pure opening with b = 0: the traction peaks at √(w C_n) at the opening √(w / C_n), then
// follows w² / (C_n δ³); the work to full separation is w per area.
double peak_normal_traction(const CohesiveZoneParameters& parameters);
double critical_normal_opening(const CohesiveZoneParameters& parameters);

// β after a converged step ending with the jump δ_end, eq. (4) discretised implicitly in β with
// Y = C_n ⟨δ_n⟩₊² + C_t δ_t²:
//   b = 0: β = min(β_old, w / Y)   (β_old when Y = 0);
//   b > 0: β = (b β_old + h w) / (b + h Y) when that is below β_old (βY > w), else β_old;
// clamped to [0, 1]; below breaking_adhesion it is exactly 0. Never increases. Throws
// std::invalid_argument for β_old ∉ [0, 1], h ≤ 0 or a non-finite jump.
double updated_adhesion(const CohesiveZoneParameters& parameters, double adhesion_old,
                        const Eigen::Vector2d& jump_end, double time_step);

class CohesiveZoneLaw2D final : public InteractionLaw {
 public:
  // Validates both arguments (std::invalid_argument).
  CohesiveZoneLaw2D(const CohesiveZoneParameters& parameters, const CohesiveBondStep& step);
  static constexpr std::string_view law_name = "cohesive_zone_2d";
  std::string_view name() const override { return law_name; }

  // μ must be finite, ≥ 0 and equal to parameters().friction.
  void check_friction_coefficient(double mu) const override;

  const CohesiveZoneParameters& parameters() const { return parameters_; }
  const CohesiveBondStep& step() const { return step_; }

  // δ_end = δ_predicted + jump_rate · u, for the velocity u the solve returned.
  Eigen::Vector2d jump_at_end(const Eigen::Vector2d& velocity) const;
  // R_coh(u) = −h S β² (C_n ⟨δ_end,n⟩₊, C_t δ_end,t), the spring's impulse over the step.
  Eigen::Vector2d cohesive_impulse(const Eigen::Vector2d& velocity) const;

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
  // The exact LCP form of the header's "LCP form" paragraph (1 to 6 unknowns).
  std::optional<LcpForm> do_lcp_form(double mu) const override;

 private:
  // R_coh = −constant − diag(stiffness) u on the branch (normal spring active or not).
  struct Branch {
    Eigen::Vector2d constant;
    Eigen::Vector2d stiffness;
  };
  Branch branch(bool normal_active) const;
  bool normal_active(const Eigen::Vector2d& velocity) const;  // δ_end,n > 0
  // The Signorini–Coulomb impulse s = r − R_coh(u).
  Eigen::Vector2d signorini_impulse(const Eigen::Vector2d& impulse,
                                    const Eigen::Vector2d& velocity) const;

  CohesiveZoneParameters parameters_;
  CohesiveBondStep step_;
  double spring_scale_;  // h S β²
  SignoriniCoulomb2D signorini_;
};

}  // namespace delassus
