#pragma once
// Box-constrained mixed complementarity problems (MCP) — the problem PETSc's SNES VI
// (vinewtonrsls, vinewtonssls) and Tao's complementarity solvers (ssils, ssfls, asils, asfls)
// take: find l ≤ x ≤ u with, for every component i,
//   x_i = l_i ⇒ F_i(x) ≥ 0,   x_i = u_i ⇒ F_i(x) ≤ 0,   l_i < x_i < u_i ⇒ F_i(x) = 0
// (SNESVISetVariableBounds, TaoSetVariableBounds; Ferris & Munson's MCP convention).
// An LCP(M, q) is the MCP with F(z) = M z + q on [0, +∞); each form below says how its unknowns
// x map onto what the framework's error judges (z for an LCP, the impulse r for a contact
// problem), so a strategy built on these solvers measures the common error of its own iterates.
//
// Forms of a contact problem (make_contact_mcp):
//  * normal    — every contact frictionless Signorini (μ = 0, 2D or 3D): x = r_n per contact,
//                F = W_nn r_n + q_n, x ∈ [0, ∞). Also the bound-constrained QP
//                min ½ r_nᵀ W_nn r_n + q_nᵀ r_n, r_n ≥ 0 (W symmetric PSD), whose KKT conditions
//                are exactly this LCP.
//  * lcp       — 2D friction: the exact LCP of contact_lcp.hpp (3 unknowns per contact).
//  * box       — 2D friction: x = (r_n, s) per contact, r_t = μ r_n s, r_n ∈ [0, ∞),
//                s ∈ [−1, 1], F = (u_n, u_t) with u = W r(x) + q. Bilinear in x, so the
//                Jacobian J = W ∂r/∂x changes every iteration (pattern of W's blocks, fixed).
// 3D friction (μ > 0) has no box or LCP form (the cone is not polyhedral).

#include "solvers/forms/contact_lcp.hpp"
#include "solvers/solver_strategy.hpp"

#include <memory>
#include <optional>
#include <string>

namespace delassus {

class BoxMcp {
 public:
  virtual ~BoxMcp() = default;

  PetscInt size() const { return size_; }
  // One word for views and messages: "lcp", "normal", "box".
  virtual std::string_view form() const = 0;

  // New vectors: x (the MCP's unknowns) and the bounds l, u (±PETSC_INFINITY where unbounded).
  OwnedVec create_unknowns() const;
  void bounds(Vec lower, Vec upper) const;

  // F(x) into `function`.
  virtual void function(Vec unknowns, Vec function) = 0;
  // The matrix the solvers get as Jacobian, on a fixed pattern; jacobian(x) refills it at x.
  // The solvers may overwrite its values between evaluations (the semismooth methods do).
  virtual Mat jacobian_matrix() = 0;
  virtual void jacobian(Vec unknowns) = 0;
  // Whether F(x) = M x + q with a constant M (the LCP and normal forms).
  virtual bool is_linear() const = 0;
  // For linear forms: M and q with F(x) = M x + q (null otherwise).
  virtual Mat linear_matrix() const { return nullptr; }
  virtual Vec linear_constant() const { return nullptr; }

  // The driver's vector (z or r) ↔ x: the start point from a (possibly zero) start value, and
  // what the framework's error judges from x (may be the same Vec as `unknowns` for an LCP).
  virtual void unknowns_from_driver(Vec driver, Vec unknowns) const = 0;
  virtual void driver_from_unknowns(Vec unknowns, Vec driver) const = 0;

 protected:
  PetscInt size_ = 0;
  // Per component: lower bound 0 and upper +∞, unless a form says otherwise.
  std::vector<double> lower_, upper_;
};

// LCP(M, q) itself: x = z.
std::unique_ptr<BoxMcp> make_lcp_mcp(const LcpProblem& problem);

enum class ContactMcpForm { lcp, box };

// The MCP of a contact problem: the normal form when every contact is frictionless
// Signorini–Coulomb (whatever `form` says), else the chosen 2D form. Throws Error naming
// `option_name` when the problem has 3D friction (no box or LCP form).
std::unique_ptr<BoxMcp> make_contact_mcp(const ContactProblem& problem, ContactMcpForm form,
                                         const std::string& option_name);

// The same MCP in units where its unknowns and F are of order one: x = σ x̂ for the components
// without an upper bound (z, r_n; the friction ratio s ∈ [−1, 1] is left alone) and
// F̂ = F / φ, with φ = ‖F(0)‖∞ (= ‖q‖∞) and σ = φ / max|J(0)|. Why: PETSc's VI solvers take
// absolute decisions — SNESVIGetActiveSetIS calls x "at its bound" within 1e-8 — so on a problem
// whose impulses are 1e-22 (fc2d_granularflowonwall: W ~ 1e3, q ~ 1e-19) every component looks
// active and Newton stalls. Solutions, the driver's vectors and the error are unchanged.
// A symmetric M stays symmetric (all components of the linear forms get the same σ).
std::unique_ptr<BoxMcp> make_scaled_mcp(BoxMcp& inner);

// True when every contact is frictionless Signorini–Coulomb: the contact problem is then the
// bound-constrained QP of the normal form.
bool is_frictionless_signorini(const ContactProblem& problem);

// The framework's error of MCP iterates for the monitors and convergence tests of PETSc's
// solvers: x is mapped onto what the driver judges (z or r) in a scratch Vec and measured
// through SolveContext::measure_error at most once per iteration (a monitor and a convergence
// test may both ask).
class McpErrorWatch {
 public:
  McpErrorWatch(const BoxMcp& mcp, SolveContext& context, Vec driver_like);
  // `fresh`: measure even if this iteration was measured (the solver may have moved x since,
  // e.g. a failed line search leaves its last trial point).
  double measure(Vec unknowns, PetscInt iteration, bool fresh = false);
  bool measured(PetscInt iteration) const { return measured_iteration_ == iteration; }
  double error() const { return error_; }
  // True once an error ≤ the tolerance was measured (the iterate of that moment is a solution).
  bool met_tolerance() const { return met_tolerance_; }
  SolveContext& context() const { return context_; }

  // PETSc callbacks must not let C++ exceptions cross PETSc's C frames: run `body`, keep the
  // message of what it threw (rethrown by the strategy after the solve) and return an error code.
  template <typename Body>
  PetscErrorCode guarded(Body&& body) {
    try {
      body();
      return 0;
    } catch (const std::exception& error) {
      failure_ = error.what();
      return PETSC_ERR_LIB;
    }
  }
  const std::optional<std::string>& failure() const { return failure_; }

 private:
  const BoxMcp& mcp_;
  SolveContext& context_;
  OwnedVec judged_;
  PetscInt measured_iteration_ = -1;
  double error_ = 0.0;
  bool met_tolerance_ = false;
  std::optional<std::string> failure_;
};

}  // namespace delassus
