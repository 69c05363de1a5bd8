#include "laws/cohesive_zone_law.hpp"

#include "laws/coulomb_cone.hpp"
#include "laws/law_registry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace delassus {

namespace {

using Vector = Eigen::Vector2d;
using Matrix = Eigen::Matrix2d;
using RowMajorMatrix = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;
using BlockMap = Eigen::Map<const RowMajorMatrix>;
using RowMajorMap = Eigen::Map<RowMajorMatrix>;

// A local answer is accepted when its natural-map residual is below this × (1 + μ) relative to
// the scale of the problem (see relative_error below). Looser than Signorini–Coulomb's 1e-12:
// the transformed block (I + W K)⁻¹ W adds the rounding of a 2 × 2 inverse, of order
// cond(I + W K) ε.
constexpr double kTolerance = 1e-11;

// A branch's δ_end,n may have the wrong sign by this much relative to the terms it sums (the
// rounding of δ_pred,n + θh u_n) and still count as the sign its branch assumed.
constexpr double kOpeningRounding = 1e-12;

void require(bool ok, const char* name, double value, const char* allowed) {
  if (!ok)
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(value) +
                                " is not allowed; must be " + allowed);
}

bool finite(double x) {
  return std::isfinite(x);
}

}  // namespace

void CohesiveZoneParameters::validate() const {
  require(finite(normal_stiffness) && normal_stiffness > 0.0, "normal_stiffness", normal_stiffness,
          "finite and > 0 (Pa/m)");
  require(finite(tangential_stiffness) && tangential_stiffness >= 0.0, "tangential_stiffness",
          tangential_stiffness, "finite and >= 0 (Pa/m)");
  require(finite(decohesion_energy) && decohesion_energy > 0.0, "decohesion_energy",
          decohesion_energy, "finite and > 0 (J/m^2)");
  require(finite(viscosity) && viscosity >= 0.0, "viscosity", viscosity,
          "finite and >= 0 (J s/m^2; 0 = rate independent)");
  require(finite(friction) && friction >= 0.0, "friction", friction, "finite and >= 0");
  require(finite(breaking_adhesion) && breaking_adhesion >= 0.0 && breaking_adhesion < 1.0,
          "breaking_adhesion", breaking_adhesion, "in [0, 1)");
}

void CohesiveBondStep::validate() const {
  require(finite(adhesion) && adhesion >= 0.0 && adhesion <= 1.0, "adhesion", adhesion,
          "in [0, 1]");
  require(finite(area) && area > 0.0, "area", area, "finite and > 0 (m^2)");
  require(finite(predicted_jump(0)), "predicted_jump_normal", predicted_jump(0), "finite");
  require(finite(predicted_jump(1)), "predicted_jump_tangential", predicted_jump(1), "finite");
  require(finite(jump_rate) && jump_rate >= 0.0, "jump_rate", jump_rate, "finite and >= 0 (s)");
  require(finite(time_step) && time_step > 0.0, "time_step", time_step, "finite and > 0 (s)");
}

Eigen::Vector2d cohesive_traction(const CohesiveZoneParameters& parameters, double adhesion,
                                  const Eigen::Vector2d& jump) {
  const double squared = adhesion * adhesion;
  return -squared * Vector(parameters.normal_stiffness * std::max(jump(0), 0.0),
                           parameters.tangential_stiffness * jump(1));
}

double cohesive_elastic_energy(const CohesiveZoneParameters& parameters, double adhesion,
                               const Eigen::Vector2d& jump) {
  const double opening = std::max(jump(0), 0.0);
  return 0.5 * adhesion * adhesion *
         (parameters.normal_stiffness * opening * opening +
          parameters.tangential_stiffness * jump(1) * jump(1));
}

double peak_normal_traction(const CohesiveZoneParameters& parameters) {
  return std::sqrt(parameters.decohesion_energy * parameters.normal_stiffness);
}

double critical_normal_opening(const CohesiveZoneParameters& parameters) {
  return std::sqrt(parameters.decohesion_energy / parameters.normal_stiffness);
}

