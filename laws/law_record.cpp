#include "laws/law_record.hpp"

#include "laws/cohesive_contact_law.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "laws/signorini_coulomb_2d.hpp"
#include "laws/signorini_coulomb_3d.hpp"

#include <array>
#include <stdexcept>

namespace delassus {

namespace {

constexpr std::array<std::string_view, 4> kNames = {"signorini_coulomb_2d", "signorini_coulomb_3d",
                                                    "cohesive_contact_2d", "cohesive_zone_2d"};
constexpr std::array<std::size_t, 4> kValueCounts = {0, 0, 4, 12};

std::size_t name_index(std::string_view name) {
  for (std::size_t k = 0; k < kNames.size(); ++k)
    if (kNames[k] == name) return k;
  std::string known;
  for (const std::string_view known_name : kNames) {
    if (!known.empty()) known += ", ";
    known.append(known_name);
  }
  throw std::invalid_argument("law '" + std::string(name) + "' is not known; known laws: " + known);
}

}  // namespace

std::span<const std::string_view> recorded_law_names() {
  return kNames;
}

std::size_t recorded_value_count(std::string_view name) {
  return kValueCounts[name_index(name)];
}

LawRecord law_record(const InteractionLaw& law) {
  LawRecord record{std::string(law.name()), {}};
  if (const auto* cohesive = dynamic_cast<const CohesiveContactLaw2D*>(&law)) {
    const CohesiveContactParameters& p = cohesive->parameters();
    record.values = {p.force, p.distance, p.friction, cohesive->time_step()};
  } else if (const auto* bond = dynamic_cast<const CohesiveZoneLaw2D*>(&law)) {
    const CohesiveZoneParameters& p = bond->parameters();
    const CohesiveBondStep& s = bond->step();
    record.values = {p.normal_stiffness,  p.tangential_stiffness, p.decohesion_energy, p.viscosity,
                     p.friction,          p.breaking_adhesion,    s.adhesion,          s.area,
                     s.predicted_jump(0), s.predicted_jump(1),    s.jump_rate,         s.time_step};
  } else if (dynamic_cast<const SignoriniCoulomb2D*>(&law) == nullptr &&
             dynamic_cast<const SignoriniCoulomb3D*>(&law) == nullptr) {
    throw std::invalid_argument("law '" + record.name +
                                "' cannot be recorded: laws/law_record.hpp does not know it");
  }
  return record;
}

std::shared_ptr<const InteractionLaw> law_from_record(std::string_view name,
                                                      std::span<const double> values) {
  const std::size_t index = name_index(name);
  if (values.size() != kValueCounts[index])
    throw std::invalid_argument("law '" + std::string(name) + "' has " +
                                std::to_string(values.size()) + " values; it must have " +
                                std::to_string(kValueCounts[index]));
  // The stateless laws are shared, as ContactProblem shares them.
  static const auto signorini_2d = std::make_shared<const SignoriniCoulomb2D>();
  static const auto signorini_3d = std::make_shared<const SignoriniCoulomb3D>();
  switch (index) {
    case 0:
      return signorini_2d;
    case 1:
      return signorini_3d;
    case 2:
      return std::make_shared<const CohesiveContactLaw2D>(
          CohesiveContactParameters{values[0], values[1], values[2]}, values[3]);
    default: {
      CohesiveZoneParameters parameters;
      parameters.normal_stiffness = values[0];
      parameters.tangential_stiffness = values[1];
      parameters.decohesion_energy = values[2];
      parameters.viscosity = values[3];
      parameters.friction = values[4];
      parameters.breaking_adhesion = values[5];
      CohesiveBondStep step;
      step.adhesion = values[6];
      step.area = values[7];
      step.predicted_jump = Eigen::Vector2d(values[8], values[9]);
      step.jump_rate = values[10];
      step.time_step = values[11];
      return std::make_shared<const CohesiveZoneLaw2D>(parameters, step);
    }
  }
}

}  // namespace delassus
