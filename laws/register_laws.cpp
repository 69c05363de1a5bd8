// The one place that lists the built-in laws: adding a law is its own file plus one DELASSUS_LAW
// line here (the file defines `const LawRegistration <name>_law`). New laws go at the end (see
// registered_laws in laws/law_registry.hpp).
#include "laws/law_registry.hpp"

#define DELASSUS_LAW(name)                   \
  [] {                                       \
    extern const LawRegistration name##_law; \
    return name##_law;                       \
  }()

namespace delassus {

const std::vector<LawRegistration>& registered_laws() {
  // clang-format off
  static const std::vector<LawRegistration> laws = {
      DELASSUS_LAW(signorini_coulomb_2d),
      DELASSUS_LAW(signorini_coulomb_3d),
      DELASSUS_LAW(cohesive_contact_2d),
      DELASSUS_LAW(cohesive_zone_2d),
  };
  // clang-format on
  return laws;
}

}  // namespace delassus
