#pragma once
// The Coulomb cone K_μ = {x : ‖x_t‖ ≤ μ x_n} (normal component first) in 2D and 3D, and the
// operations on it that the Signorini–Coulomb laws share:
//   - the exact Euclidean projection P_K (the spectral closed form for second-order cones,
//     Fukushima, Luo & Tseng, SIAM J. Optim. 12, 2002, with the cone scaled by μ);
//   - the De Saxcé shift û = u + μ‖u_t‖ e_n and the natural-map residual
//     F = r − P_K(r − û) of DESIGN.md's common error (Siconos numerics' fc3d_compute_error term);
//   - the relative error a one-contact answer is judged by;
//   - points of K_μ on a line or a hyperplane: the sticking impulses of a singular block, whose
//     solution set of W r = −q is an affine set, not a point.
// μ = 0 is allowed: K_0 is the half-line {x_t = 0, x_n ≥ 0}.
// Header-only and fixed-size (Dim = 2 or 3) because these run in NSGS's inner loop: no heap.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>

namespace delassus::coulomb_cone {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Matrix = Eigen::Matrix<double, Dim, Dim>;

// ‖x_t‖; hypot in 3D so that tiny or huge components neither underflow nor overflow.
template <int Dim>
double tangential_norm(const Vector<Dim>& x) {
  static_assert(Dim == 2 || Dim == 3, "contacts are 2D or 3D");
  if constexpr (Dim == 2)
    return std::abs(x(1));
  else
    return std::hypot(x(1), x(2));
}

// x ∈ K_μ, exactly (no tolerance).
template <int Dim>
bool contains(const Vector<Dim>& x, double mu) {
  return x(0) >= 0.0 && tangential_norm<Dim>(x) <= mu * x(0);
}

// P_K(x). The polar-cone test comes first: with μ = 0 the test ‖x_t‖ ≤ μ x_n also holds for
// x = (x_n < 0, 0), which is not in K_0.
template <int Dim>
Vector<Dim> project(const Vector<Dim>& x, double mu) {
  const double normal = x(0);
  const double tangential = tangential_norm<Dim>(x);
  if (mu * tangential <= -normal) return Vector<Dim>::Zero();  // x ∈ polar cone −K*
  if (tangential <= mu * normal) return x;                     // x ∈ K
  // Onto the boundary ray through x_t/‖x_t‖. Here ‖x_t‖ > 0: ‖x_t‖ = 0 would have met one of the
  // two tests above. Dividing x_t by ‖x_t‖ first keeps every factor bounded.
  const double radial = (normal + mu * tangential) / (1.0 + mu * mu);
  Vector<Dim> p;
  p(0) = radial;
  p.template tail<Dim - 1>() = (mu * radial) * (x.template tail<Dim - 1>() / tangential);
  return p;
}

// û = u + μ‖u_t‖ e_n (De Saxcé 1992): maps the Coulomb law onto the cone complementarity
// K ∋ r ⊥ û ∈ K*.
template <int Dim>
Vector<Dim> de_saxce_shift(const Vector<Dim>& u, double mu) {
  Vector<Dim> shifted = u;
  shifted(0) += mu * tangential_norm<Dim>(u);
  return shifted;
}

// F = r − P_K(r − û), ρ = 1. Zero exactly at a solution: in separation (r = 0, u_n ≥ 0) and in
// stick (r ∈ K, u = 0) no rounding enters at all; in slide it is of the order of rounding.
template <int Dim>
Vector<Dim> natural_map(const Vector<Dim>& r, const Vector<Dim>& u, double mu) {
  return r - project<Dim>(r - de_saxce_shift<Dim>(u, mu), mu);
}

// The error a one-contact answer r of u = W r + q is judged by: ‖F‖∞ over the scale of the
// problem max(‖q‖∞, ‖r‖∞, ‖u‖∞, ‖|W||r|‖∞). The first three are the common error's normaliser;
// the last is the size of the rounding error of W r itself, which no answer can beat, so that
// blocks with large entries (other units) are not held to an unreachable standard.
template <int Dim>
double relative_error(const Matrix<Dim>& delassus, const Vector<Dim>& free_velocity,
                      const Vector<Dim>& impulse, double mu) {
  const Vector<Dim> velocity = delassus * impulse + free_velocity;
  const double residual =
      natural_map<Dim>(impulse, velocity, mu).template lpNorm<Eigen::Infinity>();
  const double scale = std::max(
      {free_velocity.template lpNorm<Eigen::Infinity>(), impulse.template lpNorm<Eigen::Infinity>(),
       velocity.template lpNorm<Eigen::Infinity>(),
       (delassus.cwiseAbs() * impulse.cwiseAbs()).template lpNorm<Eigen::Infinity>()});
  return scale > 0.0 ? residual / scale : residual;
}

// The point of the line {p + t d} in K_μ nearest to p, if the line meets K_μ. On the line,
// μ x_n ≥ ‖x_t‖ ⇔ x_n ≥ 0 and Q(t) = μ² x_n(t)² − ‖x_t(t)‖² ≥ 0, a quadratic in t; when p ∉ K
// the nearest point is an end of the (convex) interval, i.e. a root of Q with x_n ≥ 0.
template <int Dim>
std::optional<Vector<Dim>> nearest_point_on_line(const Vector<Dim>& p, const Vector<Dim>& d,
                                                 double mu) {
  if (contains<Dim>(p, mu)) return p;
  const auto pt = p.template tail<Dim - 1>();
  const auto dt = d.template tail<Dim - 1>();
  const double mu2 = mu * mu;
  const double a = mu2 * d(0) * d(0) - dt.squaredNorm();  // Q(t) = a t² + 2 b t + c
  const double b = mu2 * p(0) * d(0) - pt.dot(dt);
  const double c = mu2 * p(0) * p(0) - pt.squaredNorm();
  double roots[2];
  int count = 0;
  double discriminant = b * b - a * c;
  // A tangent line (e.g. any line with μ = 0) has discriminant 0 up to this relative rounding.
  constexpr double kTangentRounding = 1e-12;
  if (discriminant < 0.0 && discriminant >= -kTangentRounding * (b * b + std::abs(a * c)))
    discriminant = 0;
  if (discriminant >= 0.0) {
    // Stable roots: k = −(b + sign(b)√Δ), t₁ = k/a, t₂ = c/k (no cancellation).
    const double k = -(b + std::copysign(std::sqrt(discriminant), b));
    if (a != 0.0) roots[count++] = k / a;
    if (k != 0.0) roots[count++] = c / k;
  }
  std::optional<Vector<Dim>> nearest;
  double nearest_distance = 0.0;
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(roots[i])) continue;
    const Vector<Dim> x = p + roots[i] * d;
    if (x(0) < 0.0) continue;  // a root on the boundary of −K
    if (!nearest || std::abs(roots[i]) < nearest_distance) {
      nearest = project<Dim>(x, mu);  // removes the rounding that left x just outside K
      nearest_distance = std::abs(roots[i]);
    }
  }
  return nearest;
}

// A point of the hyperplane {x : vᵀx = β} in K_μ, if it meets K_μ. With v' = sign(β) v and
// p = P_K(v'), Moreau's decomposition gives v'ᵀp = ‖p‖², so x = (|β|/‖p‖²) p ∈ K has vᵀx = β;
// p = 0 means v' is in the polar cone, where v'ᵀx ≤ 0 < |β| for every x ∈ K.
template <int Dim>
std::optional<Vector<Dim>> point_on_hyperplane(const Vector<Dim>& v, double beta, double mu) {
  if (beta == 0.0) return Vector<Dim>::Zero();
  const Vector<Dim> p = project<Dim>(beta > 0.0 ? Vector<Dim>(v) : Vector<Dim>(-v), mu);
  const double squared = p.squaredNorm();
  if (!(squared > 0.0)) return std::nullopt;
  const Vector<Dim> x = (std::abs(beta) / squared) * p;
  if (!x.allFinite()) return std::nullopt;
  return x;
}

}  // namespace delassus::coulomb_cone
