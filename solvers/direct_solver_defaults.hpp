#pragma once
// The linear solver every Newton-type strategy starts from, before its KSP reads the options
// database: a direct solve (preonly + LU) with PETSc's own factorisation and a shift of zero
// pivots only. PETSc's LU does not pivot; on the rank-deficient W of granular problems an exact
// zero pivot would otherwise stop Newton at its first step (measured: PerioBox and the fclib
// box stack converge with the shift, broke down without); regular Jacobians never see it.
// `-<prefix>pc_factor_shift_type none` restores PETSc's default.

#include "solvers/error.hpp"

#include <petscksp.h>

namespace delassus {

inline void set_direct_solver_defaults(KSP ksp) {
  PC pc = nullptr;
  DELASSUS_PETSC(KSPSetType(ksp, KSPPREONLY));
  DELASSUS_PETSC(KSPGetPC(ksp, &pc));
  DELASSUS_PETSC(PCSetType(pc, PCLU));
  DELASSUS_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERPETSC));
  DELASSUS_PETSC(PCFactorSetShiftType(pc, MAT_SHIFT_NONZERO));
}

}  // namespace delassus
