#include "laws/signorini_coulomb_2d.hpp"

#include "laws/coulomb_cone.hpp"
#include "laws/fischer_burmeister.hpp"
#include "laws/law_registry.hpp"

#include <algorithm>
#include <cmath>

namespace delassus {

namespace {

using Vector = Eigen::Vector2d;
using Matrix = Eigen::Matrix2d;
using BlockMap = Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>;
using RowMajorMap = Eigen::Map<Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>;

// A one-contact answer must reach the relative error (coulomb_cone::relative_error)
// kTolerance·(1 + μ): a few thousand ulps, so rounding in ill-conditioned blocks passes and a
// wrong branch does not. The factor 1 + μ: the De Saxcé shift μ‖u_t‖ multiplies the rounding
// error of u_t by μ (measured: the error of exact branches grows as ≈ 1.5 ε μ for large μ).
constexpr double kTolerance = 1e-12;

// The closed-form fast path is taken when det W ≥ this × (|W_nn W_tt| + |W_nt W_tn|), i.e. for
// blocks conditioned to about 1e6 or better.
constexpr double kFastPathConditioning = 1e-6;

struct Candidate {
  Vector impulse = Vector::Zero();
  double error = 0.0;
};

// The status of an answer rather than of the branch that found it: r on the cone's edge with
// u_t = 0 up to rounding (a singular block's stick set meets the edge there, or stick and slide
// meet) is sticking.
ContactStatus status_of(const Matrix& w, const Vector& q, const Vector& r, double tolerance) {
  if (r.isZero(0.0)) return ContactStatus::separated;
  const Vector u = w * r + q;
  const double scale = std::max({q.lpNorm<Eigen::Infinity>(), r.lpNorm<Eigen::Infinity>(),
                                 u.lpNorm<Eigen::Infinity>(),
                                 (w.cwiseAbs() * r.cwiseAbs()).lpNorm<Eigen::Infinity>()});
  return std::abs(u(1)) <= tolerance * scale ? ContactStatus::sticking : ContactStatus::sliding;
}

// Sliding with r_t = −σ μ r_n (σ = +1: u_t ≥ 0, σ = −1: u_t ≤ 0): u_n = 0 gives
// r_n = −q_n / (W_nn − σ μ W_nt). Empty where the denominator is not positive (then r_n < 0, or
// u_n = q_n < 0 for every r_n) or r_n overflows.
std::optional<Vector> sliding_impulse(const Matrix& w, const Vector& q, double mu, double sigma) {
  const double denominator = w(0, 0) - sigma * mu * w(0, 1);
  if (!(denominator > 0.0)) return std::nullopt;
  const double normal = -q(0) / denominator;
  if (!std::isfinite(normal)) return std::nullopt;
  return Vector(normal, -sigma * mu * normal);
}

// The one-contact problem has no closed-form branch that holds exactly (rounding at a branch
// boundary, a singular block, or no solution at all): judge every candidate by its natural-map
// residual and keep the best. Only this path pays for an SVD.
Candidate best_candidate(const Matrix& w, const Vector& q, double mu,
                         const Eigen::FullPivLU<Matrix>& lu) {
  Candidate best;  // r = 0
  best.error = coulomb_cone::relative_error<2>(w, q, best.impulse, mu);
  const auto consider = [&](const Vector& impulse) {
    if (!impulse.allFinite()) return;
    const double error = coulomb_cone::relative_error<2>(w, q, impulse, mu);
    if (error < best.error) best = Candidate{impulse, error};
  };
  if (lu.isInvertible()) {
    const Vector stick = lu.solve(-q);
    consider(stick);
    // Nearly singular block: the error of −W⁻¹q lies along the near-null direction, which W
    // almost annihilates, so the projected point may still give u ≈ 0.
    consider(coulomb_cone::project<2>(stick, mu));
  }
  // Singular block (rank 1): W r = −q is the line r = −v₁(u₁ᵀq)/σ₁ + t v₂ when q ∈ range(W).
  const Eigen::JacobiSVD<Matrix> svd(w, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double sigma1 = svd.singularValues()(0);
  if (sigma1 > 0.0) {
    const Vector particular = -svd.matrixV().col(0) * (svd.matrixU().col(0).dot(q) / sigma1);
    if (const auto stick =
            coulomb_cone::nearest_point_on_line<2>(particular, svd.matrixV().col(1), mu))
      consider(*stick);
  }
  for (const double sigma : {1.0, -1.0})
    if (const auto slide = sliding_impulse(w, q, mu, sigma)) consider(*slide);
  return best;
}

}  // namespace

// Closed form over the four branches of the law: separation, stick, slide with u_t > 0, slide
// with u_t < 0. Each branch is accepted only on its exact sign conditions and a natural-map
// residual within tolerance, so an answer reported as converged is one; when none is, the best
// of all candidates is returned with converged = false.
LocalSolveResult SignoriniCoulomb2D::do_solve_local(const double* delassus_block,
                                                    const double* free_velocity, double mu,
                                                    double* impulse) const {
  const Matrix w = BlockMap(delassus_block);
  const Vector q = Eigen::Map<const Vector>(free_velocity);
  Eigen::Map<Vector> r(impulse);
  if (!w.allFinite() || !q.allFinite() || !(mu >= 0.0) || !std::isfinite(mu)) {
    r.setZero();
    return {false, ContactStatus::separated, 0};
  }
  // Separation: r = 0 is a solution exactly when u_n = q_n ≥ 0.
  if (q(0) >= 0.0) {
    r.setZero();
    return {true, ContactStatus::separated, 0};
  }
  // Fast path, the common case in NSGS (a well-conditioned block, a branch strictly inside its
  // conditions): stick and slide by Cramer's rule and their exact sign conditions, with no
  // residual check — stick has u = W r + q = 0 and slide u_n = 0 by construction, to rounding
  // of order cond(W) ε with cond(W) ≤ 1/kFastPathConditioning. Anything borderline (a branch
  // boundary, a nearly singular block) falls through to the guarded path below. Profiled on the
  // demo packing, this path takes the local solve from 85 % of an NSGS sweep to a small share.
  const double determinant = w(0, 0) * w(1, 1) - w(0, 1) * w(1, 0);
  const double determinant_scale = std::abs(w(0, 0) * w(1, 1)) + std::abs(w(0, 1) * w(1, 0));
  if (determinant > kFastPathConditioning * determinant_scale) {
    const double stick_normal = (-q(0) * w(1, 1) + q(1) * w(0, 1)) / determinant;
    const double stick_tangential = (q(0) * w(1, 0) - q(1) * w(0, 0)) / determinant;
    if (stick_normal > 0.0 && std::abs(stick_tangential) < mu * stick_normal) {
      r << stick_normal, stick_tangential;
      return {true, ContactStatus::sticking, 0};
    }
    for (const double sigma : {1.0, -1.0}) {
      const double denominator = w(0, 0) - sigma * mu * w(0, 1);
      if (!(denominator > kFastPathConditioning * std::abs(w(0, 0)))) continue;
      const double normal = -q(0) / denominator;
      const double tangential = -sigma * mu * normal;
      const double tangential_velocity = w(1, 0) * normal + w(1, 1) * tangential + q(1);
      if (normal > 0.0 && sigma * tangential_velocity > 0.0) {
        r << normal, tangential;
        return {true, ContactStatus::sliding, 0};
      }
    }
  }
  const double tolerance = kTolerance * (1.0 + mu);
  const auto accept = [&](const Vector& candidate) {
    return coulomb_cone::relative_error<2>(w, q, candidate, mu) <= tolerance;
  };
  // Stick: u = 0, r = −W⁻¹q inside the cone.
  const Eigen::FullPivLU<Matrix> lu(w);
  if (lu.isInvertible()) {
    const Vector stick = lu.solve(-q);
    if (coulomb_cone::contains<2>(stick, mu) && accept(stick)) {
      r = stick;
      return {true, status_of(w, q, stick, tolerance), 0};
    }
  }
  // Slide: r on the cone's edge opposite to u_t, u_n = 0.
  for (const double sigma : {1.0, -1.0}) {
    const auto slide = sliding_impulse(w, q, mu, sigma);
    if (!slide) continue;
    const double tangential_velocity = w.row(1).dot(*slide) + q(1);
    if (sigma * tangential_velocity >= 0.0 && accept(*slide)) {
      r = *slide;
      return {true, status_of(w, q, *slide, tolerance), 0};
    }
  }
  const Candidate best = best_candidate(w, q, mu, lu);
  r = best.impulse;
  return {best.error <= tolerance, status_of(w, q, best.impulse, tolerance), 0};
}

void SignoriniCoulomb2D::do_natural_map_residual(const double* impulse, const double* velocity,
                                                 double mu, double* residual) const {
  Eigen::Map<Vector> out(residual);
  out = coulomb_cone::natural_map<2>(Eigen::Map<const Vector>(impulse),
                                     Eigen::Map<const Vector>(velocity), mu);
}

// Alart & Curnier (1991), φ as in laws/interaction_law.hpp. On a kink the element of the Clarke
// Jacobian is the one of Siconos numerics' computeAlartCurnierSTD (whose A and B are our B and
// A): r_n − ρ_n u_n = 0 counts as not pressed, |r_t − ρ_t u_t| = radius as inside.
void SignoriniCoulomb2D::do_alart_curnier(const double* impulse, const double* velocity, double mu,
                                          const double* rho, double* residual,
                                          double* jacobian_impulse,
                                          double* jacobian_velocity) const {
  const double rn = impulse[0], rt = impulse[1], un = velocity[0], ut = velocity[1];
  const double normal_trial = rn - rho[0] * un;  // r_n − ρ_n u_n
  const double tangential_trial = rt - rho[1] * ut;
  const bool pressed = normal_trial > 0.0;
  const double radius = mu * (pressed ? normal_trial : 0.0);  // μ P_ℝ+(r_n − ρ_n u_n)
  RowMajorMap a(jacobian_impulse), b(jacobian_velocity);
  a.setZero();
  b.setZero();
  residual[0] = rn - (pressed ? normal_trial : 0.0);
  if (pressed)
    b(0, 0) = rho[0];
  else
    a(0, 0) = 1.0;
  if (std::abs(tangential_trial) <=
      radius) {  // inside the interval [−radius, radius]: φ_t = ρ_t u_t
    residual[1] = rt - tangential_trial;
    b(1, 1) = rho[1];
  } else {  // on its end: φ_t = r_t − σ μ P_ℝ+(r_n − ρ_n u_n)
    const double sign = tangential_trial > 0.0 ? 1.0 : -1.0;
    residual[1] = rt - sign * radius;
    a(1, 1) = 1.0;
    if (pressed) {
      a(1, 0) = -sign * mu;
      b(1, 0) = sign * mu * rho[0];
    }
  }
}

// z = (r_n, s, λ) with s = μ r_n + r_t ≥ 0 and λ = max(−u_t, 0); w = (u_n, u_t + λ, 2μ r_n − s).
//   r_n ⊥ u_n                       Signorini;
//   s ⊥ u_t + λ = max(u_t, 0)        u_t > 0 ⇒ r_t = −μ r_n;
//   λ ⊥ 2μ r_n − s = μ r_n − r_t     u_t < 0 ⇒ r_t = +μ r_n;
// and s ≥ 0, μ r_n − r_t ≥ 0 is |r_t| ≤ μ r_n. Conversely every solution of the LCP gives a
// solution r = P z of the law (λ is then max(−u_t, 0) except when r = 0, where any u_t is
// allowed).
std::optional<LcpForm> SignoriniCoulomb2D::do_lcp_form(double mu) const {
  LcpForm form;
  form.impulse_from_unknowns.resize(2, 3);
  form.impulse_from_unknowns << 1.0, 0.0, 0.0,  //
      -mu, 1.0, 0.0;
  form.slack_from_velocity.resize(3, 2);
  form.slack_from_velocity << 1.0, 0.0,  //
      0.0, 1.0,                          //
      0.0, 0.0;
  form.slack_from_unknowns.resize(3, 3);
  form.slack_from_unknowns << 0.0, 0.0, 0.0,  //
      0.0, 0.0, 1.0,                          //
      2.0 * mu, -1.0, 0.0;
  return form;
}

// Fischer–Burmeister with De Saxcé's change of variable: laws/fischer_burmeister.hpp (the
// Lorentz cone of R^2, where it is the 2D cone {|v_t| <= v_n} and ŵ = sign(w_t)).
void SignoriniCoulomb2D::do_fischer_burmeister(const double* impulse, const double* velocity,
                                               double mu, double* residual,
                                               double* jacobian_impulse,
                                               double* jacobian_velocity) const {
  fischer_burmeister::evaluate<2>(impulse, velocity, mu, residual, jacobian_impulse,
                                  jacobian_velocity);
}

// Registration (laws/law_registry.hpp). No fields: μ is the problem's, per contact.
extern const LawRegistration signorini_coulomb_2d_law = {
    .name = SignoriniCoulomb2D::law_name,
    .fields = {},
    .create = shared_stateless_law<SignoriniCoulomb2D>,
    .record = record_stateless_law<SignoriniCoulomb2D>,
};

}  // namespace delassus
