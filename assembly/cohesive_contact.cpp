#include "assembly/cohesive_contact.hpp"

namespace delassus {

CohesiveContact::CohesiveContact(const CohesiveContactParameters& parameters)
    : parameters_(parameters) {}

void CohesiveContact::validate() const {
  parameters_.validate();
}

std::optional<LawChoice> CohesiveContact::choose(const ContactStep& contact,
                                                 std::span<const double>) const {
  if (!within_attraction(parameters_, contact.gap)) return std::nullopt;
  const auto law = contact.shared_law(
      [&] { return std::make_shared<const CohesiveContactLaw2D>(parameters_, contact.time_step); });
  return LawChoice{law, parameters_.friction, false};
}

std::shared_ptr<const PairBehaviour> cohesive_contact(
    const std::optional<CohesiveContactParameters>& parameters) {
  if (!parameters) return nullptr;
  return std::make_shared<const CohesiveContact>(*parameters);
}

}  // namespace delassus
