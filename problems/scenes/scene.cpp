#include "problems/scenes/scene.hpp"

#include <cstdio>

namespace delassus {

void print_run_totals(const RunTotals& totals) {
  std::printf(
      "  %d steps, %ld solver iterations, max common error %.2e; seconds detect %.4f assemble "
      "%.4f solve %.4f update %.4f\n",
      totals.steps, totals.iterations, totals.max_error, totals.seconds_detect,
      totals.seconds_assemble, totals.seconds_solve, totals.seconds_update);
}

SceneSolverDefaults dense_packing_solver_defaults() {
  constexpr double kTolerance = 1e-8;
  constexpr int kMaxSweeps = 20000;
  return {kTolerance, kMaxSweeps, "prox", ""};
}

std::vector<SceneOption> disc_options(const char* radius_help, double* radius, double* density,
                                      double* depth, double* friction) {
  return {{"radius", radius_help, radius},
          {"density", "density, kg/m^3", density},
          {"depth", "out-of-plane depth, m", depth},
          {"friction", "friction coefficient", friction}};
}

}  // namespace delassus
