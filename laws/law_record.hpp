#pragma once
// A law as numbers, so that a contact problem can be written to a file and read back with the
// laws it was solved with (problems/files/fclib_file.hpp's /delassus_laws extension, DESIGN.md
// "Files"): the law's name() and the values of its record. Values are stored exactly (doubles,
// in the units of the problem), so a law rebuilt from its record gives the same residuals, local
// solves and LCP form bit for bit.
//
// Which laws can be recorded, and the names and order of each one's values, are their
// registrations (laws/law_registry.hpp; each law's fields are listed, with their units, next to
// its registration at the end of its own .cpp). A law that is not registered cannot be recorded
// (std::invalid_argument naming it).

#include "laws/interaction_law.hpp"

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace delassus {

struct LawRecord {
  std::string name;
  std::vector<double> values;
};

// Every name law_from_record knows, in registration order (the order written files list them).
std::span<const std::string_view> recorded_law_names();

// The number of values a record of `name` holds; std::invalid_argument for an unknown name.
std::size_t recorded_value_count(std::string_view name);

// The record of `law`; std::invalid_argument when no registered law has its name and type.
LawRecord law_record(const InteractionLaw& law);

// The law a record describes. Throws std::invalid_argument naming the law and the first field
// whose value it refuses (or the count of values when it is not the name's, with the fields).
std::shared_ptr<const InteractionLaw> law_from_record(std::string_view name,
                                                      std::span<const double> values);

}  // namespace delassus
