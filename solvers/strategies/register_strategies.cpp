// The one place that lists the built-in strategies: adding a strategy is its own file plus one
// DELASSUS_STRATEGY line here (the file defines `const StrategyRegistration <type>_strategy`).
#include "solvers/error.hpp"
#include "solvers/strategy_registry.hpp"

#define DELASSUS_STRATEGY(type)                        \
  [] {                                                 \
    extern const StrategyRegistration type##_strategy; \
    return type##_strategy;                            \
  }()

namespace delassus {

const std::vector<StrategyRegistration>& registered_strategies() {
  // clang-format off
  static const std::vector<StrategyRegistration> strategies = {
      DELASSUS_STRATEGY(nsgs),
      DELASSUS_STRATEGY(eg),
      DELASSUS_STRATEGY(nsn),
      DELASSUS_STRATEGY(prox),
      DELASSUS_STRATEGY(vi),
      DELASSUS_STRATEGY(tao),
      DELASSUS_STRATEGY(lemke),
      DELASSUS_STRATEGY(enum),
  };
  // clang-format on
  return strategies;
}

std::unique_ptr<SolverStrategy> create_strategy(const std::string& type,
                                                const std::string& option_name) {
  std::string known;
  for (const auto& registration : registered_strategies()) {
    if (type == registration.type) return registration.create();
    known += (known.empty() ? "" : ", ") + std::string(registration.type);
  }
  throw Error("option " + option_name + ": unknown strategy '" + type + "'; known: " + known);
}

}  // namespace delassus
