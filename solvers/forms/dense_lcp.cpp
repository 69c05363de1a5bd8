#include "solvers/forms/dense_lcp.hpp"

#include "solvers/error.hpp"
#include "solvers/forms/contact_lcp.hpp"

#include <algorithm>

namespace delassus {

DenseLcp dense_lcp(const LcpProblem& problem) {
  const PetscInt n = problem.size();
  DenseLcp dense{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd(n)};
  for (PetscInt row = 0; row < n; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    DELASSUS_PETSC(MatGetRow(problem.matrix(), row, &count, &columns, &values));
    for (PetscInt k = 0; k < count; ++k) dense.matrix(row, columns[k]) += PetscRealPart(values[k]);
    DELASSUS_PETSC(MatRestoreRow(problem.matrix(), row, &count, &columns, &values));
  }
  const PetscScalar* q = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(problem.constant(), &q));
  for (PetscInt k = 0; k < n; ++k) dense.constant[k] = PetscRealPart(q[k]);
  DELASSUS_PETSC(VecRestoreArrayRead(problem.constant(), &q));
  return dense;
}

double dense_lcp_error(const DenseLcp& lcp, const Eigen::VectorXd& unknowns) {
  const Eigen::VectorXd slack = lcp.matrix * unknowns + lcp.constant;
  const Eigen::VectorXd natural = unknowns - (unknowns - slack).cwiseMax(0.0);
  return natural.norm() / (1.0 + lcp.constant.norm());
}

namespace {

StrategyOutcome size_refusal(PetscInt n, PetscInt max_size, const std::string& size_option) {
  StrategyOutcome outcome;
  outcome.reason = ConvergedReason::diverged_breakdown;
  outcome.message = "LCP of " + std::to_string(n) + " unknowns exceeds " + size_option + " " +
                    std::to_string(max_size);
  return outcome;
}

}  // namespace

StrategyOutcome DenseLcpStrategy::solve_copy(const LcpProblem& problem, Vec unknowns,
                                             SolveContext& context, bool& refused) const {
  refused = problem.size() > max_size_;
  if (refused) return size_refusal(problem.size(), max_size_, option_name("max_size"));
  const DenseLcp lcp = dense_lcp(problem);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(problem.size());
  const StrategyOutcome outcome = solve_dense(lcp, z, context);
  PetscScalar* values = nullptr;
  DELASSUS_PETSC(VecGetArray(unknowns, &values));
  std::copy(z.data(), z.data() + z.size(), values);
  DELASSUS_PETSC(VecRestoreArray(unknowns, &values));
  return outcome;
}

StrategyOutcome DenseLcpStrategy::solve_lcp(const LcpProblem& problem, Vec unknowns,
                                            SolveContext& context) {
  bool refused = false;
  const StrategyOutcome outcome = solve_copy(problem, unknowns, context, refused);
  if (!refused) context.measure_error(unknowns, outcome.iterations);
  return outcome;
}

StrategyOutcome DenseLcpStrategy::solve(const ContactProblem& problem, Vec impulse,
                                        SolveContext& context) {
  const ContactLcp form = contact_problem_as_lcp(problem);
  OwnedVec unknowns = create_lcp_vector(form.lcp);
  bool refused = false;
  const StrategyOutcome outcome = solve_copy(form.lcp, unknowns, context, refused);
  if (refused) return outcome;
  impulse_from_lcp_unknowns(form, unknowns, impulse);
  context.measure_error(impulse, outcome.iterations);
  return outcome;
}

PetscErrorCode DenseLcpStrategy::read_max_size(PetscOptionItems* PetscOptionsObject,
                                               const char* help, const char* manual) {
  PetscFunctionBeginUser;
  PetscBool flag = PETSC_FALSE;
  PetscInt max_size = max_size_;
  PetscCall(
      PetscOptionsInt(option_name("max_size").c_str(), help, manual, max_size, &max_size, &flag));
  max_size_ = max_size;
  PetscFunctionReturn(0);
}

void DenseLcpStrategy::check_max_size(PetscInt largest) const {
  if (largest == 0 && max_size_ < 1)
    throw Error("option " + option_name("max_size") + ": value " + std::to_string(max_size_) +
                " is not allowed; must be >= 1");
  if (largest > 0 && (max_size_ < 1 || max_size_ > largest))
    throw Error("option " + option_name("max_size") + ": value " + std::to_string(max_size_) +
                " is not allowed; must be in [1, " + std::to_string(largest) + "]");
}

}  // namespace delassus
