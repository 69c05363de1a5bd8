#pragma once
// Strategies by name, as PETSc's KSPRegister: -cs_type picks one of these.

#include "solvers/solver_strategy.hpp"

#include <string>
#include <vector>

namespace delassus {

// All registered strategies, in registration order (solvers/strategies/register_strategies.cpp).
const std::vector<StrategyRegistration>& registered_strategies();

// A new strategy of that type; throws Error listing the known types if there is none.
std::unique_ptr<SolverStrategy> create_strategy(const std::string& type,
                                                const std::string& option_name = "-cs_type");

}  // namespace delassus