double updated_adhesion(const CohesiveZoneParameters& parameters, double adhesion_old,
                        const Eigen::Vector2d& jump_end, double time_step) {
  require(finite(adhesion_old) && adhesion_old >= 0.0 && adhesion_old <= 1.0, "adhesion_old",
          adhesion_old, "in [0, 1]");
  require(finite(time_step) && time_step > 0.0, "time_step", time_step, "finite and > 0 (s)");
  require(jump_end.allFinite(), "jump_end normal", jump_end(0), "finite (both components)");
  const double opening = std::max(jump_end(0), 0.0);
  // Y: twice the undamaged elastic energy per area, the thermodynamic force driving β.
  const double driving = parameters.normal_stiffness * opening * opening +
                         parameters.tangential_stiffness * jump_end(1) * jump_end(1);
  double adhesion = adhesion_old;
  const double w = parameters.decohesion_energy;
  if (parameters.viscosity == 0.0) {
    // β Y ≤ w (the damage criterion) with β as large as allowed.
    if (driving > 0.0) adhesion = std::min(adhesion_old, w / driving);
  } else {
    // Backward Euler on eq. (4) where damage evolves: b (β − β_old) = h (w − β Y).
    const double b = parameters.viscosity;
    const double candidate = (b * adhesion_old + time_step * w) / (b + time_step * driving);
    adhesion = std::min(adhesion_old, candidate);
  }
  adhesion = std::clamp(adhesion, 0.0, 1.0);
  if (adhesion < parameters.breaking_adhesion) adhesion = 0.0;
  return adhesion;
}

CohesiveZoneLaw2D::CohesiveZoneLaw2D(const CohesiveZoneParameters& parameters,
                                     const CohesiveBondStep& step)
    : InteractionLaw(2), parameters_(parameters), step_(step) {
  parameters_.validate();
  step_.validate();
  spring_scale_ = step_.time_step * step_.area * step_.adhesion * step_.adhesion;
}

void CohesiveZoneLaw2D::check_friction_coefficient(double mu) const {
  check_friction_coefficient_equals(mu, parameters_.friction);
}

Eigen::Vector2d CohesiveZoneLaw2D::jump_at_end(const Eigen::Vector2d& velocity) const {
  return step_.predicted_jump + step_.jump_rate * velocity;
}

bool CohesiveZoneLaw2D::normal_active(const Eigen::Vector2d& velocity) const {
  return jump_at_end(velocity)(0) > 0.0;
}

CohesiveZoneLaw2D::Branch CohesiveZoneLaw2D::branch(bool normal_active) const {
  const double cn = normal_active ? parameters_.normal_stiffness : 0.0;
  const double ct = parameters_.tangential_stiffness;
  Branch b;
  b.constant = spring_scale_ * Vector(cn * step_.predicted_jump(0), ct * step_.predicted_jump(1));
  b.stiffness = (spring_scale_ * step_.jump_rate) * Vector(cn, ct);
  return b;
}

Eigen::Vector2d CohesiveZoneLaw2D::cohesive_impulse(const Eigen::Vector2d& velocity) const {
  const Branch b = branch(normal_active(velocity));
  return -b.constant - b.stiffness.cwiseProduct(velocity);
}

Eigen::Vector2d CohesiveZoneLaw2D::signorini_impulse(const Eigen::Vector2d& impulse,
                                                     const Eigen::Vector2d& velocity) const {
  return impulse - cohesive_impulse(velocity);
}

// Enumerates the two branches of the normal spring; on each the problem is Signorini–Coulomb in
// (s, u) with the block W' and free velocity q' of the header, solved by its closed form. An
// answer is accepted when its δ_end,n has the sign its branch assumed and the natural-map
// residual of the ORIGINAL problem (u = W r + q, the spring evaluated on the branch of that u) is
// within tolerance.
LocalSolveResult CohesiveZoneLaw2D::do_solve_local(const double* delassus_block,
                                                   const double* free_velocity, double mu,
                                                   double* impulse) const {
  const Matrix w = BlockMap(delassus_block);
  const Vector q = Eigen::Map<const Vector>(free_velocity);
  Eigen::Map<Vector> r(impulse);
  if (!w.allFinite() || !q.allFinite() || !(mu >= 0.0) || !std::isfinite(mu)) {
    r.setZero();
    return {false, ContactStatus::separated, 0};
  }
  if (spring_scale_ == 0.0)  // β = 0: plain Signorini–Coulomb
    return signorini_.solve_local(delassus_block, free_velocity, mu, impulse);

  const double tolerance = kTolerance * (1.0 + mu);
  Vector best_impulse = Vector::Zero();
  double best_error = std::numeric_limits<double>::infinity();
  LocalSolveResult best_result{false, ContactStatus::separated, 0};
  // The branch of the free velocity first (r = 0): it is the answer in most calls.
  const bool first = normal_active(q);
  for (const bool active : {first, !first}) {
    const Branch b = branch(active);
    const Matrix coupling = Matrix::Identity() + w * b.stiffness.asDiagonal();
    const Matrix inverse = coupling.inverse();  // 2 × 2: closed form, invertible (header)
    const RowMajorMatrix transformed = inverse * w;
    const Vector shifted = inverse * (q - w * b.constant);
    Vector s = Vector::Zero();
    const LocalSolveResult local =
        signorini_.solve_local(transformed.data(), shifted.data(), mu, s.data());
    const Vector u_branch = transformed * s + shifted;
    const Vector candidate = s - b.constant - b.stiffness.cwiseProduct(u_branch);
    if (!candidate.allFinite()) continue;
    // Judge on the original problem. The branch must agree with the sign of δ_end,n it assumed
    // (up to rounding): the residual alone cannot tell, since a spring impulse far smaller than
    // the velocities (SI units: N·s against m/s) leaves a relative residual at rounding level.
    const Vector u = w * candidate + q;
    const double opening = jump_at_end(u)(0);
    const double opening_rounding =
        kOpeningRounding * (std::abs(step_.predicted_jump(0)) + step_.jump_rate * std::abs(u(0)));
    if (active ? opening < -opening_rounding : opening > opening_rounding) continue;
    const Branch actual = branch(normal_active(u));
    const Vector spring = actual.constant.cwiseAbs() + actual.stiffness.cwiseProduct(u.cwiseAbs());
    const Vector s_actual = signorini_impulse(candidate, u);
    const double residual = coulomb_cone::natural_map<2>(s_actual, u, mu).lpNorm<Eigen::Infinity>();
    const double scale = std::max({q.lpNorm<Eigen::Infinity>(), candidate.lpNorm<Eigen::Infinity>(),
                                   u.lpNorm<Eigen::Infinity>(),
                                   (w.cwiseAbs() * candidate.cwiseAbs()).lpNorm<Eigen::Infinity>(),
                                   spring.lpNorm<Eigen::Infinity>()});
    const double error = scale > 0.0 ? residual / scale : residual;
    if (error < best_error) {
      best_error = error;
      best_impulse = candidate;
      best_result = local;
    }
    if (error <= tolerance) break;
  }
  r = best_impulse;
  best_result.converged = best_error <= tolerance;
  best_result.iterations = 0;
  return best_result;
}

