// delassus run -scene drop|incline|column|chain [-steps N] [-dt h] [-theta θ] [scene options]
// [-cs_… solver options]: runs a validation scene of the NSCD time stepper
// (problems/validation/validation_scenes.hpp) and prints one summary line with the measured value
// next to the analytic one, then where the time went (detect / assemble / solve / update).
// A step whose contact solve does not converge stops the run with an error (exit status 1).
// Not yet: -output RUN.h5 and -cs_dump_steps (issue 4, later).

#include "problems/commands.hpp"
#include "problems/options.hpp"
#include "problems/validation/validation_scenes.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <cstdio>
#include <string>

namespace delassus {

namespace {

struct RunOptions {
  std::string scene;
  DropParameters drop;
  InclineParameters incline;
  ColumnParameters column;
  ChainParameters chain;
};

// PetscOptionsReal/Int expand to calls on `PetscOptionsObject`, the block's state, so helpers
// called inside PetscOptionsBegin/End take it under that name.
PetscErrorCode real_option(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                           double* value) {
  PetscFunctionBeginUser;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsReal(name, help, "run", *value, value, &set));
  PetscFunctionReturn(0);
}

PetscErrorCode int_option(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                          int* value) {
  PetscFunctionBeginUser;
  PetscInt read = *value;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsInt(name, help, "run", read, &read, &set));
  *value = static_cast<int>(read);
  PetscFunctionReturn(0);
}

// The scene's stepping: -steps/-dt/-theta with the scene's own defaults.
PetscErrorCode stepping_options(PetscOptionItems* PetscOptionsObject, SceneStepping* stepping) {
  PetscFunctionBeginUser;
  PetscCall(int_option(PetscOptionsObject, "-steps", "Number of time steps (default: the scene's)",
                       &stepping->steps));
  PetscCall(real_option(PetscOptionsObject, "-dt", "Time step h, s (default: the scene's)",
                        &stepping->time_step));
  PetscCall(real_option(PetscOptionsObject, "-theta", "theta of the Moreau-Jean theta-method",
                        &stepping->theta));
  PetscFunctionReturn(0);
}

PetscErrorCode read_run_options(RunOptions* options) {
  PetscFunctionBeginUser;
  char scene[64] = "drop";
  PetscBool set = PETSC_FALSE;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Run a validation scene of NSCD dynamics", "run");
  PetscCall(PetscOptionsString("-scene", "Scene: drop, incline, column or chain", "run", scene,
                               scene, sizeof scene, &set));
  options->scene = scene;
  SceneStepping* stepping = &options->drop.stepping;
  if (options->scene == "incline") stepping = &options->incline.stepping;
  if (options->scene == "column") stepping = &options->column.stepping;
  if (options->scene == "chain") stepping = &options->chain.stepping;
  PetscCall(stepping_options(PetscOptionsObject, stepping));

  DropParameters& drop = options->drop;
  PetscCall(real_option(PetscOptionsObject, "-drop_height", "drop: initial gap above the floor, m",
                        &drop.height));
  PetscCall(real_option(PetscOptionsObject, "-drop_radius", "drop: disc radius, m", &drop.radius));
  PetscCall(
      real_option(PetscOptionsObject, "-drop_density", "drop: density, kg/m^3", &drop.density));
  PetscCall(
      real_option(PetscOptionsObject, "-drop_depth", "drop: out-of-plane depth, m", &drop.depth));
  PetscCall(
      real_option(PetscOptionsObject, "-drop_gravity", "drop: gravity, m/s^2", &drop.gravity));
  PetscCall(real_option(PetscOptionsObject, "-drop_friction", "drop: friction coefficient",
                        &drop.friction));

  InclineParameters& incline = options->incline;
  PetscCall(real_option(PetscOptionsObject, "-incline_angle",
                        "incline: slope angle, degrees in (0, 90)", &incline.angle_degrees));
  PetscCall(real_option(PetscOptionsObject, "-incline_friction", "incline: friction coefficient",
                        &incline.friction));
  PetscCall(real_option(PetscOptionsObject, "-incline_radius", "incline: disc radius, m",
                        &incline.radius));
  PetscCall(real_option(PetscOptionsObject, "-incline_density", "incline: density, kg/m^3",
                        &incline.density));
  PetscCall(real_option(PetscOptionsObject, "-incline_depth", "incline: out-of-plane depth, m",
                        &incline.depth));
  PetscCall(real_option(PetscOptionsObject, "-incline_gravity", "incline: gravity, m/s^2",
                        &incline.gravity));

  ColumnParameters& column = options->column;
  PetscCall(
      int_option(PetscOptionsObject, "-column_discs", "column: number of discs", &column.discs));
  PetscCall(
      real_option(PetscOptionsObject, "-column_radius", "column: disc radius, m", &column.radius));
  PetscCall(real_option(PetscOptionsObject, "-column_density", "column: density, kg/m^3",
                        &column.density));
  PetscCall(real_option(PetscOptionsObject, "-column_depth", "column: out-of-plane depth, m",
                        &column.depth));
  PetscCall(real_option(PetscOptionsObject, "-column_gravity", "column: gravity, m/s^2",
                        &column.gravity));
  PetscCall(real_option(PetscOptionsObject, "-column_friction", "column: friction coefficient",
                        &column.friction));

  ChainParameters& chain = options->chain;
  PetscCall(int_option(PetscOptionsObject, "-chain_discs",
                       "chain: discs at rest (the striker is one more)", &chain.discs));
  PetscCall(real_option(PetscOptionsObject, "-chain_velocity", "chain: striker velocity, m/s",
                        &chain.velocity));
  PetscCall(
      real_option(PetscOptionsObject, "-chain_radius", "chain: disc radius, m", &chain.radius));
  PetscCall(
      real_option(PetscOptionsObject, "-chain_density", "chain: density, kg/m^3", &chain.density));
  PetscCall(real_option(PetscOptionsObject, "-chain_depth", "chain: out-of-plane depth, m",
                        &chain.depth));
  PetscCall(real_option(PetscOptionsObject, "-chain_friction", "chain: friction coefficient",
                        &chain.friction));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

void print_totals(const RunTotals& totals) {
  std::printf(
      "  %d steps, %ld solver iterations, max common error %.2e; seconds detect %.4f assemble "
      "%.4f solve %.4f update %.4f\n",
      totals.steps, totals.iterations, totals.max_error, totals.seconds_detect,
      totals.seconds_assemble, totals.seconds_solve, totals.seconds_update);
}

}  // namespace

