// delassus run -scene drop|incline|column|chain|packing|bond [-steps N] [-dt h] [-theta θ] [scene
// options]
// [-output RUN.h5 [-output_every K]] [-cs_dump_steps a:b:k [-cs_dump_prefix P]]
// [-cs_… solver options]: runs a validation scene of the NSCD time stepper
// (problems/scenes/validation/validation_scenes.hpp) and prints one summary line with the measured
// value next to the analytic one, then where the time went (detect / assemble / solve / update).
// -output writes the run's HDF5 file (problems/output/run_output.hpp); -cs_dump_steps writes the
// contact problems of those steps (problems/output/problem_dumps.hpp).
// A step whose contact solve does not converge stops the run with an error (exit status 1),
// after writing its problem to P-failed-<step>.hdf5 for replay; no -output file is left.
// -checkpoint FILE [-checkpoint_every N] [-checkpoint_seconds T] writes checkpoints
// (problems/output/checkpoint.hpp), -restart FILE continues from one; SIGINT / SIGTERM finish the
// step, write a checkpoint, say how to continue and exit with 130 / 143 (docs/run.md).

#include "problems/cli/commands.hpp"
#include "problems/options/option_block.hpp"
#include "problems/options/options.hpp"
#include "problems/output/checkpoint.hpp"
#include "problems/output/problem_dumps.hpp"
#include "problems/output/run_output.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"
#include "problems/scenes/wear/wear_options.hpp"
#include "problems/scenes/wear/wear_scene.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace delassus {

namespace {

struct RunFiles {
  std::optional<std::string> output;
  int output_every = 0;             // 0: snapshots before the first and after the last step only
  bool output_every_given = false;  // else the scene's default (the wear scene's: -steps / 4)
  std::optional<std::string> dump_steps_text;
  std::string dump_prefix;  // default: the scene's name
  std::optional<std::string> checkpoint;
  int checkpoint_every = 0;         // 0: not by steps
  double checkpoint_seconds = 0.0;  // 0: not by wall time
  std::optional<std::string> restart;
  bool restart_other_solver = false;  // the solver's -cs_* options may differ on -restart
};

struct RunOptions {
  std::string scene;
  RunFiles files;
  DropParameters drop;
  InclineParameters incline;
  ColumnParameters column;
  ChainParameters chain;
  PackingSceneParameters packing;
  BondSceneParameters bond;
  WearParameters wear;
  bool wear_figures = true;  // -wear_figures: draw the figures of -output at the end

