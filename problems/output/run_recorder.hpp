#pragma once
// What `delassus run` writes while a scene runs, from the scene's observer: -output (the run
// file, problems/output/run_output.hpp), checkpoints (-checkpoint, and on SIGINT / SIGTERM:
// problems/output/checkpoint.hpp), the contact problems of -cs_dump_steps
// (problems/output/problem_dumps.hpp) and a progress line; -restart restores the stepper.

#include "problems/output/checkpoint.hpp"
#include "problems/output/problem_dumps.hpp"
#include "problems/output/run_output.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <petscsys.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace delassus {

// The run's files, from the options -output … -restart_other_solver.
struct RunFiles {
  std::optional<std::string> output;
  int output_every = 0;             // 0: snapshots before the first and after the last step only
  bool output_every_given = false;  // else the scene's default (Scene::default_output_every)
  std::optional<std::string> dump_steps_text;
  std::string dump_prefix;  // default: the scene's name
  std::optional<std::string> checkpoint;
  int checkpoint_every = 0;         // 0: not by steps
  double checkpoint_seconds = 0.0;  // 0: not by wall time
  std::optional<std::string> restart;
  bool restart_other_solver = false;  // the solver's -cs_* options may differ on -restart
};

// Reads them inside the run command's options block; -cs_dump_prefix defaults to `scene`.
PetscErrorCode read_run_files(PetscOptionItems* PetscOptionsObject, const std::string& scene,
                              RunFiles* files);

// Thrown by the recorder after the checkpoint of an interrupted run is written.
struct RunInterrupted {
  int signal;
  int step;
  std::string checkpoint;
};

// Where an interrupted run without -checkpoint writes its checkpoint: beside -output
// (RUN-interrupted.checkpoint.h5 for RUN.h5), else SCENE-interrupted.checkpoint.h5 in the
// working directory.
std::string interrupted_checkpoint_path(const RunFiles& files, const std::string& scene);

class RunRecorder {
 public:
  // `steps`: the scene's number of steps (its last one gets a snapshot; 0: no bound).
  // `pending_signal`: the stop signal received so far, 0 if none (StopSignals::pending). Throws
  // Error naming the option of a bad file option, or a -restart checkpoint that does not fit.
  RunRecorder(const RunFiles& files, RunDescription description, int steps,
              int (*pending_signal)());

  SceneObserver observer();

  void scene_series(const std::string& name, const std::vector<double>& values);

  // After the scene returned: the file renamed into place.
  void finish();

  // After an interruption: the output's temporary removed, -output left as it was.
  void abandon() { output_.reset(); }

 private:
  void start(MoreauJeanStepper& stepper);
  void restart(MoreauJeanStepper& stepper);
  void record(const MoreauJeanStepper& stepper, const StepRecord& record);
  // A line every 5 s of wall time: simulated time, steps per second, time left.
  void report_progress(const StepRecord& record);
  void checkpoint_if_due(const MoreauJeanStepper& stepper, const StepRecord& record);
  std::string failed_step_advice(const ContactProblem& problem, int step);

  RunFiles files_;
  int steps_;
  RunDescription description_;
  int (*pending_signal_)();
  ProblemDumps dumps_;
  std::optional<Checkpoint> restart_;
  std::vector<std::string> solver_changes_;  // -cs_* options changed by -restart_other_solver
  // The last whole checkpoint of this run (written, or restarted from): named when a step fails.
  std::string last_checkpoint_path_;
  int last_checkpoint_step_ = -1;
  std::unique_ptr<RunOutput> output_;
  std::map<std::string, std::vector<double>> fields_;  // the latest per-contactor fields
  int dumped_ = 0;
  int first_step_ = 1;
  std::chrono::steady_clock::time_point started_, last_report_, last_checkpoint_;
};

}  // namespace delassus
