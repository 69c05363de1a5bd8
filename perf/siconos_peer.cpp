#include "perf/siconos_peer.hpp"

#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

// Siconos numerics 4.4 (C headers; restrict is defined as __restrict for C++ by the build).
#include <CSparseMatrix.h>
#include <FrictionContactProblem.h>
#include <Friction_cst.h>
#include <NonSmoothDrivers.h>
#include <NumericsMatrix.h>
#include <NumericsVerbose.h>
#include <SolverOptions.h>
#include <SparseBlockMatrix.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>

namespace delassus::peer {
namespace {

using Clock = std::chrono::steady_clock;

struct SiconosSolver {
  const char* name;
  int dimension;
  int solver_id;
  bool dense;  // the solver reads dense storage only (see the header)
};

constexpr SiconosSolver kSolvers[] = {
    {"fc2d_nsgs", 2, SICONOS_FRICTION_2D_NSGS, false},
    {"fc2d_lemke", 2, SICONOS_FRICTION_2D_LEMKE, true},
    {"fc3d_nsgs", 3, SICONOS_FRICTION_3D_NSGS, false},
    {"fc3d_nsn_ac", 3, SICONOS_FRICTION_3D_NSN_AC, false},
    {"fc3d_prox", 3, SICONOS_FRICTION_3D_PROX, false},
};

std::string solver_list(int dimension) {
  std::string list;
  for (const auto& solver : kSolvers)
    if (solver.dimension == dimension) list += std::string(list.empty() ? "" : ", ") + solver.name;
  return list;
}

const SiconosSolver& find_solver(const ContactProblem& problem, const std::string& name) {
  for (const auto& solver : kSolvers)
    if (name == solver.name && solver.dimension == problem.dimension()) return solver;
  throw Error("Siconos solver '" + name + "' does not exist for a " +
              std::to_string(problem.dimension()) +
              "D problem; allowed: " + solver_list(problem.dimension()));
}

void require_signorini_coulomb(const ContactProblem& problem) {
  const std::string expected = "signorini_coulomb_" + std::to_string(problem.dimension()) + "d";
  for (PetscInt contact = 0; contact < problem.contacts(); ++contact) {
    const std::string_view law = problem.law(contact).name();
    if (law != expected)
      throw Error("Siconos peer: contact " + std::to_string(contact) + " has law " +
                  std::string(law) + "; Siconos' friction-contact solvers solve only " + expected +
                  " (Signorini-Coulomb)");
  }
}

struct MatrixDeleter {
  void operator()(NumericsMatrix* matrix) const { NM_free(matrix); }
};
using OwnedNumericsMatrix = std::unique_ptr<NumericsMatrix, MatrixDeleter>;

struct OptionsDeleter {
  // Siconos 4.4's solver_options_delete frees what the options hold but not the structs
  // themselves (its `free(op)` is commented out), its internal solvers' included: so each
  // internal solver is deleted and freed here first, and the slot cleared so that the
  // parent's delete skips it (it checks for null).
  void operator()(SolverOptions* options) const {
    if (options == nullptr) return;
    for (std::size_t i = 0; i < options->numberOfInternalSolvers; ++i) {
      (*this)(options->internalSolvers[i]);
      options->internalSolvers[i] = nullptr;
    }
    solver_options_delete(options);
    std::free(options);
  }
};
using OwnedSolverOptions = std::unique_ptr<SolverOptions, OptionsDeleter>;

// W as a Siconos matrix: dense column major, or sparse-block through a triplet, as Siconos'
// own fclib reader does (SBM_from_csparse, blocks of dimension × dimension).
OwnedNumericsMatrix to_numerics_matrix(const ContactProblem& problem, bool dense) {
  Mat delassus = problem.delassus();
  const PetscInt size = problem.size();
  const int n = static_cast<int>(size);
  OwnedNumericsMatrix triplet;
  OwnedNumericsMatrix result(dense ? NM_create(NM_DENSE, n, n) : nullptr);
  if (dense) {
    std::fill_n(result->matrix0, static_cast<std::size_t>(n) * n, 0.0);
  } else {
    triplet.reset(NM_create(NM_SPARSE, n, n));
    NM_triplet_alloc(triplet.get(), std::max<CS_INT>(problem.stored_nonzeros(), 1));
  }
  for (PetscInt row = 0; row < size; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    DELASSUS_PETSC(MatGetRow(delassus, row, &count, &columns, &values));
    for (PetscInt k = 0; k < count; ++k) {
      if (dense)
        result->matrix0[static_cast<std::size_t>(columns[k]) * n + row] = values[k];
      else
        CSparseMatrix_entry(NM_triplet(triplet.get()), row, columns[k], values[k]);
    }
    DELASSUS_PETSC(MatRestoreRow(delassus, row, &count, &columns, &values));
  }
  if (dense) return result;
  result.reset(NM_create(NM_SPARSE_BLOCK, n, n));
  if (SBM_from_csparse(problem.dimension(), NM_triplet(triplet.get()), result->matrix1) != 0)
    throw Error("Siconos peer: SBM_from_csparse could not convert W (" + std::to_string(n) + " x " +
                std::to_string(n) + ") to sparse-block storage");
  NM_reset_versions(result.get());
  return result;
}

}  // namespace

std::vector<std::string> siconos_solvers_for(const ContactProblem& problem) {
  std::vector<std::string> names;
  for (const auto& solver : kSolvers)
    if (solver.dimension == problem.dimension()) names.emplace_back(solver.name);
  return names;
}

PeerRun solve_with_siconos(const ContactProblem& problem, const std::string& solver_name,
                           double tolerance, int max_iterations) {
  const SiconosSolver& solver = find_solver(problem, solver_name);
  require_signorini_coulomb(problem);
  if (!(tolerance > 0.0))
    throw Error("Siconos peer: tolerance " + std::to_string(tolerance) + " must be > 0");
  if (max_iterations < 1)
    throw Error("Siconos peer: max_iterations " + std::to_string(max_iterations) + " must be >= 1");

  const auto conversion_start = Clock::now();
  OwnedNumericsMatrix matrix = to_numerics_matrix(problem, solver.dense);
  std::vector<double> free_velocity = vector_values(problem.free_velocity());
  std::vector<double> friction(problem.friction().begin(), problem.friction().end());
  FrictionContactProblem siconos_problem{};
  siconos_problem.dimension = problem.dimension();
  siconos_problem.numberOfContacts = static_cast<int>(problem.contacts());
  siconos_problem.M = matrix.get();
  siconos_problem.q = free_velocity.data();
  siconos_problem.mu = friction.data();
  OwnedSolverOptions options(solver_options_create(solver.solver_id));
  if (!options) throw Error("Siconos peer: solver_options_create failed for " + solver_name);
  options->iparam[SICONOS_IPARAM_MAX_ITER] = max_iterations;
  options->dparam[SICONOS_DPARAM_TOL] = tolerance;
  PeerRun run;
  run.solver = solver_name;
  run.impulse.assign(static_cast<std::size_t>(problem.size()), 0.0);
  std::vector<double> velocity(run.impulse.size(), 0.0);
  run.conversion_seconds = std::chrono::duration<double>(Clock::now() - conversion_start).count();

  numerics_set_verbose(0);
  const auto start = Clock::now();
  run.siconos_info =
      problem.dimension() == 2
          ? fc2d_driver(&siconos_problem, run.impulse.data(), velocity.data(), options.get())
          : fc3d_driver(&siconos_problem, run.impulse.data(), velocity.data(), options.get());
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  run.iterations = options->iparam[SICONOS_IPARAM_ITER_DONE];
  run.siconos_error = options->dparam[SICONOS_DPARAM_RESIDU];
  return run;
}

}  // namespace delassus::peer
