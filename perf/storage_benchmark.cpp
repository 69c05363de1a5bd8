// NSGS's two storage modes on the same contact problems (issue 7, item 4), in one process:
//   explicit     sweeps over the block rows of the assembled W (BlockRowMatrix);
//   velocity     sweeps over H and M⁻¹ (w = M⁻¹ Hᵀ r per body), W assembled but unused by
//                the sweeps;
//   matrix-free  the same sweeps, W a shell over H and M⁻¹: nothing is assembled.
// as LMGC90's nlgs offers "stored Delassus loops" and "exchange local-global".
//
//   ./build/perf/delassus_storage_benchmark [-sizes 1000,4000] [-sweeps 1000] [-repeats 3]
//       [-tolerance 1e-3] [-seed 1]   (perf/storage_table.py writes docs/benchmarks-storage.md)
//
// Scene: periodic dense packings (generate_disc_packing, box width round(√N) diameters, a floor,
// gravity, friction 0.3), discs numbered top-down, at rest as deposited. For each size:
//   1. one step of a stepper on the assembled W gives the problem (W, q, μ and the factors);
//   2. fixed-work timing: `sweeps` NSGS sweeps from r = 0 in each mode (tolerance 0, so none
//      stops early; one common-error check at the end), and one sweep, so that
//      per sweep = (t(sweeps) − t(1)) / (sweeps − 1) and set-up ≈ t(1) − per sweep (the
//      explicit mode repacks W into block rows there, the velocity form computes W_αα and w);
//   3. time to tolerance: each mode from r = 0 to `tolerance` on the common error;
//   4. assembly: two steppers from the same state, one assembling W, one matrix-free, three
//      steps each; the median of their `assemble` phase (W's pattern and fill, against the
//      factors alone);
//   5. storage: W's stored non-zeros against the factors' stored values.
// Every time is the median of `repeats` runs, the modes interleaved.

#include "assembly/moreau_jean.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/factored_delassus.hpp"

#include <petscsys.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace delassus;
using Clock = std::chrono::steady_clock;

constexpr char kHelp[] =
    "NSGS storage modes (explicit W, velocity form, matrix-free W) on periodic disc packings.\n"
    "  -sizes N1,N2,...   disc counts (default 1000,4000)\n"
    "  -sweeps K          sweeps of the fixed-work timing (default 1000)\n"
    "  -repeats R         runs per timing, median reported (default 3)\n"
    "  -tolerance T       of the time-to-tolerance solves (default 1e-3)\n"
    "  -seed S            deposition seed (default 1)\n";

const char* const kModes[] = {"explicit", "velocity", "matrix-free"};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

MoreauJeanStepper packing_stepper(int discs, std::uint64_t seed, bool matrix_free) {
  DiscPackingParameters parameters;
  parameters.discs = discs;
  parameters.periodic = true;
  parameters.box_width = std::max(4.0, std::round(std::sqrt(static_cast<double>(discs))));
  parameters.seed = seed;
  const DiscPacking packing = generate_disc_packing(parameters);
  MoreauJeanOptions options;
  options.time_step = parameters.time_step;
  options.alert_distance = packing.alert_distance;
  options.period = *packing.period;
  options.friction = options.wall_friction = parameters.friction;
  options.matrix_free_delassus = matrix_free;
  return MoreauJeanStepper(packing_body_state(packing, parameters.gravity, true), packing.walls,
                           options);
}

ContactSolver nsgs(int mode, double tolerance, int max_sweeps, int error_every) {
  DELASSUS_PETSC(
      PetscOptionsSetValue(nullptr, "-cs_nsgs_storage", mode == 0 ? "explicit" : "velocity"));
  DELASSUS_PETSC(
      PetscOptionsSetValue(nullptr, "-cs_nsgs_error_every", std::to_string(error_every).c_str()));
  DELASSUS_PETSC(PetscOptionsSetValue(nullptr, "-cs_nsgs_increment_test", "false"));
  ContactSolver solver;
  solver.set_type("nsgs");
  solver.set_tolerance(tolerance);
  solver.set_max_iterations(max_sweeps);
  solver.set_max_time(120.0);
  solver.set_from_options();
  DELASSUS_PETSC(PetscOptionsClearValue(nullptr, "-cs_nsgs_storage"));
  DELASSUS_PETSC(PetscOptionsClearValue(nullptr, "-cs_nsgs_error_every"));
  DELASSUS_PETSC(PetscOptionsClearValue(nullptr, "-cs_nsgs_increment_test"));
  return solver;
}

// The problem `step` solved, with W a shell over its factors: the matrix-free mode's problem.
ContactProblem matrix_free_copy(const ContactProblem& step) {
  OwnedVec q;
  DELASSUS_PETSC(VecDuplicate(step.free_velocity(), q.receive()));
  DELASSUS_PETSC(VecCopy(step.free_velocity(), q));
  auto factors = std::make_shared<const FactoredDelassus>(*step.factors());
  ContactProblem problem(2, create_matrix_free_delassus(factors), std::move(q),
                         std::vector<double>(step.friction().begin(), step.friction().end()));
  problem.set_laws(step.laws(), std::vector<int>(step.law_index().begin(), step.law_index().end()));
  problem.set_factors(factors);
  return problem;
}

