#pragma once
// The cohesive contact of a pair of phases (laws/cohesive_contact_law.hpp; paper §2.2.2): the
// third body's law, Signorini on the reaction shifted by the pull-off force γ while the gap at
// the predicted configuration is ≤ d_w, Signorini–Coulomb with the pair's friction beyond. No
// internal variables: the choice depends on the gap only. The contacts of a pair share one law
// object per step.

#include "assembly/pair_behaviour.hpp"
#include "laws/cohesive_contact_law.hpp"

namespace delassus {

class CohesiveContact final : public PairBehaviour {
 public:
  explicit CohesiveContact(const CohesiveContactParameters& parameters);
  std::string_view name() const override { return "cohesive_contact"; }
  const CohesiveContactParameters& parameters() const { return parameters_; }

  void validate() const override;
  std::optional<LawChoice> choose(const ContactStep& contact,
                                  std::span<const double> state) const override;

 private:
  CohesiveContactParameters parameters_;
};

// The cohesive contact of `parameters`, or null (no cohesion) without them.
std::shared_ptr<const PairBehaviour> cohesive_contact(
    const std::optional<CohesiveContactParameters>& parameters);

}  // namespace delassus
