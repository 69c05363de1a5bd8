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

StrategyOutcome solve_lcp_densely(const LcpProblem& problem, Vec unknowns, SolveContext& context,
                                  PetscInt max_size, const std::string& size_option,
                                  const DenseLcpMethod& method) {
  if (problem.size() > max_size) return size_refusal(problem.size(), max_size, size_option);
  const DenseLcp lcp = dense_lcp(problem);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(problem.size());
  const StrategyOutcome outcome = method(lcp, z, context);
  PetscScalar* values = nullptr;
  DELASSUS_PETSC(VecGetArray(unknowns, &values));
  std::copy(z.data(), z.data() + z.size(), values);
  DELASSUS_PETSC(VecRestoreArray(unknowns, &values));
  context.measure_error(unknowns, outcome.iterations);
  return outcome;
}

StrategyOutcome solve_contact_problem_densely(const ContactProblem& problem, Vec impulse,
                                              SolveContext& context, PetscInt max_size,
                                              const std::string& size_option,
                                              const DenseLcpMethod& method) {
  const ContactLcp form = contact_problem_as_lcp(problem);
  if (form.lcp.size() > max_size) return size_refusal(form.lcp.size(), max_size, size_option);
  const DenseLcp lcp = dense_lcp(form.lcp);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(form.lcp.size());
  const StrategyOutcome outcome = method(lcp, z, context);
  OwnedVec unknowns = create_lcp_vector(form.lcp);
  PetscScalar* values = nullptr;
  DELASSUS_PETSC(VecGetArray(unknowns, &values));
  std::copy(z.data(), z.data() + z.size(), values);
  DELASSUS_PETSC(VecRestoreArray(unknowns, &values));
  impulse_from_lcp_unknowns(form, unknowns, impulse);
  context.measure_error(impulse, outcome.iterations);
  return outcome;
}

}  // namespace delassus
