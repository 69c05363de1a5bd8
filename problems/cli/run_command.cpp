// delassus run -scene NAME [-steps N] [-dt h] [-theta θ] [-NAME_… scene options]
// [-output RUN.h5 [-output_every K]] [-cs_dump_steps a:b:k [-cs_dump_prefix P]]
// [-checkpoint FILE [-checkpoint_every N] [-checkpoint_seconds T]] [-restart FILE]
// [-cs_… solver options]: runs a scene of the registry (problems/scenes/scene_registry.hpp)
// with the recorder's observer (problems/output/run_recorder.hpp) and prints its summary.
// A step whose contact solve does not converge stops the run with an error (exit status 1),
// after writing its problem to P-failed-<step>.hdf5 for replay; no -output file is left.
// SIGINT / SIGTERM finish the step, write a checkpoint, say how to continue and exit with
// 130 / 143 (docs/run.md).

#include "problems/cli/commands.hpp"
#include "problems/cli/stop_signals.hpp"
#include "problems/options/option_block.hpp"
#include "problems/options/options.hpp"
#include "problems/output/run_recorder.hpp"
#include "problems/scenes/scene_registry.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

namespace delassus {

namespace {

PetscErrorCode read_scene_name(std::string* name) {
  PetscFunctionBeginUser;
  const std::string help = "Scene: " + scene_names() + " (each one's options below)";
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Run a scene of NSCD dynamics", "run");
  PetscCall(string_option(PetscOptionsObject, "-scene", help.c_str(), name));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

// What every scene shares: its stepping (with the scene's defaults) and the run's files.
PetscErrorCode read_stepping_and_files(const std::string& scene, SceneStepping* stepping,
                                       RunFiles* files) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Stepping and files of the run", "run");
  PetscCall(int_option(PetscOptionsObject, "-steps", "Number of time steps (default: the scene's)",
                       &stepping->steps));
  PetscCall(real_option(PetscOptionsObject, "-dt", "Time step h, s (default: the scene's)",
                        &stepping->time_step));
  PetscCall(real_option(PetscOptionsObject, "-theta", "theta of the Moreau-Jean theta-method",
                        &stepping->theta));
  PetscCall(bool_option(PetscOptionsObject, "-delassus_matrix_free",
                        "W as a shell over H and M^-1, not assembled (for nsgs with "
                        "-cs_nsgs_storage velocity, or eg)",
                        &stepping->matrix_free_delassus));
  PetscCall(read_run_files(PetscOptionsObject, scene, files));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

// The chosen scene's options; with -help every scene's, so that all are listed.
void read_scene_options_of(const SceneRegistration& chosen, Scene& scene) {
  if (!help_requested()) {
    DELASSUS_PETSC(read_scene_options(chosen, scene));
    return;
  }
  for (const SceneRegistration& registration : registered_scenes()) {
    if (&registration == &chosen) {
      DELASSUS_PETSC(read_scene_options(chosen, scene));
      continue;
    }
    const std::unique_ptr<Scene> other = registration.create();
    DELASSUS_PETSC(read_scene_options(registration, *other));
  }
}

void apply_solver_defaults(const SceneSolverDefaults& defaults, ContactSolver& solver) {
  solver.set_tolerance(defaults.tolerance);
  solver.set_max_iterations(defaults.max_iterations);
  if (!defaults.fallback.empty()) solver.set_fallback_type(defaults.fallback);
  if (!defaults.type.empty()) solver.set_type(defaults.type);
}

std::string command_line() {
  char* all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all) != 0 || all == nullptr) return "";
  std::string text = all;
  PetscFree(all);
  return text;
}

// Runs the scene with the recorder's observer, prints its summary, completes the run file.
void run_scene(Scene& scene, ContactSolver& solver, RunRecorder& recorder, const RunFiles& files) {
  scene.run(solver, recorder.observer());
  scene.print_summary();
  for (const auto& [name, values] : scene.series()) recorder.scene_series(name, values);
  recorder.finish();
  scene.finished(files.output);
}

int report_interruption(const RunInterrupted& interrupted) {
  std::fflush(stdout);
  std::fprintf(stderr,
               "delassus: %s: stopped after step %d; checkpoint written to %s\n"
               "  continue with: delassus run <the same options> -restart %s\n",
               interrupted.signal == SIGINT ? "SIGINT" : "SIGTERM", interrupted.step,
               interrupted.checkpoint.c_str(), interrupted.checkpoint.c_str());
  return 128 + interrupted.signal;  // 130, 143: as shells report a process ended by them
}

}  // namespace

int run_run_command() {
  std::string name = registered_scenes().front().name;
  DELASSUS_PETSC(read_scene_name(&name));
  const SceneRegistration& registration = find_scene(name);
  const std::unique_ptr<Scene> scene = registration.create();
  RunFiles files;
  DELASSUS_PETSC(read_stepping_and_files(name, &scene->stepping(), &files));
  read_scene_options_of(registration, *scene);
  ContactSolver solver;
  apply_solver_defaults(scene->solver_defaults(), solver);
  solver.set_from_options();
  if (help_requested()) return 0;

  if (!files.output_every_given) files.output_every = scene->default_output_every();
  RunRecorder recorder(files, {name, 0.0, 0.0, command_line(), scene->phase_names()},
                       scene->stepping().steps, &StopSignals::pending);
  const StopSignals signals;
  try {
    run_scene(*scene, solver, recorder, files);
  } catch (const RunInterrupted& interrupted) {
    recorder.abandon();
    return report_interruption(interrupted);
  }
  return 0;
}

}  // namespace delassus
