#pragma once
// Dense copies of small LCPs for the pivoting references (Lemke, enumeration), and the glue
// that lets a dense LCP method solve both an LcpProblem and a contact problem with polyhedral
// laws (through solvers/forms/contact_lcp.hpp, r = P z). One place, so the two strategies differ
// only in their pivoting.

#include "solvers/lcp_problem.hpp"
#include "solvers/solver_strategy.hpp"

#include <Eigen/Dense>

#include <functional>

namespace delassus {

struct DenseLcp {
  Eigen::MatrixXd matrix;    // M, n × n
  Eigen::VectorXd constant;  // q
};

// M and q of `problem` as dense Eigen objects (n² doubles: callers guard the size first).
DenseLcp dense_lcp(const LcpProblem& problem);

// ‖z − max(0, z − w)‖ / (1 + ‖q‖) with w = M z + q: the same number as lcp_error, computed on
// the dense copy, so a method can compare candidate answers before handing one back.
double dense_lcp_error(const DenseLcp& lcp, const Eigen::VectorXd& unknowns);

// A dense LCP method: from M, q to z, with the driver's context for budgets (tolerance, pivots
// or bases as iterations, time). It fills `unknowns` with its answer and says why it stopped.
using DenseLcpMethod =
    std::function<StrategyOutcome(const DenseLcp&, Eigen::VectorXd& unknowns, SolveContext&)>;

// Runs `method` on `problem`; refuses (DIVERGED_BREAKDOWN with `size_option` in the message)
// when n > max_size, before anything of size n² is allocated. The final z is measured by the
// context (the framework's LCP error) at the last iteration.
StrategyOutcome solve_lcp_densely(const LcpProblem& problem, Vec unknowns, SolveContext& context,
                                  PetscInt max_size, const std::string& size_option,
                                  const DenseLcpMethod& method);

// Same for a contact problem whose laws are polyhedral: converts it with
// contact_problem_as_lcp (which throws Error for 3D friction), solves the LCP and maps back
// r = P z into `impulse`; the common error of r is then measured by the context.
StrategyOutcome solve_contact_problem_densely(const ContactProblem& problem, Vec impulse,
                                              SolveContext& context, PetscInt max_size,
                                              const std::string& size_option,
                                              const DenseLcpMethod& method);

}  // namespace delassus