// The header's "LCP form": unknowns ordered (s_n, [σ, λ], [π], [η⁺, η⁻]).
std::optional<LcpForm> CohesiveZoneLaw2D::do_lcp_form(double mu) const {
  const double rate = step_.jump_rate;
  const double normal_spring = spring_scale_ * parameters_.normal_stiffness;          // k_n
  const double tangential_spring = spring_scale_ * parameters_.tangential_stiffness;  // k_t
  const bool moving_springs = rate > 0.0 && spring_scale_ > 0.0;
  const bool friction = mu > 0.0;
  const int signorini_unknowns = friction ? 3 : 1;
  const int normal = signorini_unknowns;                          // π
  const bool has_normal = moving_springs && normal_spring > 0.0;  // always, C_n > 0
  const bool has_tangential = moving_springs && tangential_spring > 0.0;
  const int tangential = normal + (has_normal ? 1 : 0);  // η⁺, then η⁻
  const int unknowns = tangential + (has_tangential ? 2 : 0);

  LcpForm form;
  form.impulse_from_unknowns = Eigen::MatrixXd::Zero(2, unknowns);
  form.slack_from_velocity = Eigen::MatrixXd::Zero(unknowns, 2);
  form.slack_from_unknowns = Eigen::MatrixXd::Zero(unknowns, unknowns);
  form.slack_offset = Eigen::VectorXd::Zero(unknowns);
  // Signorini–Coulomb on s: laws/signorini_coulomb_2d.cpp for μ > 0, s_n ⊥ u_n with s_t = 0
  // for μ = 0 (one unknown, free of that form's μ = 0 degeneracy).
  form.impulse_from_unknowns(0, 0) = 1.0;
  form.slack_from_velocity(0, 0) = 1.0;
  if (friction) {
    form.impulse_from_unknowns(1, 0) = -mu;
    form.impulse_from_unknowns(1, 1) = 1.0;
    form.slack_from_velocity(1, 1) = 1.0;
    form.slack_from_unknowns(1, 2) = 1.0;
    form.slack_from_unknowns(2, 0) = 2.0 * mu;
    form.slack_from_unknowns(2, 1) = -1.0;
  }
  if (has_normal) {  // π = k_n ⟨δ_end,n⟩₊
    form.impulse_from_unknowns(0, normal) = -1.0;
    form.slack_from_velocity(normal, 0) = -1.0;
    form.slack_from_unknowns(normal, normal) = 1.0 / (normal_spring * rate);
    form.slack_offset(normal) = -step_.predicted_jump(0) / rate;
  }
  if (has_tangential) {  // η⁺ = ⟨k_t δ_end,t⟩₊, η⁻ = ⟨−k_t δ_end,t⟩₊
    const double compliance = 1.0 / (tangential_spring * rate);
    for (int k = 0; k < 2; ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      form.impulse_from_unknowns(1, tangential + k) = -sign;
      form.slack_from_velocity(tangential + k, 1) = -sign;
      form.slack_from_unknowns(tangential + k, tangential + k) = compliance;
      form.slack_offset(tangential + k) = -sign * step_.predicted_jump(1) / rate;
    }
  }
  if (!moving_springs && spring_scale_ > 0.0)  // jump_rate = 0: R_coh is a constant
    form.impulse_offset = -branch(step_.predicted_jump(0) > 0.0).constant;
  // k θh so small that 1/(k θh) or δ/θh overflow: no finite form (refused, never rounded).
  if (!form.slack_from_unknowns.allFinite() || !form.slack_offset.allFinite()) return std::nullopt;
  return form;
}

