#include "laws/signorini_coulomb_3d.hpp"

#include "laws/coulomb_cone.hpp"
#include "laws/fischer_burmeister.hpp"
#include "laws/law_registry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace delassus {

namespace {

using Vector = Eigen::Vector3d;
using Matrix = Eigen::Matrix3d;
using BlockMap = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
using RowMajorMap = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

// A one-contact answer must reach the relative error (coulomb_cone::relative_error)
// kTolerance·(1 + μ): a few thousand ulps, so rounding in ill-conditioned blocks passes and a
// wrong branch does not. The factor 1 + μ: the De Saxcé shift μ‖u_t‖ multiplies the rounding
// error of u_t by μ (measured: the error of exact branches grows as ≈ 1.5 ε μ for large μ).
constexpr double kTolerance = 1e-12;

// Sliding-angle scan: g (below) is a trigonometric polynomial of degree 2, so it has at most four
// roots and g' at most four. Each of the 64 cells (π/32 wide) is split at the extremum of g in
// it, so two roots in one cell are still bracketed apart; 16 candidates hold them all.
constexpr int kScanPoints = 64;
constexpr int kMaxAngles = 16;
constexpr int kMaxRootIterations = 100;

struct Candidate {
  Vector impulse = Vector::Zero();
  double error = std::numeric_limits<double>::infinity();
};

// The status of an answer rather than of the branch that found it: r on the cone's boundary
// with u_t = 0 up to rounding (a singular block's stick set meets the boundary there, or stick
// and slide meet) is sticking.
ContactStatus status_of(const Matrix& w, const Vector& q, const Vector& r, double tolerance) {
  if (r.isZero(0.0)) return ContactStatus::separated;
  const Vector u = w * r + q;
  const double scale = std::max({q.lpNorm<Eigen::Infinity>(), r.lpNorm<Eigen::Infinity>(),
                                 u.lpNorm<Eigen::Infinity>(),
                                 (w.cwiseAbs() * r.cwiseAbs()).lpNorm<Eigen::Infinity>()});
  return u.tail<2>().lpNorm<Eigen::Infinity>() <= tolerance * scale ? ContactStatus::sticking
                                                                    : ContactStatus::sliding;
}

struct ScanGrid {
  double cosine[kScanPoints + 1];
  double sine[kScanPoints + 1];
  double angle[kScanPoints + 1];
};

const ScanGrid& scan_grid() {
  static const ScanGrid grid = [] {
    ScanGrid g{};
    for (int k = 0; k <= kScanPoints; ++k) {
      g.angle[k] = 2.0 * std::numbers::pi * k / kScanPoints;
      g.cosine[k] = std::cos(g.angle[k]);
      g.sine[k] = std::sin(g.angle[k]);
    }
    // θ = 2π is θ = 0: the same g to the last bit, or a root at 0 would show a different
    // rounded sign on each side of the seam and be missed.
    g.cosine[kScanPoints] = g.cosine[0];
    g.sine[kScanPoints] = g.sine[0];
    return g;
  }();
  return grid;
}

// The sliding branch. On the cone's boundary r = r_n (1, −μ e), e = (cos θ, sin θ) the direction
// of slip; u_n = 0 gives r_n(θ) = −q_n / d(θ) with d(θ) = W_nn − μ W_nt·e, and then
//   u_t(θ) = q_t + r_n(θ) (W_tn − μ W_tt e).
// The law needs u_t = λ e with λ ≥ 0 and r_n > 0, i.e. (q_n < 0 here) d(θ) > 0 and
//   u_t(θ) × e = 0,  u_t(θ)·e ≥ 0.
// u_t × e has poles where d(θ) = 0, which a sign-change scan would take for roots; multiplied by
// d(θ) > 0 it becomes
//   g(θ) = v(θ) × e(θ),  v(θ) = d(θ) q_t − q_n (W_tn − μ W_tt e)  (= d(θ) u_t(θ)),
// smooth and a trigonometric polynomial of degree 2 in θ (cf. the quartic of Bertails-Descoubes,
// Cadoux, Daviet & Acary 2011 for the same one-contact problem). Roots with d(θ) ≤ 0 or v·e < 0
// are not solutions; the natural-map residual sorts them out.
class SlidingEquation {
 public:
  SlidingEquation(const Matrix& w, const Vector& q, double mu)
      : w_nn_(w(0, 0)),
        w_nt_(w(0, 1), w(0, 2)),
        w_tn_(w(1, 0), w(2, 0)),
        w_tt_(w.bottomRightCorner<2, 2>()),
        q_n_(q(0)),
        q_t_(q(1), q(2)),
        mu_(mu) {}

