// One Moreau–Jean step (detect / assemble / solve / update) on dense periodic packings of
// 1k–64k discs (issue 4): does the cost per disc of detection and assembly stay flat?
//
//   ./build/perf/delassus_step_benchmark [-sizes 1000,4000,16000,64000] [-steps 3] [-seed 1]
//       [-body_order top_down|deposition] [-cs_type nsgs -cs_tol 1e-2 -cs_max_time 60 ...]
//
// Scene: generate_disc_packing with periodic = true, box_width = round(√N) mean diameters (so
// the bed is about as high as wide), a floor, gravity; the discs at rest as deposited. The
// stepper (assembly/moreau_jean.hpp) runs with period L and the packing's alert distance.
// Step 1 starts the solver from r = 0; the next steps are warm-started from the previous r.
//
// Body order: by default the discs are numbered from the top down (descending y). The contact
// set orders contacts by body a, so NSGS then sweeps from the free surface to the floor and
// carries the weight of the bed down through all its layers in one sweep; in deposition order
// (bottom up) each sweep moves it one layer only. This changes the solve's sweeps, not what is
// solved: detection and assembly do the same work in either order.
//
// Solver: the options database (ContactSolver::set_from_options), with defaults set here first:
// NSGS, tolerance 1e-2 on the common error, at most 60 s per solve. A solve that does not
// converge makes step() throw (by design); the row then says so, with the solver's message, and
// the size's later steps are not run.

#include "assembly/body_state.hpp"
#include "assembly/moreau_jean.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace {

using namespace delassus;
using Clock = std::chrono::steady_clock;

constexpr char kHelp[] =
    "One Moreau-Jean step on dense periodic disc packings: per-phase times and per-disc cost.\n"
    "  -sizes N1,N2,...           disc counts (default 1000,4000,16000,64000)\n"
    "  -steps S                   steps timed per size (default 3; step 1 from r = 0)\n"
    "  -seed K                    deposition seed (default 1)\n"
    "  -body_order top_down|deposition   numbering of the discs (default top_down)\n"
    "  -friction mu               of every contact (default 1: the bed is then at rest)\n"
    "  -cs_type, -cs_tol, -cs_max_it, -cs_max_time, ...   the contact solver (defaults: nsgs,\n"
    "                             tolerance 1e-2, 60 s per solve)\n";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct SizeResult {
  int discs = 0;
  int contacts = 0;  // of the packing as deposited
  double generate_seconds = 0.0;
  std::vector<StepRecord> steps;
  std::string failure;  // the stepper's Error when a solve did not converge
  // Of the failed step, whose StepRecord step() does not return: its wall time and the part
  // of it inside ContactSolver::solve (PETSc's CSSolve event); the rest is detect + assemble
  // + the warm-start copy, lumped.
  double failed_step_seconds = 0.0;
  double failed_solve_seconds = 0.0;
};

// Time so far inside ContactSolver::solve (the CSSolve log event), 0 before the first solve.
double solve_event_seconds() {
  PetscLogEvent event = 0;
  PetscErrorCode code = 0;
  {
    // The event is registered at the first solve; before, looking it up is an error, quietly.
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    code = PetscLogEventGetId("CSSolve", &event);
    PetscPopErrorHandler();
  }
  if (code != 0) return 0.0;
  PetscEventPerfInfo info;
  DELASSUS_PETSC(PetscLogEventGetPerfInfo(0, event, &info));
  return info.time;
}

