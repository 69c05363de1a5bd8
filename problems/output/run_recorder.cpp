#include "problems/output/run_recorder.hpp"

#include "problems/options/option_block.hpp"
#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>

namespace delassus {

namespace {

// A file name option; `value` stays empty when it is not given.
PetscErrorCode path_option(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                           std::optional<std::string>* value) {
  PetscFunctionBeginUser;
  char text[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsString(name, help, "run", text, text, sizeof text, &set));
  if (set) *value = text;
  PetscFunctionReturn(0);
}

// Out-of-range values and options without the option they need, before anything is written.
void check_run_files(const RunFiles& files) {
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
}

}  // namespace

PetscErrorCode read_run_files(PetscOptionItems* PetscOptionsObject, const std::string& scene,
                              RunFiles* files) {
  PetscFunctionBeginUser;
  PetscCall(path_option(PetscOptionsObject, "-output",
                        "HDF5 file of the run: step records and snapshots", &files->output));
  PetscInt output_every = files->output_every;
  PetscBool output_every_given = PETSC_FALSE;
  PetscCall(PetscOptionsInt("-output_every",
                            "A snapshot every K steps in -output (0: first and last only; "
                            "default 0, the wear scene's a quarter of -steps)",
                            "run", output_every, &output_every, &output_every_given));
  files->output_every = static_cast<int>(output_every);
  files->output_every_given = output_every_given == PETSC_TRUE;
  // Parsed by the recorder, after the options block: it may throw.
  PetscCall(path_option(PetscOptionsObject, "-cs_dump_steps",
                        "Write the contact problems of steps FIRST:LAST:STRIDE to fclib files",
                        &files->dump_steps_text));
  std::optional<std::string> dump_prefix;
  PetscCall(path_option(PetscOptionsObject, "-cs_dump_prefix",
                        "Dumped problems go to PREFIX-<step>.hdf5 (default: the scene's name)",
                        &dump_prefix));
  files->dump_prefix = dump_prefix.value_or(scene);
  PetscCall(path_option(PetscOptionsObject, "-checkpoint",
                        "Checkpoint file of the run (-checkpoint_every, -checkpoint_seconds; and "
                        "on SIGINT/SIGTERM)",
                        &files->checkpoint));
  PetscCall(int_option(PetscOptionsObject, "-checkpoint_every",
                       "A checkpoint every N steps (0: not by steps)", &files->checkpoint_every));
  PetscCall(real_option(PetscOptionsObject, "-checkpoint_seconds",
                        "A checkpoint when T s of wall time passed since the last (0: not by time)",
                        &files->checkpoint_seconds));
  PetscCall(path_option(PetscOptionsObject, "-restart",
                        "Continue the run from this checkpoint file", &files->restart));
  PetscCall(bool_option(PetscOptionsObject, "-restart_other_solver",
                        "With -restart: the contact solver's -cs_* options may differ from the "
                        "checkpoint's (the steps after it then differ from the uninterrupted "
                        "run's)",
                        &files->restart_other_solver));
  PetscFunctionReturn(0);
}

std::string interrupted_checkpoint_path(const RunFiles& files, const std::string& scene) {
  if (files.checkpoint) return *files.checkpoint;
  if (!files.output) return scene + "-interrupted.checkpoint.h5";
  std::string stem = *files.output;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem + "-interrupted.checkpoint.h5";
}

RunRecorder::RunRecorder(const RunFiles& files, RunDescription description, int steps,
                         int (*pending_signal)())
    : files_(files),
      steps_(steps),
      description_(std::move(description)),
      pending_signal_(pending_signal),
      dumps_(files.dump_steps_text
                 ? std::optional(parse_step_range(*files.dump_steps_text, "-cs_dump_steps"))
                 : std::nullopt,
             files.dump_prefix) {
  check_run_files(files);
  if (files.restart) {
    restart_.emplace(*files.restart);
    solver_changes_ = restart_->check_options(description_.scene, description_.command, steps,
                                              files.restart_other_solver);
    if (files.output && !restart_->has_output())
      throw Error("option -output: checkpoint '" + *files.restart +
                  "' holds no output (its run had no -output), so a restarted run cannot "
                  "continue one");
  }
}

SceneObserver RunRecorder::observer() {
  SceneObserver observer;
  observer.started = [this](MoreauJeanStepper& stepper) { start(stepper); };
  observer.measured = [this](std::span<const SceneMeasure> measures) {
    if (output_) output_->append_measures(measures);
  };
  observer.contactor_field = [this](const char* name, std::span<const double> values) {
    fields_[name].assign(values.begin(), values.end());
  };
  observer.stepped = [this](const MoreauJeanStepper& stepper, const StepRecord& step) {
    record(stepper, step);
  };
  return observer;
}

std::string RunRecorder::failed_step_advice(const ContactProblem& problem, int step) {
  const std::string file = dumps_.write_failed(step, problem);
  std::string where =
      "its contact problem is in " + file + " (replay: delassus solve -problem " + file + ")";
  if (last_checkpoint_step_ >= 0)
    where += "; to go on from the checkpoint of step " + std::to_string(last_checkpoint_step_) +
             " with another solver: delassus run " + "<the same options> -restart " +
             last_checkpoint_path_ + " -restart_other_solver -cs_<option> <value>";
  return where;
}

void RunRecorder::start(MoreauJeanStepper& stepper) {
  description_.time_step = stepper.options().time_step;
  description_.theta = stepper.options().theta;
  description_.time_unit = stepper.options().time_unit;  // the scene's (the wear's: us)
  stepper.set_failure_handler([this](const ContactProblem& problem, int step) {
    return failed_step_advice(problem, step);
  });
  if (restart_) {
    restart(stepper);
  } else if (files_.output) {
    output_ = std::make_unique<RunOutput>(*files_.output, description_, stepper.state());
    output_->snapshot(stepper.state(), 0, stepper.time());
  }
  // Redirected to a log, stdout is block-buffered while the progress lines (stderr) are
  // not: without this the "restarted from" line reaches the log after the last step.
  std::fflush(stdout);
  started_ = last_report_ = last_checkpoint_ = std::chrono::steady_clock::now();
}

void RunRecorder::restart(MoreauJeanStepper& stepper) {
  try {
    stepper.restore(restart_->snapshot_for(stepper));
  } catch (const Error& error) {
    throw Error("checkpoint '" + restart_->path() + "' cannot be used: " + error.what());
  }
  if (files_.output)
    output_ =
        std::make_unique<RunOutput>(*files_.output, restart_->output_group(), restart_->path());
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
}

void RunRecorder::record(const MoreauJeanStepper& stepper, const StepRecord& record) {
  report_progress(record);
  if (output_) {
    output_->append(record);
    const bool periodic = files_.output_every > 0 && record.step % files_.output_every == 0;
    if (periodic || record.step == steps_) {
      output_->snapshot(stepper.state(), record.step, record.time);
      for (const auto& [name, values] : fields_) output_->snapshot_field(record.step, name, values);
    }
  }
  if (record.solved &&
      dumps_.write_if_wanted(record.step, *stepper.last_problem(), stepper.last_impulse()))
    ++dumped_;
  checkpoint_if_due(stepper, record);
}

void RunRecorder::scene_series(const std::string& name, const std::vector<double>& values) {
  if (output_) output_->scene_series(name, values);
}

void RunRecorder::report_progress(const StepRecord& record) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ < std::chrono::seconds(5) || steps_ <= 0) return;
  last_report_ = now;
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const double rate = (record.step - first_step_ + 1) / elapsed;
  std::fprintf(stderr, "  step %d/%d, t = %.6g %s, %.3g steps/s, %d contacts, about %.0f s left\n",
               record.step, steps_, record.time, description_.time_unit.c_str(), rate,
               record.contacts, (steps_ - record.step) / rate);
}

void RunRecorder::finish() {
  if (first_step_ > 1)
    std::printf("  (restarted: the measures above are of steps %d on)\n", first_step_);
  if (dumped_ > 0)
    std::printf("  wrote %d contact problems to %s-<step>.hdf5\n", dumped_,
                files_.dump_prefix.c_str());
  if (!output_) return;
  output_->finish();
  std::printf("  wrote %s\n", output_->path().c_str());
}

void RunRecorder::checkpoint_if_due(const MoreauJeanStepper& stepper, const StepRecord& record) {
  const int signal = pending_signal_ ? pending_signal_() : 0;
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

}  // namespace delassus
