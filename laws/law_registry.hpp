#pragma once
// Laws by name, as solvers/strategy_registry.hpp has strategies: each law's own file defines a
// `const LawRegistration <name>_law` (its name, the names of its record fields, a factory and a
// recorder) and laws/register_laws.cpp lists it with one DELASSUS_LAW line. laws/law_record.hpp
// reads and writes laws as numbers through this table, so a law is recordable as soon as it is
// registered, and the registrations are the one list of recordable laws and their fields.
//
// Records are kept outside InteractionLaw (laws/interaction_law.hpp): that interface is what
// strategies call on every contact, and a law's record is a concern of files, not of solves. A
// law that is never written to a file needs no registration, and the interface grows no
// virtual that strategies must not call. The recorder is type-erased; `recorded_as` gives it
// back the law's own type, checked.

#include "laws/interaction_law.hpp"

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace delassus {

struct LawRegistration {
  // The law's name(): what files store and law_from_record looks up.
  std::string_view name;
  // The names of the record's values, in their order in the record (units in the law's file).
  std::span<const std::string_view> fields;
  // The law of one record, values.size() == fields.size() (checked before the call). Throws
  // std::invalid_argument naming the first field whose value the law refuses.
  std::shared_ptr<const InteractionLaw> (*create)(std::span<const double> values);
  // The record of a law whose name() is `name`, fields.size() values that `create` turns back
  // into the same law bit for bit.
  std::vector<double> (*record)(const InteractionLaw& law);
};

// All registered laws, in registration order (laws/register_laws.cpp). Written files list the
// names in this order and index into that list; reading goes by name, so the order never breaks
// an old file. A new law is appended, so the indices of the others stay as they were.
const std::vector<LawRegistration>& registered_laws();

// The registration of `name`; std::invalid_argument listing every known name if there is none.
const LawRegistration& law_registration(std::string_view name);

// `law` as its registered type, for a registration's recorder; std::invalid_argument when the
// law of that name is of another type.
template <class Law>
const Law& recorded_as(const InteractionLaw& law) {
  const auto* typed = dynamic_cast<const Law*>(&law);
  if (typed == nullptr)
    throw std::invalid_argument("law '" + std::string(law.name()) +
                                "' cannot be recorded: it is not the registered type of that name");
  return *typed;
}

// The factory and recorder of a law without fields (a stateless law): every record gives the
// one shared instance of `Law`.
template <class Law>
std::shared_ptr<const InteractionLaw> shared_stateless_law(std::span<const double> /*values*/) {
  static const auto shared = std::make_shared<const Law>();
  return shared;
}
template <class Law>
std::vector<double> record_stateless_law(const InteractionLaw& law) {
  recorded_as<Law>(law);
  return {};
}

}  // namespace delassus
