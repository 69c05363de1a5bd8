// delassus demo: the main job until the wear case exists. A 2D disc packing under gravity and a
// top load (problems/scenes/disc_packing.hpp) gives one contact problem; each strategy of
// -demo_strategies solves it from zero, and a table compares reason, iterations, time and the
// common error, with a physical check of each answer: the walls must carry the weight and the
// load, Σ_walls (r_n n_y + r_t t_y) = h Σ_discs (m g + load), when the packing stays at rest.

#include "problems/cli/commands.hpp"
#include "problems/options/options.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <chrono>
#include <cstdio>
#include <sstream>

namespace delassus {

namespace {

PetscErrorCode read_demo_options(DiscPackingParameters* parameters, char* strategies,
                                 std::size_t strategies_size) {
  PetscFunctionBeginUser;
  PetscInt discs = parameters->discs;
  PetscInt seed = static_cast<PetscInt>(parameters->seed);
  PetscBool flag = PETSC_FALSE;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Demo: a 2D disc packing under load", "demo");
  PetscCall(PetscOptionsString("-demo_strategies", "Comma-separated strategies to compare", "demo",
                               strategies, strategies, strategies_size, &flag));
  PetscCall(PetscOptionsInt("-demo_discs", "Number of discs", "demo", discs, &discs, &flag));
  PetscCall(PetscOptionsInt("-demo_seed", "Seed of the deposition", "demo", seed, &seed, &flag));
  PetscCall(PetscOptionsReal("-demo_friction", "Friction coefficient of every contact", "demo",
                             parameters->friction, &parameters->friction, &flag));
  PetscCall(PetscOptionsReal("-demo_polydispersity", "Radii in mean*(1 -+ p)", "demo",
                             parameters->polydispersity, &parameters->polydispersity, &flag));
  PetscCall(PetscOptionsReal("-demo_top_load", "Load on the top layer, in packing weights", "demo",
                             parameters->top_load, &parameters->top_load, &flag));
  PetscCall(PetscOptionsReal("-demo_box_width", "Box width in mean diameters", "demo",
                             parameters->box_width, &parameters->box_width, &flag));
  PetscCall(PetscOptionsReal("-demo_time_step", "Time step h (s)", "demo", parameters->time_step,
                             &parameters->time_step, &flag));
  PetscOptionsEnd();
  if (discs < 1)
    SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
            "option -demo_discs: value %" PetscInt_FMT " is not allowed; must be >= 1", discs);
  if (seed < 0)
    SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
            "option -demo_seed: value %" PetscInt_FMT " is not allowed; must be >= 0", seed);
  parameters->discs = static_cast<int>(discs);
  parameters->seed = static_cast<std::uint64_t>(seed);
  PetscFunctionReturn(0);
}

// Seconds until the first measured error ≤ level, from the solve's history; < 0 if never.
double seconds_to_reach(const SolveSummary& summary, double level) {
  for (const ErrorSample& sample : summary.history)
    if (sample.error <= level) return sample.seconds;
  return -1.0;
}

// Σ over wall contacts of the vertical impulse on the discs, over h Σ of the downward forces.
double wall_load_ratio(const DiscPacking& packing, const std::vector<ContactKinematics>& frames,
                       const DiscPackingParameters& parameters, Vec impulse) {
  const PetscScalar* r = nullptr;
  DELASSUS_PETSC(VecGetArrayRead(impulse, &r));
  double carried = 0.0;
  for (std::size_t alpha = 0; alpha < packing.contacts.size(); ++alpha) {
    if (!packing.contacts[alpha].against_wall) continue;
    carried +=
        r[2 * alpha] * frames[alpha].normal.y() + r[2 * alpha + 1] * frames[alpha].tangent.y();
  }
  DELASSUS_PETSC(VecRestoreArrayRead(impulse, &r));
  double downward = 0.0;
  for (const DiscVector& force : packing_external_forces(packing, parameters)) downward -= force[1];
  return carried / (parameters.time_step * downward);
}

// Dense packings need 1e5-1e6 NSGS sweeps for 1e-8 (DESIGN.md): the demo asks for less and
// bounds the time of each strategy, so that it stays short; -cs_tol, -cs_max_it and
// -cs_max_time override.
constexpr double kDemoTolerance = 1e-5;
constexpr int kDemoMaxIterations = 1000000;
constexpr double kDemoSecondsPerStrategy = 10.0;

}  // namespace

int run_demo_command() {
  DiscPackingParameters parameters;
  char strategies[256] = "nsgs,prox";
  DELASSUS_PETSC(read_demo_options(&parameters, strategies, sizeof strategies));
  if (string_option("-cs_type"))
    throw Error("option -cs_type: the demo runs every strategy of -demo_strategies; use that");
  std::vector<std::unique_ptr<ContactSolver>> solvers;
  for (const std::string& type : split_list(strategies)) {
    auto solver = std::make_unique<ContactSolver>();
    solver->set_type(type);
    solver->set_tolerance(kDemoTolerance);
    solver->set_max_iterations(kDemoMaxIterations);
    solver->set_max_time(kDemoSecondsPerStrategy);
    solver->set_from_options();
    solvers.push_back(std::move(solver));
  }
  if (help_requested()) return 0;
  if (solvers.empty()) throw Error("option -demo_strategies: no strategy given");

  const auto start = std::chrono::steady_clock::now();
  const DiscPacking packing = generate_disc_packing(parameters);
  const ContactProblem problem = assemble_packing_problem(packing, parameters);
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto frames = packing_contact_kinematics(packing);
  std::size_t wall_contacts = 0;
  for (const auto& contact : packing.contacts) wall_contacts += contact.against_wall;

  std::printf(
      "Disc packing under load: %zu discs, %lld contacts (%zu against walls), mu = %g,\n"
      "W %lld x %lld with %lld stored non-zeros; generated and assembled in %.3f s\n\n",
      packing.discs.size(), static_cast<long long>(problem.contacts()), wall_contacts,
      parameters.friction, static_cast<long long>(problem.size()),
      static_cast<long long>(problem.size()), static_cast<long long>(problem.stored_nonzeros()),
      build_seconds);
  const double levels[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  std::printf("%-9s %-20s %10s %8s %10s %10s  seconds to error <= 1e-2  1e-3  1e-4  1e-5  1e-6\n",
              "strategy", "reason", "iterations", "time_s", "error", "wall/load");
  for (const auto& solver : solvers) {
    OwnedVec impulse = create_impulse_vector(problem);
    const SolveSummary summary = solver->solve(problem, impulse);
    std::printf("%-9s %-20s %10d %8.2f %10.2e %10.6f                          ",
                summary.strategy.c_str(), std::string(to_string(summary.reason)).c_str(),
                summary.iterations, summary.seconds, summary.error,
                wall_load_ratio(packing, frames, parameters, impulse));
    for (double level : levels) {
      const double seconds = seconds_to_reach(summary, level);
      if (seconds < 0.0)
        std::printf("     -");
      else
        std::printf(" %5.2f", seconds);
    }
    std::printf("\n");
  }
  std::printf(
      "\ntolerance %g on the common error, at most %g s per strategy; wall/load = "
      "vertical impulse the walls carry\n/ (h x weight and load), 1 when the packing "
      "stays at rest.\n",
      solvers.front()->tolerance(), solvers.front()->max_time());
  // A strategy that does not converge is a result of the comparison, not a failure of the job.
  return 0;
}

}  // namespace delassus