void CohesiveZoneLaw2D::do_natural_map_residual(const double* impulse, const double* velocity,
                                                double mu, double* residual) const {
  const Vector u = Eigen::Map<const Vector>(velocity);
  const Vector s = signorini_impulse(Eigen::Map<const Vector>(impulse), u);
  Eigen::Map<Vector> out(residual);
  out = coulomb_cone::natural_map<2>(s, u, mu);
}

// φ(r, u) = φ_SC(s(r, u), u) with s = r + c + K u on the branch of u, so by the chain rule
// A = A_SC and B = B_SC + A_SC K. At δ_end,n = 0 the inactive branch's K (an element of the
// B-subdifferential of ⟨·⟩₊).
void CohesiveZoneLaw2D::do_alart_curnier(const double* impulse, const double* velocity, double mu,
                                         const double* rho, double* residual,
                                         double* jacobian_impulse,
                                         double* jacobian_velocity) const {
  const Vector u = Eigen::Map<const Vector>(velocity);
  const Vector s = signorini_impulse(Eigen::Map<const Vector>(impulse), u);
  signorini_.alart_curnier(s.data(), velocity, mu, rho, residual, jacobian_impulse,
                           jacobian_velocity);
  RowMajorMap a(jacobian_impulse), b(jacobian_velocity);
  b += a * branch(normal_active(u)).stiffness.asDiagonal();
}

void CohesiveZoneLaw2D::do_fischer_burmeister(const double* impulse, const double* velocity,
                                              double mu, double* residual, double* jacobian_impulse,
                                              double* jacobian_velocity) const {
  const Vector u = Eigen::Map<const Vector>(velocity);
  const Vector s = signorini_impulse(Eigen::Map<const Vector>(impulse), u);
  signorini_.fischer_burmeister(s.data(), velocity, mu, residual, jacobian_impulse,
                                jacobian_velocity);
  RowMajorMap a(jacobian_impulse), b(jacobian_velocity);
  b += a * branch(normal_active(u)).stiffness.asDiagonal();
}

// Registration (laws/law_registry.hpp): the parameters, then the frozen step of the bond.
namespace {

constexpr std::string_view cohesive_zone_fields[] = {
    "normal_stiffness",           // C_n, Pa/m
    "tangential_stiffness",       // C_t, Pa/m
    "decohesion_energy",          // w, J/m²
    "viscosity",                  // b, J·s/m²
    "friction",                   // μ
    "breaking_adhesion",          // β below which the bond is broken
    "adhesion",                   // β at the start of the step
    "area",                       // S, m²
    "predicted_jump_normal",      // δ_predicted,n, m
    "predicted_jump_tangential",  // δ_predicted,t, m
    "jump_rate",                  // θ h, s
    "time_step",                  // h, s
};

std::shared_ptr<const InteractionLaw> cohesive_zone_from(std::span<const double> values) {
  const CohesiveZoneParameters parameters{.normal_stiffness = values[0],
                                          .tangential_stiffness = values[1],
                                          .decohesion_energy = values[2],
                                          .viscosity = values[3],
                                          .friction = values[4],
                                          .breaking_adhesion = values[5]};
  const CohesiveBondStep step{.adhesion = values[6],
                              .area = values[7],
                              .predicted_jump = Eigen::Vector2d(values[8], values[9]),
                              .jump_rate = values[10],
                              .time_step = values[11]};
  return std::make_shared<const CohesiveZoneLaw2D>(parameters, step);
}

std::vector<double> cohesive_zone_record(const InteractionLaw& law) {
  const auto& bond = recorded_as<CohesiveZoneLaw2D>(law);
  const CohesiveZoneParameters& p = bond.parameters();
  const CohesiveBondStep& s = bond.step();
  return {p.normal_stiffness,  p.tangential_stiffness, p.decohesion_energy, p.viscosity,
          p.friction,          p.breaking_adhesion,    s.adhesion,          s.area,
          s.predicted_jump(0), s.predicted_jump(1),    s.jump_rate,         s.time_step};
}

}  // namespace

extern const LawRegistration cohesive_zone_2d_law = {
    .name = CohesiveZoneLaw2D::law_name,
    .fields = cohesive_zone_fields,
    .create = cohesive_zone_from,
    .record = cohesive_zone_record,
};

}  // namespace delassus
