#pragma once
// The Fischer–Burmeister function of the second-order cone complementarity that Signorini–
// Coulomb becomes with De Saxcé's change of variable, and an element of its generalized
// Jacobian; shared by the 2D and 3D Signorini–Coulomb laws (Dim = 2 or 3).
//
// With û = u + μ‖u_t‖ e_n the law is K_μ ∋ r ⊥ û ∈ K_μ* (laws/coulomb_cone.hpp). The scalings
//   x = (μ r_n, r_t),   z = (û_n, μ u_t)
// map K_μ and its dual K_μ* = {μ‖y_t‖ ≤ y_n} onto the self-dual Lorentz cone L = {‖v_t‖ ≤ v_n},
// and xᵀz = μ rᵀû, so for μ > 0 the law is L ∋ x ⊥ z ∈ L, i.e. (Fukushima, Luo & Tseng, SIAM J.
// Optim. 12, 2002)
//   φ(x, z) = x + z − (x² + z²)^½ = 0,
// squares and roots in the Jordan algebra of L: v∘w = (vᵀw, v_n w_t + w_n v_t), and for
// w ∈ L with spectral values λ₁,₂ = w_n ∓ ‖w_t‖ and vectors c₁,₂ = ½(1, ∓ŵ), ŵ = w_t/‖w_t‖,
//   w^½ = √λ₁ c₁ + √λ₂ c₂.
// The same change of variable as Siconos numerics' fc3d_FischerBurmeister and so-bogus
// (Daviet, Bertails-Descoubes & Boissieux 2011, appendix A). μ = 0 (K_0 is a half-line, the
// scaling degenerates): φ_n = r_n + u_n − √(r_n² + u_n²), φ_t = r_t.
//
// Generalized Jacobian, with s = (x² + z²)^½ and L_v the arrow matrix [[v_n, v_tᵀ], [v_t, v_n I]]:
//   - λ₁(x² + z²) > 0 (s interior): φ is smooth, ∂φ/∂x = I − L_s⁻¹ L_x, ∂φ/∂z = I − L_s⁻¹ L_z
//     (from s∘s = x∘x + z∘z: L_s ds = L_x dx + L_z dz);
//   - x² + z² on the boundary of L, not 0: then x = 2x_n c₂ and z = 2z_n c₂ (Chen & Tseng, Math.
//     Program. 104, 2005, Lemma 4.2), φ has a kink along c₁, and the limit of the Jacobians
//     along (x + t x_n c₁, z + t z_n c₁), t → 0⁺, is the B-subdifferential element
//       ∂φ/∂x = (1 − x_n/ν) I,  ∂φ/∂z = (1 − z_n/ν) I,  ν = √(x_n² + z_n²)
//     (in the basis c₁, c₂, (0, v_t ⊥ ŵ) both L_s and L_x are diagonal along that path, with
//     ratios x_n/ν on all three);
//   - x = z = 0: the limit along x = z = t e, (1 − 1/√2) I for both.
// "On the boundary" is decided with a relative threshold on √λ₁ (kDegenerate below): λ₁ =
// w_n − ‖w_t‖ is formed from O(‖w‖) terms, so its absolute error is ~ε‖w‖ and the relative
// error of √λ₁ is ~ε/(4 (√λ₁/√λ₂)²); at √λ₁/√λ₂ = 1e-6 that is ~3e-5 in L_s⁻¹. Nearer than
// that the boundary element is used (an element of ∂φ at a point within that relative distance).
// Chain rule to (r, u): ∂x/∂r = diag(μ, 1, …); ∂z/∂u = [[1, μ êᵀ], [0, μ I]], ê = u_t/‖u_t‖
// (ê = 0 at u_t = 0, a subgradient of ‖·‖ at 0).

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace delassus::fischer_burmeister {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Matrix = Eigen::Matrix<double, Dim, Dim>;

// √λ₁ ≤ kDegenerate · √λ₂ counts as the boundary of L.
constexpr double kDegenerate = 1e-6;

// L_v = [[v_n, v_tᵀ], [v_t, v_n I]].
template <int Dim>
Matrix<Dim> arrow(const Vector<Dim>& v) {
  Matrix<Dim> a = v(0) * Matrix<Dim>::Identity();
  a.template block<1, Dim - 1>(0, 1) = v.template tail<Dim - 1>().transpose();
  a.template block<Dim - 1, 1>(1, 0) = v.template tail<Dim - 1>();
  return a;
}

// φ(x, z) on the Lorentz cone, and (optionally) ∂φ/∂x, ∂φ/∂z as described above.
template <int Dim>
Vector<Dim> lorentz(const Vector<Dim>& x, const Vector<Dim>& z, Matrix<Dim>* dx, Matrix<Dim>* dz) {
  Vector<Dim> w;  // x∘x + z∘z
  w(0) = x.squaredNorm() + z.squaredNorm();
  w.template tail<Dim - 1>() =
      2.0 * (x(0) * x.template tail<Dim - 1>() + z(0) * z.template tail<Dim - 1>());
  const double bar = w.template tail<Dim - 1>().norm();
  Vector<Dim> direction = Vector<Dim>::Zero();  // (0, ŵ); any unit ŵ when w_t = 0
  if (bar > 0.0)
    direction.template tail<Dim - 1>() = w.template tail<Dim - 1>() / bar;
  else
    direction(1) = 1.0;
  const double root1 = std::sqrt(std::max(0.0, w(0) - bar));  // √λ₁
  const double root2 = std::sqrt(w(0) + bar);                 // √λ₂
  Vector<Dim> s;                                              // √λ₁ c₁ + √λ₂ c₂
  s(0) = 0.5 * (root1 + root2);
  s.template tail<Dim - 1>() = 0.5 * (root2 - root1) * direction.template tail<Dim - 1>();
  const Vector<Dim> phi = x + z - s;
  if (dx == nullptr) return phi;
  if (root2 == 0.0) {  // x = z = 0
    const double slope = 1.0 - 1.0 / std::sqrt(2.0);
    *dx = slope * Matrix<Dim>::Identity();
    *dz = slope * Matrix<Dim>::Identity();
  } else if (root1 <= kDegenerate * root2) {  // boundary of L
    const double nu = std::hypot(x(0), z(0));
    *dx = (1.0 - x(0) / nu) * Matrix<Dim>::Identity();
    *dz = (1.0 - z(0) / nu) * Matrix<Dim>::Identity();
  } else {
    // L_s⁻¹ in closed form (det L_s-part = s_n² − ‖s_t‖² = √λ₁ √λ₂), as in Daviet et al.
    const double det = root1 * root2;
    const auto st = s.template tail<Dim - 1>();
    Matrix<Dim> inverse;
    inverse(0, 0) = s(0);
    inverse.template block<1, Dim - 1>(0, 1) = -st.transpose();
    inverse.template block<Dim - 1, 1>(1, 0) = -st;
    inverse.template block<Dim - 1, Dim - 1>(1, 1) =
        (det * Eigen::Matrix<double, Dim - 1, Dim - 1>::Identity() + st * st.transpose()) / s(0);
    inverse /= det;
    *dx = Matrix<Dim>::Identity() - inverse * arrow<Dim>(x);
    *dz = Matrix<Dim>::Identity() - inverse * arrow<Dim>(z);
  }
  return phi;
}

// φ(r, u) for Signorini–Coulomb with friction μ, and A = ∂φ/∂r, B = ∂φ/∂u (when asked).
template <int Dim>
Vector<Dim> residual(const Vector<Dim>& r, const Vector<Dim>& u, double mu, Matrix<Dim>* a,
                     Matrix<Dim>* b) {
  if (mu == 0.0) {
    const double nu = std::hypot(r(0), u(0));
    Vector<Dim> phi = r;
    phi(0) = r(0) + u(0) - nu;
    if (a != nullptr) {
      a->setIdentity();
      b->setZero();
      (*a)(0, 0) = nu > 0.0 ? 1.0 - r(0) / nu : 1.0 - 1.0 / std::sqrt(2.0);
      (*b)(0, 0) = nu > 0.0 ? 1.0 - u(0) / nu : 1.0 - 1.0 / std::sqrt(2.0);
    }
    return phi;
  }
  const auto ut = u.template tail<Dim - 1>();
  const double slip = ut.norm();
  Vector<Dim> x = r, z;
  x(0) *= mu;
  z(0) = u(0) + mu * slip;
  z.template tail<Dim - 1>() = mu * ut;
  if (a == nullptr) return lorentz<Dim>(x, z, nullptr, nullptr);
  Matrix<Dim> dx, dz;
  const Vector<Dim> phi = lorentz<Dim>(x, z, &dx, &dz);
  *a = dx;
  a->col(0) *= mu;
  Matrix<Dim> z_of_u = mu * Matrix<Dim>::Identity();
  z_of_u(0, 0) = 1.0;
  if (slip > 0.0) z_of_u.template block<1, Dim - 1>(0, 1) = (mu / slip) * ut.transpose();
  *b = dz * z_of_u;
  return phi;
}

// The same on a law's raw arrays (InteractionLaw::fischer_burmeister): φ into `phi`, A and B
// row-major into `jacobian_impulse` and `jacobian_velocity`; every Signorini–Coulomb law on the
// cone of R^Dim evaluates it this way.
template <int Dim>
void evaluate(const double* impulse, const double* velocity, double mu, double* phi,
              double* jacobian_impulse, double* jacobian_velocity) {
  using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>>;
  Matrix<Dim> a, b;
  Eigen::Map<Vector<Dim>> phi_map(phi);
  phi_map = residual<Dim>(Eigen::Map<const Vector<Dim>>(impulse),
                          Eigen::Map<const Vector<Dim>>(velocity), mu, &a, &b);
  RowMajorMap a_map(jacobian_impulse), b_map(jacobian_velocity);
  a_map = a;
  b_map = b;
}

}  // namespace delassus::fischer_burmeister