struct Timed {
  double seconds;
  SolveSummary summary;
};

Timed solve_once(const ContactProblem& problem, ContactSolver& solver) {
  const OwnedVec impulse = create_impulse_vector(problem);
  const auto start = Clock::now();
  SolveSummary summary = solver.solve(problem, impulse);
  return {std::chrono::duration<double>(Clock::now() - start).count(), std::move(summary)};
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, kHelp) != 0) return 1;
  int status = 0;
  try {
    PetscInt sizes[16] = {1000, 4000};
    PetscInt size_count = 16;
    PetscBool given = PETSC_FALSE;
    DELASSUS_PETSC(PetscOptionsGetIntArray(nullptr, nullptr, "-sizes", sizes, &size_count, &given));
    if (!given) size_count = 2;
    PetscInt sweeps = 1000, repeats = 3, seed = 1;
    PetscReal tolerance = 1e-3;
    DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-sweeps", &sweeps, nullptr));
    DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-repeats", &repeats, nullptr));
    DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-seed", &seed, nullptr));
    DELASSUS_PETSC(PetscOptionsGetReal(nullptr, nullptr, "-tolerance", &tolerance, nullptr));
    if (sweeps < 2)
      throw Error("option -sweeps: value " + std::to_string(sweeps) + " must be >= 2");
    if (repeats < 1)
      throw Error("option -repeats: value " + std::to_string(repeats) + " must be >= 1");
    if (!(tolerance > 0.0)) throw Error("option -tolerance: value must be > 0");
    for (PetscInt i = 0; i < size_count; ++i)
      if (sizes[i] < 16) throw Error("option -sizes: " + std::to_string(sizes[i]) + " discs < 16");

    std::printf(
        "discs,contacts,mode,stored_values,setup_ms,sweep_us,sweep_ns_per_contact,"
        "tolerance,solve_s,sweeps,reason,error,assemble_ms\n");
    for (PetscInt i = 0; i < size_count; ++i) {
      const int discs = static_cast<int>(sizes[i]);
      MoreauJeanStepper stepper = packing_stepper(discs, static_cast<std::uint64_t>(seed), false);
      ContactSolver first = nsgs(0, 1e-2, 100000000, 10);
      stepper.step(first);
      const ContactProblem& assembled = *stepper.last_problem();
      const ContactProblem matrix_free = matrix_free_copy(assembled);
      const ContactProblem* problems[] = {&assembled, &assembled, &matrix_free};

      std::vector<double> one[3], many[3], to_tolerance[3];
      SolveSummary converged[3];
      for (int repeat = 0; repeat < repeats; ++repeat)
        for (int mode = 0; mode < 3; ++mode) {
          ContactSolver single = nsgs(mode, 1e-300, 1, 1);
          ContactSolver fixed =
              nsgs(mode, 1e-300, static_cast<int>(sweeps), static_cast<int>(sweeps));
          ContactSolver accurate = nsgs(mode, tolerance, 100000000, 10);
          one[mode].push_back(solve_once(*problems[mode], single).seconds);
          many[mode].push_back(solve_once(*problems[mode], fixed).seconds);
          Timed timed = solve_once(*problems[mode], accurate);
          to_tolerance[mode].push_back(timed.seconds);
          converged[mode] = timed.summary;
        }

      // Assembly: the assembled stepper against the matrix-free one, from the same packing.
      std::vector<double> assemble[2];
      {
        MoreauJeanStepper steppers[2] = {
            packing_stepper(discs, static_cast<std::uint64_t>(seed), false),
            packing_stepper(discs, static_cast<std::uint64_t>(seed), true)};
        ContactSolver velocity[2] = {nsgs(1, 1e-2, 100000000, 10), nsgs(2, 1e-2, 100000000, 10)};
        for (int step = 0; step < 3; ++step)
          for (int k = 0; k < 2; ++k)
            assemble[k].push_back(steppers[k].step(velocity[k]).seconds_assemble);
      }

      for (int mode = 0; mode < 3; ++mode) {
        const double per_sweep = (median(many[mode]) - median(one[mode])) / (sweeps - 1);
        const double setup = median(one[mode]) - per_sweep;
        const PetscInt stored =
            mode == 0 ? assembled.stored_nonzeros() : assembled.factors()->stored_values();
        const SolveSummary& s = converged[mode];
        std::printf("%d,%lld,%s,%lld,%.4f,%.2f,%.2f,%g,%.4f,%d,%s,%.3e,%.4f\n", discs,
                    static_cast<long long>(assembled.contacts()), kModes[mode],
                    static_cast<long long>(stored), 1e3 * setup, 1e6 * per_sweep,
                    1e9 * per_sweep / static_cast<double>(assembled.contacts()), tolerance,
                    median(to_tolerance[mode]), s.iterations,
                    std::string(to_string(s.reason)).c_str(), s.error,
                    mode == 1 ? std::nan("") : 1e3 * median(assemble[mode == 0 ? 0 : 1]));
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "delassus_storage_benchmark: error: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}