SizeResult run_size(int discs, std::uint64_t seed, bool top_down, double friction, int steps,
                    ContactSolver& solver) {
  SizeResult result;
  result.discs = discs;
  DiscPackingParameters parameters;
  parameters.discs = discs;
  parameters.periodic = true;
  parameters.box_width = std::max(4.0, std::round(std::sqrt(static_cast<double>(discs))));
  parameters.seed = seed;
  const auto start = Clock::now();
  const DiscPacking packing = generate_disc_packing(parameters);
  result.generate_seconds = seconds_since(start);

  BodyState state = packing_body_state(packing, parameters.gravity, top_down);
  MoreauJeanOptions options;
  options.time_step = parameters.time_step;
  options.alert_distance = packing.alert_distance;
  options.period = *packing.period;
  options.friction = options.wall_friction = friction;
  result.contacts = static_cast<int>(packing.contacts.size());
  MoreauJeanStepper stepper(std::move(state), packing.walls, options);
  for (int step = 0; step < steps; ++step) {
    const double solve_before = solve_event_seconds();
    const auto step_start = Clock::now();
    try {
      result.steps.push_back(stepper.step(solver));
    } catch (const Error& error) {
      result.failed_step_seconds = seconds_since(step_start);
      result.failed_solve_seconds = solve_event_seconds() - solve_before;
      result.failure = error.what();
      break;
    }
  }
  return result;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

void print_size(const SizeResult& result) {
  std::printf("\nN = %d: packing generated in %.2f s\n", result.discs, result.generate_seconds);
  std::printf(
      "  step contacts  +added -removed pattern  detect_ms assemble_ms   solve_s  update_ms  "
      "reason (iterations, error)\n");
  for (const StepRecord& r : result.steps)
    std::printf("  %4d %8d %7d %8d %-7s %10.3f %11.3f %9.3f %10.3f  %s (%d, %.2e)\n", r.step,
                r.contacts, r.added, r.removed, r.pattern_reused ? "kept" : "built",
                1e3 * r.seconds_detect, 1e3 * r.seconds_assemble, r.seconds_solve,
                1e3 * r.seconds_update, r.reason.c_str(), r.iterations, r.error);
  if (!result.failure.empty())
    std::printf(
        "  step %zu: NOT SOLVED: %s\n"
        "          its wall time %.3f s = solve %.3f s + detect, assemble and set-up %.3f ms\n",
        result.steps.size() + 1, result.failure.c_str(), result.failed_step_seconds,
        result.failed_solve_seconds,
        1e3 * (result.failed_step_seconds - result.failed_solve_seconds));
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, kHelp) != 0) return 1;
  int status = 0;
  try {
    DELASSUS_PETSC(PetscLogDefaultBegin());  // for the CSSolve event time of a failed step
    PetscInt sizes[16] = {1000, 4000, 16000, 64000};
    PetscInt size_count = 16;
    PetscBool sizes_given = PETSC_FALSE;
    DELASSUS_PETSC(
        PetscOptionsGetIntArray(nullptr, nullptr, "-sizes", sizes, &size_count, &sizes_given));
    if (!sizes_given) size_count = 4;
    PetscInt steps = 3, seed = 1;
    PetscReal friction = 1.0;
    DELASSUS_PETSC(PetscOptionsGetReal(nullptr, nullptr, "-friction", &friction, nullptr));
    if (!(friction >= 0.0) || !std::isfinite(friction))
      throw Error("-friction " + std::to_string(friction) + " must be finite and >= 0");
    DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-steps", &steps, nullptr));
    DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-seed", &seed, nullptr));
    char order_name[32] = "top_down";
    DELASSUS_PETSC(PetscOptionsGetString(nullptr, nullptr, "-body_order", order_name,
                                         sizeof order_name, nullptr));
    const std::string order(order_name);
    if (order != "top_down" && order != "deposition")
      throw Error("-body_order " + order + ": allowed are top_down and deposition");
    if (steps < 1) throw Error("-steps " + std::to_string(steps) + " must be at least 1");
    for (PetscInt i = 0; i < size_count; ++i)
      if (sizes[i] < 16) throw Error("-sizes: " + std::to_string(sizes[i]) + " discs < 16");

    ContactSolver solver;
    solver.set_type("nsgs");
    solver.set_tolerance(1e-2);
    solver.set_max_iterations(100000000);
    solver.set_max_time(60.0);
    solver.set_from_options();
    std::printf(
        "delassus_step_benchmark: %s, tolerance %g, budget %g s per solve, %d steps, "
        "seed %d, bodies numbered %s, friction %g\n",
        solver.type().c_str(), solver.tolerance(), solver.max_time(), static_cast<int>(steps),
        static_cast<int>(seed), order.c_str(), friction);

    // One small step first, not reported: the process's one-time costs (PETSc's first
    // allocations and logging set-up, page faults of a fresh heap) would otherwise land in the
    // first size's step 1.
    {
      ContactSolver warm_up;
      warm_up.set_type("nsgs");
      warm_up.set_tolerance(1e-2);
      run_size(200, static_cast<std::uint64_t>(seed), true, friction, 1, warm_up);
    }
    std::vector<SizeResult> results;
    for (PetscInt i = 0; i < size_count; ++i) {
      results.push_back(run_size(static_cast<int>(sizes[i]), static_cast<std::uint64_t>(seed),
                                 order == "top_down", friction, static_cast<int>(steps), solver));
      print_size(results.back());
      std::fflush(stdout);
    }

    // Per disc, the median over the steps solved; the ratio to the first size. Step 1 builds
    // everything from empty workspaces (first allocations, every contact new); later steps show
    // the steady cost. A size whose first solve failed has only the lumped detect + assemble +
    // set-up of that step (marked *).
    std::printf(
        "\nsummary: medians over the steps solved; per disc in microseconds; ratio = per-disc "
        "cost / that of N = %d\n"
        "       N contacts solved  detect_ms assemble_ms  update_ms    solve_s  detect/disc "
        "assemble/disc  d+a/disc  ratio_detect ratio_assemble ratio_d+a  assemble_ms(kept)  "
        "step1_d+a/disc ratio\n",
        results.empty() ? 0 : results.front().discs);
    double first_detect = 0.0, first_assemble = 0.0, first_both = 0.0, first_step1 = 0.0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const SizeResult& result = results[i];
      std::vector<double> detect, assemble, both, solve, update, kept;
      for (const StepRecord& r : result.steps) {
        detect.push_back(r.seconds_detect);
        assemble.push_back(r.seconds_assemble);
        both.push_back(r.seconds_detect + r.seconds_assemble);
        solve.push_back(r.seconds_solve);
        update.push_back(r.seconds_update);
        if (r.pattern_reused) kept.push_back(r.seconds_assemble);
      }
      const bool lumped = result.steps.empty();
      if (lumped) both.push_back(result.failed_step_seconds - result.failed_solve_seconds);
      // Step 1 alone: every contact new, the pattern built from empty workspaces.
      const double step1_per_disc = 1e6 * both.front() / result.discs;
      const double n = result.discs;
      const double detect_per_disc = 1e6 * median(detect) / n;
      const double assemble_per_disc = 1e6 * median(assemble) / n;
      const double both_per_disc = 1e6 * median(both) / n;
      if (i == 0) {
        first_detect = detect_per_disc;
        first_assemble = assemble_per_disc;
        first_both = both_per_disc;
        first_step1 = step1_per_disc;
      }
      std::printf(
          "  %6d %8d %6zu %10.3f %11.3f %10.3f %10.3f %12.3f %13.3f %8.3f%s %12.2f %14.2f "
          "%9.2f%s",
          result.discs, result.contacts, result.steps.size(), 1e3 * median(detect),
          1e3 * median(assemble), 1e3 * median(update), median(solve), detect_per_disc,
          assemble_per_disc, both_per_disc, lumped ? "*" : " ", detect_per_disc / first_detect,
          assemble_per_disc / first_assemble, both_per_disc / first_both, lumped ? "*" : " ");
      if (kept.empty())
        std::printf(" %18s", "-");
      else
        std::printf(" %18.3f", 1e3 * median(kept));
      std::printf(" %14.3f%s %5.2f\n", step1_per_disc, lumped ? "*" : " ",
                  step1_per_disc / first_step1);
    }
    std::printf(
        "  (* detect + assemble + set-up of a step whose solve failed, from its wall time "
        "minus the CSSolve event)\n");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "delassus_step_benchmark: %s\n", error.what());
    status = 1;
  }
  if (PetscFinalize() != 0) return 1;
  return status;
}
