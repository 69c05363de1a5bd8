#pragma once
// The cohesive zone bond of a pair of phases (laws/cohesive_zone_law.hpp; paper §2.2.1): the
// pairs within the bonding distance at t = 0 are bonded (MoreauJeanStepper::create_bonds) and
// have the cohesive zone law while β > 0; a bond never forms again once broken. A contact
// without a live bond has the behaviour `unbonded` (the third body's cohesive contact, or none:
// Signorini–Coulomb with the pair's friction).
//
// Internal variables (PersistentContact::internal; `unbonded` gets those after them):
//   0  β     adhesion, in [0, 1]; 0: no bond (never bonded, or broken)
//   1  g₀    the gap at bonding, m: the normal jump is δ_n = g − g₀
//   2  δ_t   the tangential jump, m
//   3  S     the bond's area, m² (InteractionTable::bond_area)
//   4  n⁰    1 when bonded at the start, else 0 (counts in the paper's damage measures, eq. 7, 8)
//
// A step: δ_end = δ + h (θ u + (1 − θ) u⁻), the normal part from the gap at the predicted
// configuration (g* − g₀, less θ g*⁺ because the problem's u_n is the shifted ũ_n = u_n + g*⁺/h),
// the tangential part accumulated from u⁻, the relative velocity at the step's start; after the
// solve δ_t ← δ_end,t and β ← updated_adhesion.

#include "assembly/pair_behaviour.hpp"
#include "laws/cohesive_zone_law.hpp"

namespace delassus {

// The internal variables of a cohesive zone bond, by name.
struct CohesiveBond {
  double adhesion = 0.0;         // β
  double initial_gap = 0.0;      // g₀, m
  double tangential_jump = 0.0;  // δ_t, m
  double area = 0.0;             // S, m²
  bool bonded_at_start = false;  // n⁰
  bool active() const { return adhesion > 0.0; }
};

// The bond of `contact`, read from its internal variables (all zero: no bond). Meaningful for
// contacts of a pair whose behaviour is a CohesiveZoneBond.
CohesiveBond bond_of(const PersistentContact& contact);

class CohesiveZoneBond final : public PairBehaviour {
 public:
  explicit CohesiveZoneBond(const CohesiveZoneParameters& parameters,
                            std::shared_ptr<const PairBehaviour> unbonded = nullptr);
  std::string_view name() const override { return "cohesive_zone_bond"; }
  const CohesiveZoneParameters& parameters() const { return parameters_; }

  int internal_variables() const override;
  void validate() const override;
  std::optional<LawChoice> choose(const ContactStep& contact,
                                  std::span<const double> state) const override;
  void update(const ContactStep& contact, const InteractionLaw& law,
              const Eigen::Vector2d& velocity, std::span<double> state) const override;
  bool bonded(std::span<const double> state) const override;
  bool forms_bonds() const override { return true; }
  // β = 1, g₀ = gap, δ_t = 0, S = area, n⁰ = 1.
  void bond(double gap, double area, std::span<double> state) const override;
  bool admissible(std::span<const double> state) const override;

 private:
  CohesiveZoneParameters parameters_;
  std::shared_ptr<const PairBehaviour> unbonded_;
};

// A pair whose bonds follow `parameters` and whose other contacts `unbonded` (may be null).
std::shared_ptr<const PairBehaviour> cohesive_zone_bond(
    const CohesiveZoneParameters& parameters,
    std::shared_ptr<const PairBehaviour> unbonded = nullptr);

}  // namespace delassus
