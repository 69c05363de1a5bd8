#include "laws/cohesive_contact_law.hpp"

#include "laws/coulomb_cone.hpp"
#include "laws/law_registry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace delassus {

namespace {

using Vector = Eigen::Vector2d;
using RowMajorMatrix = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

void require(bool ok, const char* name, double value, const char* allowed) {
  if (!ok)
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(value) +
                                " is not allowed; must be " + allowed);
}

}  // namespace

void CohesiveContactParameters::validate() const {
  require(std::isfinite(force) && force >= 0.0, "force", force, "finite and >= 0 (N)");
  require(std::isfinite(distance) && distance >= 0.0, "distance", distance, "finite and >= 0 (m)");
  require(std::isfinite(friction) && friction >= 0.0, "friction", friction, "finite and >= 0");
}

bool within_attraction(const CohesiveContactParameters& parameters, double gap) {
  return gap <= parameters.distance;
}

double cohesion_number(double force, double pressure, double diameter, double depth) {
  return force / (pressure * diameter * depth);
}

CohesiveContactLaw2D::CohesiveContactLaw2D(const CohesiveContactParameters& parameters,
                                           double time_step)
    : InteractionLaw(2), parameters_(parameters) {
  parameters_.validate();
  require(std::isfinite(time_step) && time_step > 0.0, "time_step", time_step,
          "finite and > 0 (s)");
  time_step_ = time_step;
  shift_ = parameters_.force * time_step;
}

void CohesiveContactLaw2D::check_friction_coefficient(double mu) const {
  check_friction_coefficient_equals(mu, parameters_.friction);
}

Eigen::Vector2d CohesiveContactLaw2D::shifted(const double* impulse) const {
  return Vector(impulse[0] + shift_, impulse[1]);
}

// u = W r + q = W s + (q − γ h W e_n): Signorini–Coulomb in s, then r = s − γ h e_n.
LocalSolveResult CohesiveContactLaw2D::do_solve_local(const double* delassus_block,
                                                      const double* free_velocity, double mu,
                                                      double* impulse) const {
  const Eigen::Map<const RowMajorMatrix> w(delassus_block);
  const Vector q = Eigen::Map<const Vector>(free_velocity) - shift_ * w.col(0);
  Vector s = shifted(impulse);
  const LocalSolveResult result = signorini_.solve_local(delassus_block, q.data(), mu, s.data());
  impulse[0] = s(0) - shift_;
  impulse[1] = s(1);
  return result;
}

void CohesiveContactLaw2D::do_natural_map_residual(const double* impulse, const double* velocity,
                                                   double mu, double* residual) const {
  Eigen::Map<Vector> out(residual);
  out = coulomb_cone::natural_map<2>(shifted(impulse), Eigen::Map<const Vector>(velocity), mu);
}

// ds = dr: the Jacobians are Signorini–Coulomb's at (s, u).
void CohesiveContactLaw2D::do_alart_curnier(const double* impulse, const double* velocity,
                                            double mu, const double* rho, double* residual,
                                            double* jacobian_impulse,
                                            double* jacobian_velocity) const {
  const Vector s = shifted(impulse);
  signorini_.alart_curnier(s.data(), velocity, mu, rho, residual, jacobian_impulse,
                           jacobian_velocity);
}

void CohesiveContactLaw2D::do_fischer_burmeister(const double* impulse, const double* velocity,
                                                 double mu, double* residual,
                                                 double* jacobian_impulse,
                                                 double* jacobian_velocity) const {
  const Vector s = shifted(impulse);
  signorini_.fischer_burmeister(s.data(), velocity, mu, residual, jacobian_impulse,
                                jacobian_velocity);
}

// Signorini–Coulomb's LCP in s = P z, and r = s − γ h e_n.
std::optional<LcpForm> CohesiveContactLaw2D::do_lcp_form(double mu) const {
  std::optional<LcpForm> form = signorini_.lcp_form(mu);
  if (form) form->impulse_offset = Eigen::Vector2d(-shift_, 0.0);
  return form;
}

// Registration (laws/law_registry.hpp): the parameters, then the step.
namespace {

constexpr std::string_view cohesive_contact_fields[] = {
    "force",      // γ, N
    "distance",   // d_w, m
    "friction",   // μ
    "time_step",  // h, s
};

std::shared_ptr<const InteractionLaw> cohesive_contact_from(std::span<const double> values) {
  const CohesiveContactParameters parameters{
      .force = values[0], .distance = values[1], .friction = values[2]};
  return std::make_shared<const CohesiveContactLaw2D>(parameters, values[3]);
}

std::vector<double> cohesive_contact_record(const InteractionLaw& law) {
  const auto& cohesive = recorded_as<CohesiveContactLaw2D>(law);
  const CohesiveContactParameters& p = cohesive.parameters();
  return {p.force, p.distance, p.friction, cohesive.time_step()};
}

}  // namespace

extern const LawRegistration cohesive_contact_2d_law = {
    .name = CohesiveContactLaw2D::law_name,
    .fields = cohesive_contact_fields,
    .create = cohesive_contact_from,
    .record = cohesive_contact_record,
};

}  // namespace delassus