  // The stepping of the scene named by -scene (drop's for an unknown name, refused later).
  SceneStepping& stepping_of_scene() {
    if (scene == "incline") return incline.stepping;
    if (scene == "column") return column.stepping;
    if (scene == "chain") return chain.stepping;
    if (scene == "packing") return packing.stepping;
    if (scene == "bond") return bond.stepping;
    if (scene == "wear") return wear.stepping;
    return drop.stepping;
  }
};

// -<scene>_radius, -<scene>_density, -<scene>_depth and -<scene>_friction of a scene's discs.
PetscErrorCode disc_options(PetscOptionItems* PetscOptionsObject, const std::string& scene,
                            double* radius, double* density, double* depth, double* friction) {
  PetscFunctionBeginUser;
  const auto option = [&](const char* name, const char* what, double* value) {
    const std::string full = "-" + scene + "_" + name;
    const std::string help = scene + ": " + what;
    return real_option(PetscOptionsObject, full.c_str(), help.c_str(), value);
  };
  PetscCall(
      option("radius", scene == "packing" ? "mean disc radius, m" : "disc radius, m", radius));
  PetscCall(option("density", "density, kg/m^3", density));
  PetscCall(option("depth", "out-of-plane depth, m", depth));
  PetscCall(option("friction", "friction coefficient", friction));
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
  PetscBool matrix_free = stepping->matrix_free_delassus ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-delassus_matrix_free",
                             "W as a shell over H and M^-1, not assembled (for nsgs with "
                             "-cs_nsgs_storage velocity, or eg)",
                             "run", matrix_free, &matrix_free, nullptr));
  stepping->matrix_free_delassus = matrix_free == PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode read_run_options(RunOptions* options) {
  PetscFunctionBeginUser;
  char scene[64] = "drop";
  PetscBool set = PETSC_FALSE;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Run a validation scene of NSCD dynamics", "run");
  PetscCall(PetscOptionsString("-scene",
                               "Scene: drop, incline, column, chain, packing, bond or wear", "run",
                               scene, scene, sizeof scene, &set));
  options->scene = scene;
  PetscCall(stepping_options(PetscOptionsObject, &options->stepping_of_scene()));

  char text[PETSC_MAX_PATH_LEN] = "";
  PetscCall(PetscOptionsString("-output", "HDF5 file of the run: step records and snapshots", "run",
                               text, text, sizeof text, &set));
  if (set) options->files.output = text;
  PetscInt output_every = options->files.output_every;
  PetscBool output_every_given = PETSC_FALSE;
  PetscCall(PetscOptionsInt("-output_every",
                            "A snapshot every K steps in -output (0: first and last only; "
                            "default 0, the wear scene's a quarter of -steps)",
                            "run", output_every, &output_every, &output_every_given));
  options->files.output_every = static_cast<int>(output_every);
  options->files.output_every_given = output_every_given == PETSC_TRUE;
  text[0] = '\0';
  PetscCall(PetscOptionsString(
      "-cs_dump_steps", "Write the contact problems of steps FIRST:LAST:STRIDE to fclib files",
      "run", text, text, sizeof text, &set));
  if (set) options->files.dump_steps_text = text;  // parsed after the block: it may throw
  std::snprintf(text, sizeof text, "%s", options->scene.c_str());
  PetscCall(PetscOptionsString("-cs_dump_prefix", "Dumped problems go to PREFIX-<step>.hdf5", "run",
                               text, text, sizeof text, &set));
  options->files.dump_prefix = text;
  text[0] = '\0';
  PetscCall(PetscOptionsString("-checkpoint",
                               "Checkpoint file of the run (-checkpoint_every, "
                               "-checkpoint_seconds; and on SIGINT/SIGTERM)",
                               "run", text, text, sizeof text, &set));
  if (set) options->files.checkpoint = text;
  PetscCall(int_option(PetscOptionsObject, "-checkpoint_every",
                       "A checkpoint every N steps (0: not by steps)",
                       &options->files.checkpoint_every));
  PetscCall(real_option(PetscOptionsObject, "-checkpoint_seconds",
                        "A checkpoint when T s of wall time passed since the last (0: not by time)",
                        &options->files.checkpoint_seconds));
  text[0] = '\0';
  PetscCall(PetscOptionsString("-restart", "Continue the run from this checkpoint file", "run",
                               text, text, sizeof text, &set));
  if (set) options->files.restart = text;
  PetscBool other_solver = PETSC_FALSE;
  PetscCall(PetscOptionsBool("-restart_other_solver",
                             "With -restart: the contact solver's -cs_* options may differ from "
                             "the checkpoint's (the steps after it then differ from the "
                             "uninterrupted run's)",
                             "run", other_solver, &other_solver, nullptr));
  options->files.restart_other_solver = other_solver == PETSC_TRUE;

  DropParameters& drop = options->drop;
  PetscCall(disc_options(PetscOptionsObject, "drop", &drop.radius, &drop.density, &drop.depth,
                         &drop.friction));
  PetscCall(real_option(PetscOptionsObject, "-drop_height", "drop: initial gap above the floor, m",
                        &drop.height));
  PetscCall(
      real_option(PetscOptionsObject, "-drop_gravity", "drop: gravity, m/s^2", &drop.gravity));

  InclineParameters& incline = options->incline;
  PetscCall(disc_options(PetscOptionsObject, "incline", &incline.radius, &incline.density,
                         &incline.depth, &incline.friction));
  PetscCall(real_option(PetscOptionsObject, "-incline_angle",
                        "incline: slope angle, degrees in (0, 90)", &incline.angle_degrees));
  PetscCall(real_option(PetscOptionsObject, "-incline_gravity", "incline: gravity, m/s^2",
                        &incline.gravity));

  ColumnParameters& column = options->column;
  PetscCall(disc_options(PetscOptionsObject, "column", &column.radius, &column.density,
                         &column.depth, &column.friction));
  PetscCall(
      int_option(PetscOptionsObject, "-column_discs", "column: number of discs", &column.discs));
  PetscCall(real_option(PetscOptionsObject, "-column_gravity", "column: gravity, m/s^2",
                        &column.gravity));

  ChainParameters& chain = options->chain;
  PetscCall(disc_options(PetscOptionsObject, "chain", &chain.radius, &chain.density, &chain.depth,
                         &chain.friction));
  PetscCall(int_option(PetscOptionsObject, "-chain_discs",
                       "chain: discs at rest (the striker is one more)", &chain.discs));
  PetscCall(real_option(PetscOptionsObject, "-chain_velocity", "chain: striker velocity, m/s",
                        &chain.velocity));
  PackingSceneParameters& packing = options->packing;
  PetscCall(disc_options(PetscOptionsObject, "packing", &packing.mean_radius, &packing.density,
                         &packing.depth, &packing.friction));
  PetscCall(
      int_option(PetscOptionsObject, "-packing_discs", "packing: number of discs", &packing.discs));
  PetscCall(real_option(PetscOptionsObject, "-packing_width", "packing: period L in mean diameters",
                        &packing.width));
  PetscCall(real_option(PetscOptionsObject, "-packing_polydispersity",
                        "packing: radii uniform in R (1 -/+ p)", &packing.polydispersity));
  PetscCall(real_option(PetscOptionsObject, "-packing_force", "packing: force F on the platen, N",
                        &packing.force));
  PetscCall(int_option(PetscOptionsObject, "-packing_seed", "packing: seed of the deposition",
                       &packing.seed));
  BondSceneParameters& bond = options->bond;
  PetscCall(
      real_option(PetscOptionsObject, "-bond_stiffness", "bond: Cn = Ct, Pa/m", &bond.stiffness));
  PetscCall(real_option(PetscOptionsObject, "-bond_energy", "bond: decohesion energy w, J/m^2",
                        &bond.energy));
  PetscCall(real_option(PetscOptionsObject, "-bond_viscosity", "bond: viscosity b, J s/m^2",
                        &bond.viscosity));
  PetscCall(real_option(PetscOptionsObject, "-bond_cutoff", "bond: adhesion below which it breaks",
                        &bond.cutoff));
  PetscCall(
      real_option(PetscOptionsObject, "-bond_speed", "bond: driving speed V, m/s", &bond.speed));
  PetscCall(real_option(PetscOptionsObject, "-bond_angle",
                        "bond: path angle from the normal, degrees (0 opening, 90 shear)",
                        &bond.angle_degrees));
  PetscCall(real_option(PetscOptionsObject, "-bond_unload_at",
                        "bond: reverse at this opening in units of sqrt(w/C) (0: never)",
                        &bond.unload_at));
  PetscCall(real_option(PetscOptionsObject, "-bond_radius", "bond: disc radius, m", &bond.radius));
  PetscCall(
      real_option(PetscOptionsObject, "-bond_depth", "bond: out-of-plane depth, m", &bond.depth));
  PetscCall(wear_options(PetscOptionsObject, &options->wear));
  PetscBool figures = options->wear_figures ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-wear_figures",
                             "wear: draw PNG figures of -output with tools/plot_wear.py", "run",
                             figures, &figures, &set));
  options->wear_figures = figures == PETSC_TRUE;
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

// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none did. The handler only
// sets it (async-signal-safe); the recorder looks after each step.
volatile std::sig_atomic_t stop_signal = 0;

extern "C" void remember_stop_signal(int signal) {
  stop_signal = signal;
}

// While alive, SIGINT and SIGTERM set stop_signal instead of ending the process (or running
// PETSc's handler, which PetscInitialize installed: it prints a traceback and aborts). Installed
// after PetscInitialize, so ours is the one that runs; the previous handlers come back
// afterwards. SA_RESETHAND: a second Ctrl-C ends the run at once, as the user then expects.
class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction action = {};
    action.sa_handler = remember_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART | SA_RESETHAND;
    sigaction(SIGINT, &action, &previous_interrupt_);
    sigaction(SIGTERM, &action, &previous_terminate_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals() {
    sigaction(SIGINT, &previous_interrupt_, nullptr);
    sigaction(SIGTERM, &previous_terminate_, nullptr);
  }

 private:
  struct sigaction previous_interrupt_ = {}, previous_terminate_ = {};
};

// Thrown by the recorder after the checkpoint of an interrupted run is written.
struct RunInterrupted {
  int signal;
  int step;
  std::string checkpoint;
};

// Where an interrupted run without -checkpoint writes its checkpoint: beside -output
// (RUN-interrupted.checkpoint.h5 for RUN.h5), else SCENE-interrupted.checkpoint.h5 in the
// working directory.
std::string interrupted_checkpoint_path(const RunFiles& files, const std::string& scene) {
  if (files.checkpoint) return *files.checkpoint;
  if (!files.output) return scene + "-interrupted.checkpoint.h5";
  std::string stem = *files.output;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem + "-interrupted.checkpoint.h5";
}