  double denominator(double c, double s) const {
    return w_nn_ - mu_ * (w_nt_(0) * c + w_nt_(1) * s);
  }

  // g(θ), from cos θ and sin θ.
  double value(double c, double s) const {
    const Eigen::Vector2d v = slip_times_denominator(c, s);
    return v(0) * s - v(1) * c;
  }

  // g'(θ) = v' × e + v × e',  e' = (−sin θ, cos θ).
  double derivative(double c, double s) const {
    const Eigen::Vector2d e_prime(-s, c);
    const Eigen::Vector2d v = slip_times_denominator(c, s);
    const Eigen::Vector2d v_prime =
        (-mu_ * w_nt_.dot(e_prime)) * q_t_ + (q_n_ * mu_) * (w_tt_ * e_prime);
    return v_prime(0) * s - v_prime(1) * c + v(0) * c + v(1) * s;
  }

  // r(θ), or nothing where d(θ) ≤ 0 (no finite r_n ≥ 0 closes the gap).
  std::optional<Vector> impulse(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double d = denominator(c, s);
    if (!(d > 0.0)) return std::nullopt;
    const double normal = -q_n_ / d;
    if (!std::isfinite(normal)) return std::nullopt;
    return Vector(normal, -mu_ * normal * c, -mu_ * normal * s);
  }

 private:
  Eigen::Vector2d slip_times_denominator(double c, double s) const {
    const Eigen::Vector2d e(c, s);
    return denominator(c, s) * q_t_ - q_n_ * (w_tn_ - mu_ * (w_tt_ * e));
  }

