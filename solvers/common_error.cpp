#include "solvers/common_error.hpp"

#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace delassus {

ErrorBreakdown common_error(const ContactProblem& problem, Vec impulse, Vec velocity) {
  DELASSUS_PETSC(MatMultAdd(problem.delassus(), impulse, problem.free_velocity(), velocity));
  return common_error_given_velocity(problem, impulse, velocity);
}

ErrorBreakdown common_error_given_velocity(const ContactProblem& problem, Vec impulse,
                                           Vec velocity) {
  const int dimension = problem.dimension();
  const PetscScalar* r = nullptr;
  const PetscScalar* u = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(impulse, &r));
  DELASSUS_PETSC(VecGetArrayRead(velocity, &u));
  const auto friction = problem.friction();
  double residual_squared = 0.0, impulse_squared = 0.0, velocity_squared = 0.0;
  double residual[3];
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    const PetscScalar* r_alpha = r + alpha * dimension;
    const PetscScalar* u_alpha = u + alpha * dimension;
    problem.law(alpha).natural_map_residual(r_alpha, u_alpha, friction[alpha], residual);
    for (int k = 0; k < dimension; ++k) {
      residual_squared += residual[k] * residual[k];
      impulse_squared += r_alpha[k] * r_alpha[k];
      velocity_squared += u_alpha[k] * u_alpha[k];
    }
  }
  DELASSUS_PETSC(VecRestoreArrayRead(velocity, &u));
  DELASSUS_PETSC(VecRestoreArrayRead(impulse, &r));

  PetscReal free_velocity_norm = 0.0;
  DELASSUS_PETSC(VecNorm(problem.free_velocity(), NORM_2, &free_velocity_norm));
  ErrorBreakdown result;
  result.residual_norm = std::sqrt(residual_squared);
  result.normaliser = std::max({static_cast<double>(free_velocity_norm), std::sqrt(impulse_squared),
                                std::sqrt(velocity_squared)});
  result.finite = std::isfinite(residual_squared) && std::isfinite(impulse_squared) &&
                  std::isfinite(velocity_squared);
  if (!result.finite)
    result.error = std::numeric_limits<double>::infinity();
  else
    result.error =
        result.normaliser > 0.0 ? result.residual_norm / result.normaliser : result.residual_norm;
  return result;
}

}  // namespace delassus
