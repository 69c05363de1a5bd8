#pragma once
// A law as numbers, so that a contact problem can be written to a file and read back with the
// laws it was solved with (problems/files/fclib_file.hpp's /delassus_laws extension, DESIGN.md
// "Files"): the law's name() and the values its constructor takes. Values are stored exactly
// (doubles, in the units of the problem), so a law rebuilt from its record gives the same
// residuals, local solves and LCP form bit for bit.
//
//   name                   values (in this order)
//   signorini_coulomb_2d   none (μ is the problem's, per contact)
//   signorini_coulomb_3d   none
//   cohesive_contact_2d    γ, d_w, μ, h                          (laws/cohesive_contact_law.hpp)
//   cohesive_zone_2d       C_n, C_t, w, b, μ, β_cut,              (laws/cohesive_zone_law.hpp)
//                          β, S, δ_pred,n, δ_pred,t, θh, h
//
// The table is closed: a law not in it cannot be recorded (std::invalid_argument naming it), so
// a new law must be added here before problems that use it can be written.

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

// Every name law_from_record knows, in a fixed order (files store an index into it).
std::span<const std::string_view> recorded_law_names();

// The number of values a record of `name` holds; std::invalid_argument for an unknown name.
std::size_t recorded_value_count(std::string_view name);

// The record of `law`; std::invalid_argument when its type is not in the table above.
LawRecord law_record(const InteractionLaw& law);

// The law a record describes. Throws std::invalid_argument naming the law and the first value
// its constructor refuses (or the count of values when it is not the name's).
std::shared_ptr<const InteractionLaw> law_from_record(std::string_view name,
                                                      std::span<const double> values);

}  // namespace delassus
