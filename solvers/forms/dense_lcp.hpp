#pragma once
// Dense copies of small LCPs for the pivoting references (Lemke, enumeration), and their common
// base, which lets a dense LCP method solve both an LcpProblem and a contact problem with
// polyhedral laws (through solvers/forms/contact_lcp.hpp, r = P z). One place, so the two
// strategies differ only in their pivoting.

#include "solvers/lcp_problem.hpp"
#include "solvers/solver_strategy.hpp"

#include <Eigen/Dense>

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

// The base of the dense pivoting references: both kinds of problem reach solve_dense as a dense
// copy (an LcpProblem as given, a contact problem with polyhedral laws through
// contact_problem_as_lcp, r = P z), refused before anything of size n² is allocated when
// n > -cs_<type>_max_size. The final z (or r) is measured by the context at the last iteration.
class DenseLcpStrategy : public SolverStrategy {
 public:
  bool solves_lcp() const override { return true; }
  StrategyOutcome solve_lcp(const LcpProblem& problem, Vec unknowns,
                            SolveContext& context) override;
  // Throws Error for 3D friction (no LCP form).
  StrategyOutcome solve(const ContactProblem& problem, Vec impulse, SolveContext& context) override;

 protected:
  explicit DenseLcpStrategy(PetscInt default_max_size) : max_size_(default_max_size) {}

  // From M, q to z, with the context for budgets (tolerance, pivots or bases as iterations,
  // time): fills `unknowns` with the answer and says why it stopped.
  virtual StrategyOutcome solve_dense(const DenseLcp& lcp, Eigen::VectorXd& unknowns,
                                      SolveContext& context) const = 0;

  // -cs_<type>_max_size, inside the driver's options block; `manual` as PETSc's option calls.
  PetscErrorCode read_max_size(PetscOptionItems* PetscOptionsObject, const char* help,
                               const char* manual);
  // Error naming -cs_<type>_max_size unless it is in [1, largest] (largest 0: no upper limit).
  void check_max_size(PetscInt largest = 0) const;
  PetscInt max_size() const { return max_size_; }

 private:
  // solve_dense on the dense copy of `problem`, its z written into `unknowns` (a Vec of the
  // LCP's size); `refused` (and nothing solved) when the LCP has more than max_size unknowns.
  StrategyOutcome solve_copy(const LcpProblem& problem, Vec unknowns, SolveContext& context,
                             bool& refused) const;
  PetscInt max_size_;
};

}  // namespace delassus