  double w_nn_;
  Eigen::Vector2d w_nt_, w_tn_;
  Eigen::Matrix2d w_tt_;
  double q_n_;
  Eigen::Vector2d q_t_;
  double mu_;
};

// Brent's method (Brent 1973, ch. 4: inverse quadratic interpolation, secant and bisection) on a
// bracket [a, b] with f(a) f(b) < 0; converges to machine precision in θ. `evaluations` counts
// calls of f.
template <class Function>
double refine_root(const Function& f, double a, double b, double fa, double fb, int& evaluations) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double c = a, fc = fa, d = b - a, e = d;
  for (int iteration = 0; iteration < kMaxRootIterations; ++iteration) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate so far
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double resolution = 2.0 * eps * std::abs(b) + 2.0 * eps;
    const double half = 0.5 * (c - b);
    if (std::abs(half) <= resolution || fb == 0.0) return b;
    if (std::abs(e) >= resolution && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double s = fb / fa;
      if (a == c) {  // secant
        p = 2.0 * half * s;
        q = 1.0 - s;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc, r = fb / fc;
        p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0)
        q = -q;
      else
        p = -p;
      // Interpolate only while it stays inside the bracket and shrinks fast enough.
      if (2.0 * p < std::min(3.0 * half * q - std::abs(resolution * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = e = half;
      }
    } else {
      d = e = half;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > resolution ? d : std::copysign(resolution, half);
    fb = f(b);
    ++evaluations;
  }
  return b;
}

// Every root of g on [0, 2π). Each grid cell is first split at the extremum of g inside it (a
// sign change of g'), so that two close roots, which a plain sign-change scan would miss, are
// bracketed apart; an extremum where g comes close to zero without crossing (a near-double
// root) is kept as a candidate too.
int sliding_angles(const SlidingEquation& equation, double (&angles)[kMaxAngles],
                   int& evaluations) {
  const ScanGrid& grid = scan_grid();
  const auto g = [&](double theta) { return equation.value(std::cos(theta), std::sin(theta)); };
  const auto g_prime = [&](double theta) {
    return equation.derivative(std::cos(theta), std::sin(theta));
  };
  double value[kScanPoints + 1], slope[kScanPoints + 1];
  for (int k = 0; k <= kScanPoints; ++k) {
    value[k] = equation.value(grid.cosine[k], grid.sine[k]);
    slope[k] = equation.derivative(grid.cosine[k], grid.sine[k]);
  }
  int count = 0;
  const auto add = [&](double theta) {
    if (count < kMaxAngles) angles[count++] = theta;
  };
  for (int k = 0; k < kScanPoints; ++k) {
    double point[3] = {grid.angle[k], grid.angle[k + 1], 0.0};
    double at[3] = {value[k], value[k + 1], 0.0};
    int points = 2;
    if ((slope[k] > 0.0 && slope[k + 1] < 0.0) || (slope[k] < 0.0 && slope[k + 1] > 0.0)) {
      const double extremum =
          refine_root(g_prime, point[0], point[1], slope[k], slope[k + 1], evaluations);
      const double at_extremum = g(extremum);
      ++evaluations;
      point[2] = point[1];
      at[2] = at[1];
      point[1] = extremum;
      at[1] = at_extremum;
      points = 3;
      if ((at_extremum > 0.0) == (at[0] > 0.0) && (at_extremum > 0.0) == (at[2] > 0.0) &&
          std::abs(at_extremum) < std::min(std::abs(at[0]), std::abs(at[2])))
        add(extremum);
    }
    for (int i = 0; i + 1 < points; ++i) {
      if (at[i] == 0.0)
        add(point[i]);
      else if ((at[i] > 0.0 && at[i + 1] < 0.0) || (at[i] < 0.0 && at[i + 1] > 0.0))
        add(refine_root(g, point[i], point[i + 1], at[i], at[i + 1], evaluations));
    }
  }
  return count;
}

// NSGS calls the local solve again and again with slowly changing data: from the slip angle of
// the start value, a few Newton steps on g usually land on a root at a fraction of the scan's
// cost. Any root reached is checked like the scan's; a miss only costs the scan.
std::optional<Vector> warm_sliding_impulse(const SlidingEquation& equation, const Vector& start,
                                           int& evaluations) {
  constexpr int kWarmIterations = 6;
  // A Newton step longer than this (radians) means the start angle is not near a root.
  constexpr double kMaxWarmStep = 0.5;
  // Converged when the step is a few ulps of θ.
  constexpr double kWarmStepUlps = 4.0;
  if (!(start(0) > 0.0) || (start(1) == 0.0 && start(2) == 0.0)) return std::nullopt;
  double theta = std::atan2(-start(2), -start(1));  // r_t = −μ r_n e
  for (int iteration = 0; iteration < kWarmIterations; ++iteration) {
    const double c = std::cos(theta), s = std::sin(theta);
    const double slope = equation.derivative(c, s);
    if (!(slope != 0.0)) return std::nullopt;
    const double step = equation.value(c, s) / slope;
    evaluations += 2;
    if (!std::isfinite(step) || std::abs(step) > kMaxWarmStep) return std::nullopt;
    theta -= step;
    if (std::abs(step) <=
        kWarmStepUlps * std::numeric_limits<double>::epsilon() * (1.0 + std::abs(theta)))
      return equation.impulse(theta);
  }
  return std::nullopt;
}

// No branch held exactly (rounding at a branch boundary, a singular block, or no solution at
// all): the best sticking candidate by natural-map residual, r = 0 included. Only this path
// pays for an SVD.
Candidate best_sticking_candidate(const Matrix& w, const Vector& q, double mu,
                                  const Eigen::FullPivLU<Matrix>& lu) {
  Candidate best;
  best.impulse.setZero();
  best.error = coulomb_cone::relative_error<3>(w, q, best.impulse, mu);
  const auto consider = [&](const Vector& impulse) {
    if (!impulse.allFinite()) return;
    const double error = coulomb_cone::relative_error<3>(w, q, impulse, mu);
    if (error < best.error) best = Candidate{impulse, error};
  };
  if (lu.isInvertible()) {
    const Vector stick = lu.solve(-q);
    consider(stick);
    // Nearly singular block: the error of −W⁻¹q lies along the near-null direction, which W
    // almost annihilates, so the projected point may still give u ≈ 0.
    consider(coulomb_cone::project<3>(stick, mu));
  }
  // Singular block: W r = −q is an affine set when q ∈ range(W). Rank 2: the line
  // r = −Σᵢ₌₁² vᵢ(uᵢᵀq)/σᵢ + t v₃; rank 1: the plane v₁ᵀr = −u₁ᵀq/σ₁.
  const Eigen::JacobiSVD<Matrix> svd(w, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector sigma = svd.singularValues();
  const Matrix& left = svd.matrixU();
  const Matrix& right = svd.matrixV();
  if (sigma(1) > 0.0) {
    const Vector particular = -right.col(0) * (left.col(0).dot(q) / sigma(0)) -
                              right.col(1) * (left.col(1).dot(q) / sigma(1));
    if (const auto stick = coulomb_cone::nearest_point_on_line<3>(particular, right.col(2), mu))
      consider(*stick);
  }
  if (sigma(0) > 0.0) {
    const Vector normal = right.col(0);
    if (const auto stick =
            coulomb_cone::point_on_hyperplane<3>(normal, -left.col(0).dot(q) / sigma(0), mu))
      consider(*stick);
  }
  return best;
}

}  // namespace

// Separation and stick in closed form; sliding by the exhaustive root search of sliding_angles
// on a smooth scalar equation, each root refined by Brent's method to machine precision, the
// root with the smallest natural-map residual kept (after a cheap attempt from the start value's
// slip angle). Every answer reported as converged has met the tolerance kTolerance·(1 + μ);
// `iterations` counts evaluations of g and g' in Newton steps and root refinements, not the
// fixed scan of 65 points.
LocalSolveResult SignoriniCoulomb3D::do_solve_local(const double* delassus_block,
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
  const double tolerance = kTolerance * (1.0 + mu);
  const auto error_of = [&](const Vector& candidate) {
    return coulomb_cone::relative_error<3>(w, q, candidate, mu);
  };
  const Eigen::FullPivLU<Matrix> lu(w);
  Candidate best_sliding;
  int evaluations = 0;
  if (mu == 0.0) {
    // Frictionless: K is the half-line, r = (−q_n/W_nn, 0, 0), whatever u_t.
    if (w(0, 0) > 0.0) {
      const Vector active(-q(0) / w(0, 0), 0.0, 0.0);
      const double error = error_of(active);
      if (error <= tolerance) {
        r = active;
        return {true, status_of(w, q, active, tolerance), 0};
      }
      if (active.allFinite()) best_sliding = Candidate{active, error};
    }
  } else {
    // Stick: u = 0, r = −W⁻¹q inside the cone.
    if (lu.isInvertible()) {
      const Vector stick = lu.solve(-q);
      if (coulomb_cone::contains<3>(stick, mu) && error_of(stick) <= tolerance) {
        r = stick;
        return {true, status_of(w, q, stick, tolerance), 0};
      }
    }
    // Slide.
    const SlidingEquation equation(w, q, mu);
    if (const auto slide = warm_sliding_impulse(equation, r, evaluations)) {
      const double error = error_of(*slide);
      if (error <= tolerance) {
        r = *slide;
        return {true, status_of(w, q, *slide, tolerance), evaluations};
      }
    }
    double angles[kMaxAngles];
    const int count = sliding_angles(equation, angles, evaluations);
    for (int i = 0; i < count; ++i) {
      const auto slide = equation.impulse(angles[i]);
      if (!slide) continue;
      const double error = error_of(*slide);
      if (error < best_sliding.error) best_sliding = Candidate{*slide, error};
    }
    if (best_sliding.error <= tolerance) {
      r = best_sliding.impulse;
      return {true, status_of(w, q, best_sliding.impulse, tolerance), evaluations};
    }
  }
  Candidate best = best_sticking_candidate(w, q, mu, lu);
  if (best_sliding.error < best.error) best = best_sliding;
  r = best.impulse;
  return {best.error <= tolerance, status_of(w, q, best.impulse, tolerance), evaluations};
}

void SignoriniCoulomb3D::do_natural_map_residual(const double* impulse, const double* velocity,
                                                 double mu, double* residual) const {
  Eigen::Map<Vector> out(residual);
  out = coulomb_cone::natural_map<3>(Eigen::Map<const Vector>(impulse),
                                     Eigen::Map<const Vector>(velocity), mu);
}

// Alart & Curnier (1991), φ as in laws/interaction_law.hpp, with ONE tangential weight
// ρ_t = rho[1]; rho[2] is not read. With two different weights, x_t = r_t − diag(ρ_t1, ρ_t2) u_t
// is no longer parallel to u_t while sliding, so φ = 0 would put the friction against
// diag(ρ_t) u_t instead of u_t: it would not be Coulomb's law (Siconos numerics'
// computeAlartCurnierSTD also reads rho[1] only).
// With x_t = r_t − ρ_t u_t, s the disc's radius and, outside the disc, ê = x_t/‖x_t‖,
// κ = s/‖x_t‖ ∈ [0, 1):
//   φ_t = r_t − s ê,  ∂φ_t/∂r_t = I − κ(I − êêᵀ),  ∂φ_t/∂u_t = ρ_t κ(I − êêᵀ),
//   ∂φ_t/∂r_n = −μ ê,  ∂φ_t/∂u_n = μ ρ_n ê  (the last two only while r_n − ρ_n u_n > 0).
// On a kink the element of the Clarke Jacobian is the one of Siconos numerics'
// computeAlartCurnierSTD (whose A and B are our B and A): r_n − ρ_n u_n = 0 counts as not
// pressed, ‖x_t‖ = s as inside. κ is formed as a ratio so that a tiny ‖x_t‖ cannot overflow.
void SignoriniCoulomb3D::do_alart_curnier(const double* impulse, const double* velocity, double mu,
                                          const double* rho, double* residual,
                                          double* jacobian_impulse,
                                          double* jacobian_velocity) const {
  const Vector r = Eigen::Map<const Vector>(impulse);
  const Vector u = Eigen::Map<const Vector>(velocity);
  const double normal_trial = r(0) - rho[0] * u(0);  // r_n − ρ_n u_n
  const double rho_t = rho[1];
  const Eigen::Vector2d tangential_trial = r.tail<2>() - rho_t * u.tail<2>();
  const bool pressed = normal_trial > 0.0;
  const double radius = mu * (pressed ? normal_trial : 0.0);  // μ P_ℝ+(r_n − ρ_n u_n)
  RowMajorMap a(jacobian_impulse), b(jacobian_velocity);
  a.setZero();
  b.setZero();
  residual[0] = r(0) - (pressed ? normal_trial : 0.0);
  if (pressed)
    b(0, 0) = rho[0];
  else
    a(0, 0) = 1.0;
  const double trial_norm = std::hypot(tangential_trial(0), tangential_trial(1));
  if (trial_norm <= radius) {  // inside the disc: φ_t = ρ_t u_t
    Eigen::Map<Eigen::Vector2d>(residual + 1) = r.tail<2>() - tangential_trial;
    b.bottomRightCorner<2, 2>() = rho_t * Eigen::Matrix2d::Identity();
    return;
  }
  const Eigen::Vector2d direction = tangential_trial / trial_norm;  // ê; trial_norm > radius ≥ 0
  const double ratio = radius / trial_norm;                         // κ
  const Eigen::Matrix2d across =
      Eigen::Matrix2d::Identity() - direction * direction.transpose();  // I − êêᵀ
  Eigen::Map<Eigen::Vector2d>(residual + 1) = r.tail<2>() - radius * direction;
  a.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() - ratio * across;
  b.bottomRightCorner<2, 2>() = (rho_t * ratio) * across;
  if (pressed) {
    a.block<2, 1>(1, 0) = -mu * direction;
    b.block<2, 1>(1, 0) = (mu * rho[0]) * direction;
  }
}

// The Coulomb cone of 3D friction is not polyhedral, so only μ = 0 has an exact LCP: one
// unknown z = r_n with slack w = u_n, and r = (z, 0, 0).
std::optional<LcpForm> SignoriniCoulomb3D::do_lcp_form(double mu) const {
  if (mu != 0.0) return std::nullopt;
  LcpForm form;
  form.impulse_from_unknowns = Eigen::MatrixXd::Zero(3, 1);
  form.impulse_from_unknowns(0, 0) = 1.0;
  form.slack_from_velocity = Eigen::MatrixXd::Zero(1, 3);
  form.slack_from_velocity(0, 0) = 1.0;
  form.slack_from_unknowns = Eigen::MatrixXd::Zero(1, 1);
  return form;
}

// Fischer–Burmeister with De Saxcé's change of variable: laws/fischer_burmeister.hpp (the
// Lorentz cone of R^3).
void SignoriniCoulomb3D::do_fischer_burmeister(const double* impulse, const double* velocity,
                                               double mu, double* residual,
                                               double* jacobian_impulse,
                                               double* jacobian_velocity) const {
  fischer_burmeister::evaluate<3>(impulse, velocity, mu, residual, jacobian_impulse,
                                  jacobian_velocity);
}

// Registration (laws/law_registry.hpp). No fields: μ is the problem's, per contact.
extern const LawRegistration signorini_coulomb_3d_law = {
    .name = SignoriniCoulomb3D::law_name,
    .fields = {},
    .create = shared_stateless_law<SignoriniCoulomb3D>,
    .record = record_stateless_law<SignoriniCoulomb3D>,
};

}  // namespace delassus