// Writes -output, the checkpoints and the problem dumps from the scene's observer, and
// restores the stepper from -restart.
class RunRecorder {
 public:
  // `steps`: the scene's number of steps (its last one gets a snapshot; 0: no bound).
  RunRecorder(const RunFiles& files, RunDescription description, int steps)
      : files_(files),
        steps_(steps),
        description_(std::move(description)),
        dumps_(files.dump_steps_text
                   ? std::optional(parse_step_range(*files.dump_steps_text, "-cs_dump_steps"))
                   : std::nullopt,
               files.dump_prefix) {
    if (files.output_every < 0)
      throw Error("option -output_every: value " + std::to_string(files.output_every) +
                  " is not allowed; must be >= 0");
    if (files.checkpoint_every < 0)
      throw Error("option -checkpoint_every: value " + std::to_string(files.checkpoint_every) +
                  " is not allowed; must be >= 0 (0: not by steps)");
    if (!(files.checkpoint_seconds >= 0.0) || !std::isfinite(files.checkpoint_seconds)) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", files.checkpoint_seconds);
      throw Error(std::string("option -checkpoint_seconds: value ") + value +
                  " is not allowed; must be >= 0 and finite (0: not by time)");
    }
    if (!files.checkpoint && (files.checkpoint_every > 0 || files.checkpoint_seconds > 0.0))
      throw Error(std::string("option ") +
                  (files.checkpoint_every > 0 ? "-checkpoint_every" : "-checkpoint_seconds") +
                  " needs -checkpoint FILE, the file to write");
    if (files.restart_other_solver && !files.restart)
      throw Error("option -restart_other_solver needs -restart FILE, the checkpoint to continue");
    if (files.restart) {
      restart_.emplace(*files.restart);
      solver_changes_ = restart_->check_options(description_.scene, description_.command, steps,
                                                files.restart_other_solver);
      if (files.output && !restart_->has_output())
        throw Error("option -output: checkpoint '" + *files.restart +
                    "' holds no output (its run had no -output), so a restarted run cannot "
                    "continue one");
    }
    signals_.emplace();
  }

  SceneObserver observer() {
    SceneObserver observer;
    observer.started = [this](MoreauJeanStepper& stepper) {
      description_.time_step = stepper.options().time_step;
      description_.theta = stepper.options().theta;
      description_.time_unit = stepper.options().time_unit;  // the scene's (the wear's: us)
      stepper.set_failure_handler([this](const ContactProblem& problem, int step) {
        const std::string file = dumps_.write_failed(step, problem);
        std::string where =
            "its contact problem is in " + file + " (replay: delassus solve -problem " + file + ")";
        if (last_checkpoint_step_ >= 0)
          where += "; to go on from the checkpoint of step " +
                   std::to_string(last_checkpoint_step_) + " with another solver: delassus run " +
                   "<the same options> -restart " + last_checkpoint_path_ +
                   " -restart_other_solver -cs_<option> <value>";
        return where;
      });
      if (restart_) {
        try {
          stepper.restore(restart_->snapshot_for(stepper));
        } catch (const Error& error) {
          throw Error("checkpoint '" + restart_->path() + "' cannot be used: " + error.what());
        }
        if (files_.output)
          output_ = std::make_unique<RunOutput>(*files_.output, restart_->output_group(),
                                                restart_->path());
        last_checkpoint_path_ = restart_->path();
        last_checkpoint_step_ = stepper.steps();
        std::printf("restarted from %s at step %d (t = %.9g %s)\n", restart_->path().c_str(),
                    stepper.steps(), stepper.time(), description_.time_unit.c_str());
        if (!solver_changes_.empty()) {
          std::string changes;
          for (const std::string& change : solver_changes_)
            changes += (changes.empty() ? "" : ", ") + change;
          std::printf(
              "  with another contact solver (-restart_other_solver): %s; from step %d "
              "on the run is not the uninterrupted one\n",
              changes.c_str(), stepper.steps() + 1);
          if (output_) output_->note_solver_change(stepper.steps() + 1, changes);
        }
        first_step_ = stepper.steps() + 1;
        restart_.reset();  // closes the checkpoint: the run may write over it
      } else if (files_.output) {
        output_ = std::make_unique<RunOutput>(*files_.output, description_, stepper.state());
        output_->snapshot(stepper.state(), 0, stepper.time());
      }
      // Redirected to a log, stdout is block-buffered while the progress lines (stderr) are
      // not: without this the "restarted from" line reaches the log after the last step.
      std::fflush(stdout);
      started_ = last_report_ = last_checkpoint_ = std::chrono::steady_clock::now();
    };
    observer.measured = [this](std::span<const SceneMeasure> measures) {
      if (output_) output_->append_measures(measures);
    };
    observer.contactor_field = [this](const char* name, std::span<const double> values) {
      fields_[name].assign(values.begin(), values.end());
    };
    observer.stepped = [this](const MoreauJeanStepper& stepper, const StepRecord& record) {
      report_progress(record);
      if (output_) {
        output_->append(record);
        const bool periodic = files_.output_every > 0 && record.step % files_.output_every == 0;
        if (periodic || record.step == steps_) {
          output_->snapshot(stepper.state(), record.step, record.time);
          for (const auto& [name, values] : fields_)
            output_->snapshot_field(record.step, name, values);
        }
      }
      if (record.solved &&
          dumps_.write_if_wanted(record.step, *stepper.last_problem(), stepper.last_impulse()))
        ++dumped_;
      checkpoint_if_due(stepper, record);
    };
    return observer;
  }

  void scene_series(const std::string& name, const std::vector<double>& values) {
    if (output_) output_->scene_series(name, values);
  }

  // A line every 5 s of wall time: simulated time, steps per second, time left.
  void report_progress(const StepRecord& record) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report_ < std::chrono::seconds(5) || steps_ <= 0) return;
    last_report_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    const double rate = (record.step - first_step_ + 1) / elapsed;
    std::fprintf(stderr,
                 "  step %d/%d, t = %.6g %s, %.3g steps/s, %d contacts, about %.0f s left\n",
                 record.step, steps_, record.time, description_.time_unit.c_str(), rate,
                 record.contacts, (steps_ - record.step) / rate);
  }

  // After the scene returned: the file renamed into place.
  void finish() {
    if (first_step_ > 1)
      std::printf("  (restarted: the measures above are of steps %d on)\n", first_step_);
    if (dumped_ > 0)
      std::printf("  wrote %d contact problems to %s-<step>.hdf5\n", dumped_,
                  files_.dump_prefix.c_str());
    if (!output_) return;
    output_->finish();
    std::printf("  wrote %s\n", output_->path().c_str());
  }

  // After an interruption: the output's temporary removed, -output left as it was.
  void abandon() { output_.reset(); }

 private:
  void checkpoint_if_due(const MoreauJeanStepper& stepper, const StepRecord& record) {
    const int signal = stop_signal;
    const bool last = steps_ > 0 && record.step >= steps_;
    if (signal != 0 && !last) {
      const std::string path = interrupted_checkpoint_path(files_, description_.scene);
      write_checkpoint(path, description_.scene, description_.command, stepper, output_.get());
      throw RunInterrupted{signal, record.step, path};
    }
    if (!files_.checkpoint) return;
    const auto now = std::chrono::steady_clock::now();
    const bool by_steps = files_.checkpoint_every > 0 && record.step % files_.checkpoint_every == 0;
    const bool by_time =
        files_.checkpoint_seconds > 0.0 &&
        std::chrono::duration<double>(now - last_checkpoint_).count() >= files_.checkpoint_seconds;
    if (!by_steps && !by_time) return;
    write_checkpoint(*files_.checkpoint, description_.scene, description_.command, stepper,
                     output_.get());
    last_checkpoint_ = now;
    last_checkpoint_path_ = *files_.checkpoint;
    last_checkpoint_step_ = record.step;
  }

  RunFiles files_;
  int steps_;
  RunDescription description_;
  ProblemDumps dumps_;
  std::optional<Checkpoint> restart_;
  std::vector<std::string> solver_changes_;  // -cs_* options changed by -restart_other_solver
  // The last whole checkpoint of this run (written, or restarted from): named when a step fails.
  std::string last_checkpoint_path_;
  int last_checkpoint_step_ = -1;
  std::optional<StopSignals> signals_;
  std::unique_ptr<RunOutput> output_;
  std::map<std::string, std::vector<double>> fields_;  // the latest per-contactor fields
  int dumped_ = 0;
  int first_step_ = 1;
  std::chrono::steady_clock::time_point started_, last_report_, last_checkpoint_;
};

