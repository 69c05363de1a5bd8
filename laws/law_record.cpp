#include "laws/law_record.hpp"

#include "laws/law_registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace delassus {

namespace {

std::string comma_separated(std::span<const std::string_view> words) {
  std::string list;
  for (const std::string_view word : words) {
    if (!list.empty()) list += ", ";
    list.append(word);
  }
  return list;
}

const LawRegistration* find_registration(std::string_view name) {
  const std::vector<LawRegistration>& laws = registered_laws();
  const auto found = std::find_if(laws.begin(), laws.end(),
                                  [name](const LawRegistration& law) { return law.name == name; });
  return found == laws.end() ? nullptr : &*found;
}

}  // namespace

const LawRegistration& law_registration(std::string_view name) {
  if (const LawRegistration* registration = find_registration(name)) return *registration;
  throw std::invalid_argument("law '" + std::string(name) + "' is not known; known laws: " +
                              comma_separated(recorded_law_names()));
}

std::span<const std::string_view> recorded_law_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> all;
    for (const LawRegistration& registration : registered_laws()) all.push_back(registration.name);
    return all;
  }();
  return names;
}

std::size_t recorded_value_count(std::string_view name) {
  return law_registration(name).fields.size();
}

LawRecord law_record(const InteractionLaw& law) {
  const LawRegistration* registration = find_registration(law.name());
  if (registration == nullptr)
    throw std::invalid_argument("law '" + std::string(law.name()) +
                                "' cannot be recorded: it is not registered; known laws: " +
                                comma_separated(recorded_law_names()));
  LawRecord record{std::string(law.name()), registration->record(law)};
  if (record.values.size() != registration->fields.size())
    throw std::logic_error("the recorder of law '" + record.name + "' gave " +
                           std::to_string(record.values.size()) + " values for its " +
                           std::to_string(registration->fields.size()) + " fields");
  return record;
}

std::shared_ptr<const InteractionLaw> law_from_record(std::string_view name,
                                                      std::span<const double> values) {
  const LawRegistration& registration = law_registration(name);
  if (values.size() != registration.fields.size())
    throw std::invalid_argument(
        "law '" + std::string(name) + "' has " + std::to_string(values.size()) +
        " values; it must have " + std::to_string(registration.fields.size()) + " (fields: " +
        (registration.fields.empty() ? "none" : comma_separated(registration.fields)) + ")");
  try {
    return registration.create(values);
  } catch (const std::invalid_argument& refused) {
    throw std::invalid_argument("law '" + std::string(name) + "': " + refused.what());
  }
}

}  // namespace delassus