int run_run_command() {
  RunOptions options;
  DELASSUS_PETSC(read_run_options(&options));
  ContactSolver solver;
  // Defaults for small scenes solved to near rounding; -cs_tol / -cs_max_it override.
  solver.set_tolerance(1e-10);
  solver.set_max_iterations(100000);
  solver.set_from_options();
  if (help_requested()) return 0;

  const std::string& scene = options.scene;
  if (scene == "drop") {
    const DropResult r = run_drop_scene(options.drop, solver);
    std::printf(
        "drop: impact at t = %.6g s (analytic sqrt(2H/g) = %.6g s); at rest r_n/h = %.6g N "
        "(analytic m g = %.6g N); max penetration %.3g m, max rebound velocity %.3g m/s "
        "(analytic 0, 0)\n",
        r.impact_time, r.analytic_impact_time, r.rest_force, r.weight, r.max_penetration,
        r.max_rebound_velocity);
    print_totals(r.totals);
  } else if (scene == "incline") {
    const InclineResult r = run_incline_scene(options.incline, solver);
    std::printf(
        "incline: %s; a = %.9g m/s^2 (analytic %.9g), angular acceleration %.9g rad/s^2 "
        "(analytic %.9g); slip velocity %.3g m/s, max |gap| %.3g m\n",
        r.rolls ? "rolls (mu >= tan(alpha)/3)" : "slides (mu < tan(alpha)/3)", r.acceleration,
        r.analytic_acceleration, r.angular_acceleration, r.analytic_angular_acceleration,
        r.slip_velocity, r.max_gap);
    print_totals(r.totals);
  } else if (scene == "column") {
    const ColumnResult r = run_column_scene(options.column, solver);
    std::printf(
        "column: floor force %.9g N (analytic n m g = %.9g N); max |r_n/h - weight above| "
        "%.3g N, max |r_t/h| %.3g N (analytic 0); max speed %.3g m/s; %d contacts\n",
        r.floor_force, r.column_weight, r.max_force_deviation, r.max_tangential_force,
        r.max_velocity, r.contacts);
    print_totals(r.totals);
  } else if (scene == "chain") {
    const ChainResult r = run_chain_scene(options.chain, solver);
    std::printf(
        "chain: common velocity %.9g m/s (analytic V/(n+1) = %.9g m/s), max deviation %.3g m/s; "
        "momentum %.9g -> %.9g N s; impact at step %d, max penetration %.3g m\n",
        r.common_velocity, r.analytic_velocity, r.max_velocity_deviation, r.momentum_before,
        r.momentum_after, r.impact_step, r.max_penetration);
    print_totals(r.totals);
  } else {
    throw Error("option -scene: value '" + scene +
                "' is not allowed; must be drop, incline, column or chain");
  }
  return 0;
}

}  // namespace delassus