// PREFIX-damage.png and PREFIX-particles.png beside RUN.h5 (PREFIX = RUN without .h5), by
// tools/plot_wear.py. A figure that cannot be drawn does not undo the run: it says so and how
// to draw it again.
void draw_wear_figures(const std::string& output) {
  std::string prefix = output;
  if (prefix.size() > 3 && prefix.compare(prefix.size() - 3, 3, ".h5") == 0)
    prefix.resize(prefix.size() - 3);
  const std::string command = std::string("/usr/bin/python3 '") + DELASSUS_TOOLS_DIR +
                              "/plot_wear.py' '" + output + "' '" + prefix + "'";
  std::fflush(stdout);
  if (std::system(command.c_str()) != 0)
    std::fprintf(stderr, "delassus: warning: the figures were not drawn; run: %s\n",
                 command.c_str());
}

std::string command_line() {
  char* all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all) != 0 || all == nullptr) return "";
  std::string text = all;
  PetscFree(all);
  return text;
}

// Runs the scene of -scene with the recorder's observer and prints its summary.
void run_scene(const RunOptions& options, ContactSolver& solver, RunRecorder& recorder) {
  const std::string& scene = options.scene;
  const SceneObserver observer = recorder.observer();
  if (scene == "drop") {
    const DropResult r = run_drop_scene(options.drop, solver, observer);
    std::printf(
        "drop: impact at t = %.6g s (analytic sqrt(2H/g) = %.6g s); at rest r_n/h = %.6g N "
        "(analytic m g = %.6g N); max penetration %.3g m, max rebound velocity %.3g m/s "
        "(analytic 0, 0)\n",
        r.impact_time, r.analytic_impact_time, r.rest_force, r.weight, r.max_penetration,
        r.max_rebound_velocity);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "incline") {
    const InclineResult r = run_incline_scene(options.incline, solver, observer);
    std::printf(
        "incline: %s; a = %.9g m/s^2 (analytic %.9g), angular acceleration %.9g rad/s^2 "
        "(analytic %.9g); slip velocity %.3g m/s, max |gap| %.3g m\n",
        r.rolls ? "rolls (mu >= tan(alpha)/3)" : "slides (mu < tan(alpha)/3)", r.acceleration,
        r.analytic_acceleration, r.angular_acceleration, r.analytic_angular_acceleration,
        r.slip_velocity, r.max_gap);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "column") {
    const ColumnResult r = run_column_scene(options.column, solver, observer);
    std::printf(
        "column: floor force %.9g N (analytic n m g = %.9g N); max |r_n/h - weight above| "
        "%.3g N, max |r_t/h| %.3g N (analytic 0); max speed %.3g m/s; %d contacts\n",
        r.floor_force, r.column_weight, r.max_force_deviation, r.max_tangential_force,
        r.max_velocity, r.contacts);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "chain") {
    const ChainResult r = run_chain_scene(options.chain, solver, observer);
    std::printf(
        "chain: common velocity %.9g m/s (analytic V/(n+1) = %.9g m/s), max deviation %.3g m/s; "
        "momentum %.9g -> %.9g N s; impact at step %d, max penetration %.3g m\n",
        r.common_velocity, r.analytic_velocity, r.max_velocity_deviation, r.momentum_before,
        r.momentum_after, r.impact_step, r.max_penetration);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "packing") {
    const PackingSceneResult r = run_packing_scene(options.packing, solver, observer);
    std::printf(
        "packing: %d discs, %d contacts, L = %.4g m, H = %.4g m, solid fraction %.3f; wall force "
        "%.9g N, platen contacts %.9g N, floor contacts %.9g N, -sigma_yy L t = %.9g N "
        "(sigma_xx %.4g Pa, sigma_xy %.3g Pa, sigma_yy %.4g Pa); inertial term %.3g N, max overlap "
        "%.3g m, max disc speed %.3g m/s\n",
        r.discs, r.contacts, r.period, r.height, r.solid_fraction, r.wall_force, r.platen_force,
        r.floor_force, r.stress_force, r.stress(0, 0), r.stress(0, 1), r.stress(1, 1),
        r.inertial_force, r.max_overlap, r.max_speed);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "bond") {
    const BondSceneResult r = run_bond_scene(options.bond, solver, observer);
    std::printf(
        "bond: %s after %d steps; peak traction %.6g Pa at |delta| = %.6g m (analytic sqrt(w C) = "
        "%.6g Pa at sqrt(w/C) = %.6g m); work %.6g J/m^2 (analytic w (1 - cutoff/2) = %.6g); "
        "softening w^2/(C delta^3) within %.3g past 1.5 sqrt(w/C)\n",
        r.broken ? "broken" : "not broken", r.totals.steps, r.peak_traction, r.peak_opening,
        r.analytic_peak_traction, r.analytic_peak_opening, r.energy, r.analytic_energy,
        r.max_softening_deviation);
    print_totals(r.totals);
    recorder.finish();
  } else if (scene == "wear") {
    const WearResult r = run_wear_scene(options.wear, solver, observer);
    const WearMeasures& last = r.series.back();
    double friction = 0.0;  // mean over the second half of the run
    const std::size_t half = r.series.size() / 2;
    for (std::size_t k = half; k < r.series.size(); ++k) friction += r.series[k].friction;
    friction /= static_cast<double>(r.series.size() - half);
    std::printf(
        "wear: %d discs (%d in inclusions), %d bonds at t = 0, %d contacts at the end; after %.4g "
        "us: damage %.4f (matrix-matrix %.4f, matrix-inclusion %.4f, inclusion-inclusion %.4f), "
        "%d third-body discs, mean friction (second half) %.4f\n",
        r.discs, r.inclusion_discs, r.bonds, r.contacts, last.time, last.damage, last.damage_matrix,
        last.damage_interface, last.damage_inclusion, last.third_body, friction);
    std::printf(
        "  settling before bonding: %d steps, %ld solver iterations, upper body down %.4g um, "
        "largest speed at its end %.3g m/s (then set to 0)\n",
        options.wear.settle_steps, r.settle_iterations, r.settle_descent, r.settle_speed);
    print_totals(r.totals);
    recorder.scene_series("particle_adhesion", r.particle_adhesion);
    recorder.scene_series("bonds_per_class",
                          std::vector<double>(r.bonds_per_class.begin(), r.bonds_per_class.end()));
    recorder.finish();
    if (options.files.output && options.wear_figures) draw_wear_figures(*options.files.output);
  } else {
    throw Error("option -scene: value '" + scene +
                "' is not allowed; must be drop, incline, column, chain, packing, bond or wear");
  }
}

}  // namespace

