#pragma once
// The one interface every interaction law offers to every solver strategy (DESIGN.md, "Laws").
//
// A law acts on one contact α: its impulse r_α and relative velocity u_α, normal component
// first, then the tangential one(s): (r_n, r_t) in 2D, (r_n, r_t1, r_t2) in 3D. Arrays passed in
// are raw pointers of length `dimension()` (blocks: dimension² entries, row-major), so that
// strategies can hand in slices of their own storage without copies; implementations map them
// onto Eigen fixed-size types.
//
// Non-virtual interface (as Drake's SapConstraint): the public functions are the contract, the
// protected `do_…` functions are what a law implements.
//
// Writing a law to a file and reading it back is not part of this interface: a law that files
// must hold registers itself (laws/law_registry.hpp), and its record is taken there.

#include <Eigen/Dense>

#include <optional>
#include <string_view>

namespace delassus {

// Which branch of the law a local solve ended on.
enum class ContactStatus { separated, sticking, sliding };

struct LocalSolveResult {
  bool converged = true;  // false: the one-contact solver did not meet its own tolerance
  ContactStatus status = ContactStatus::separated;
  int iterations = 0;  // 0 for closed forms
};

// A polyhedral law written as a linear complementarity problem per contact:
//   z ≥ 0,  w = C u + D z + c ≥ 0,  zᵀw = 0,   with the impulse r = P z + e.
// With u = W r + q this gives the global LCP  M = C W P + D,  q_lcp = C (q + W e) + c  (block by
// block, e stacked over the contacts). e is a constant impulse offset (the cohesive shift −γ h e_n
// of laws/cohesive_contact_law.hpp), c a constant slack offset (the predicted jump of the
// cohesive zone spring, laws/cohesive_zone_law.hpp); empty means zero.
struct LcpForm {
  Eigen::MatrixXd impulse_from_unknowns;  // P: dimension × unknowns
  Eigen::MatrixXd slack_from_velocity;    // C: unknowns × dimension
  Eigen::MatrixXd slack_from_unknowns;    // D: unknowns × unknowns
  Eigen::VectorXd impulse_offset;         // e: dimension entries, or empty for none
  Eigen::VectorXd slack_offset;           // c: unknowns entries, or empty for none
  int unknowns() const { return static_cast<int>(slack_from_unknowns.rows()); }
};

class InteractionLaw {
 public:
  virtual ~InteractionLaw() = default;

  int dimension() const { return dimension_; }
  virtual std::string_view name() const = 0;

  // Throws std::invalid_argument naming the value when μ is not allowed for this law.
  virtual void check_friction_coefficient(double mu) const;

  // Exact (or safeguarded) solution of the one-contact problem u = W_αα r + q_α, law(u, r).
  // `impulse` holds a start value on entry (used by iterative local solvers) and the answer on
  // exit. `delassus_block` is W_αα, `free_velocity` is q_α plus the coupling to the others.
  LocalSolveResult solve_local(const double* delassus_block, const double* free_velocity, double mu,
                               double* impulse) const {
    return do_solve_local(delassus_block, free_velocity, mu, impulse);
  }

  // Natural-map residual of DESIGN.md's common error (De Saxcé shift, ρ = 1):
  //   F = r − P_K(r − (u + μ‖u_t‖ e_n)).  Zero exactly at a solution.
  void natural_map_residual(const double* impulse, const double* velocity, double mu,
                            double* residual) const {
    do_natural_map_residual(impulse, velocity, mu, residual);
  }

  // Alart–Curnier residual φ(r, u) with positive weights ρ = (ρ_n, ρ_t) and an element of its
  // generalized Jacobian, dφ = A dr + B du (A, B row-major dimension × dimension).
  //   φ_n = r_n − P_{ℝ+}(r_n − ρ_n u_n),  φ_t = r_t − P_{D(μ P_{ℝ+}(r_n − ρ_n u_n))}(r_t − ρ_t u_t)
  // `rho` has `dimension()` entries, but the tangential components share one weight: only
  // rho[0] and rho[1] are read (distinct ρ_t1 ≠ ρ_t2 would make φ = 0 a different friction law).
  void alart_curnier(const double* impulse, const double* velocity, double mu, const double* rho,
                     double* residual, double* jacobian_impulse, double* jacobian_velocity) const {
    do_alart_curnier(impulse, velocity, mu, rho, residual, jacobian_impulse, jacobian_velocity);
  }

  // Fischer–Burmeister residual φ(r, u) of the law's cone complementarity with De Saxcé's
  // change of variable (laws/fischer_burmeister.hpp: K ∋ r ⊥ û ∈ K* mapped onto the Lorentz
  // cone, φ = x + z − (x² + z²)^½ in its Jordan algebra), zero exactly at the law's solutions,
  // and an element of its generalized Jacobian dφ = A dr + B du (row-major, as alart_curnier).
  // Unlike Alart–Curnier it takes no weight ρ, and ½‖φ‖² is continuously differentiable.
  void fischer_burmeister(const double* impulse, const double* velocity, double mu,
                          double* residual, double* jacobian_impulse,
                          double* jacobian_velocity) const {
    do_fischer_burmeister(impulse, velocity, mu, residual, jacobian_impulse, jacobian_velocity);
  }

  // The exact LCP form where the law is polyhedral; std::nullopt where it is not (3D cones).
  std::optional<LcpForm> lcp_form(double mu) const { return do_lcp_form(mu); }

 protected:
  explicit InteractionLaw(int dimension);

  // For laws that carry their own μ: the base check, and μ equal to that parameter.
  void check_friction_coefficient_equals(double mu, double parameter) const;

  virtual LocalSolveResult do_solve_local(const double* delassus_block, const double* free_velocity,
                                          double mu, double* impulse) const = 0;
  virtual void do_natural_map_residual(const double* impulse, const double* velocity, double mu,
                                       double* residual) const = 0;
  virtual void do_alart_curnier(const double* impulse, const double* velocity, double mu,
                                const double* rho, double* residual, double* jacobian_impulse,
                                double* jacobian_velocity) const = 0;
  virtual void do_fischer_burmeister(const double* impulse, const double* velocity, double mu,
                                     double* residual, double* jacobian_impulse,
                                     double* jacobian_velocity) const = 0;
  virtual std::optional<LcpForm> do_lcp_form(double /*mu*/) const { return std::nullopt; }

 private:
  int dimension_;
};

}  // namespace delassus