int run_run_command() {
  RunOptions options;
  DELASSUS_PETSC(read_run_options(&options));
  ContactSolver solver;
  // Defaults for small scenes solved to near rounding; -cs_tol / -cs_max_it override.
  solver.set_tolerance(1e-10);
  solver.set_max_iterations(100000);
  if (options.scene == "packing" || options.scene == "wear") {
    // A dense packing: NSGS stalls near 1e-7 on some steps (rank-deficient W), where the
    // proximal Newton finishes in well under a second (docs/run.md).
    solver.set_tolerance(1e-8);
    solver.set_max_iterations(20000);
    solver.set_fallback_type("prox");
  }
  // The bonded sample: the semismooth Newton needs ≈ 5 iterations a step where NSGS needs
  // ≈ 1000 sweeps (the springs couple the whole sample): docs/wear.md, "Solver".
  if (options.scene == "wear") solver.set_type("nsn");
  solver.set_from_options();
  if (help_requested()) return 0;

  const std::string& scene = options.scene;
  const bool wear = scene == "wear";
  // The wear run's β_i at four times (the paper's Fig. 10) unless -output_every says otherwise.
  if (wear && !options.files.output_every_given)
    options.files.output_every = options.stepping_of_scene().steps / 4;
  RunRecorder recorder(options.files,
                       {scene, 0.0, 0.0, command_line(), wear ? kWearPhaseNames : ""},
                       options.stepping_of_scene().steps);
  try {
    run_scene(options, solver, recorder);
  } catch (const RunInterrupted& interrupted) {
    recorder.abandon();
    std::fflush(stdout);
    std::fprintf(stderr,
                 "delassus: %s: stopped after step %d; checkpoint written to %s\n"
                 "  continue with: delassus run <the same options> -restart %s\n",
                 interrupted.signal == SIGINT ? "SIGINT" : "SIGTERM", interrupted.step,
                 interrupted.checkpoint.c_str(), interrupted.checkpoint.c_str());
    return 128 + interrupted.signal;  // 130, 143: as shells report a process ended by them
  }
  return 0;
}

}  // namespace delassus
