#pragma once
// The HDF5 file of a run (`delassus run … -output RUN.h5`, DESIGN.md "Files"):
//   /run            attributes: scene, time_step, theta, bodies, contactors, command (the
//                   options it ran with), and phase_names where a scene has several phases
//   /steps/<name>   one row per step, appended as the run goes: step, time, contacts, added,
//                   removed, pattern_reused, solved, iterations, error, seconds_detect,
//                   seconds_assemble, seconds_solve, seconds_update (1D, chunked, extendible),
//                   reason (fixed strings of 32 bytes)
//   /snapshots/NNNNNN  attributes step and time; datasets positions (bodies × 2, m), angles
//                   (rad), velocities (bodies × 3: v_x, v_y, ω), contactor_centres
//                   (contactors × 2, m), contactor_radii (m), contactor_bodies, contactor_phases
//                   and a scene's per-contactor fields of that step (e.g. the wear scene's
//                   contactor_adhesion, β_i; snapshot_field)
//   /scene/<name>   a scene's own measures, one value per step (e.g. the bond scene's opening
//                   and traction; SceneMeasure, appended like /steps), or a scene's whole series
//                   written at the end (scene_series)
// Snapshots are taken before the first step (000000), every `snapshot_every` steps, and after
// the last step.
//
// The file is written under a temporary name and renamed by finish(): until then `path` is
// untouched, and a run that fails leaves no half file (the destructor removes the temporary).
// Rows are buffered and written in blocks of kRowBlock, so the cost per step is a copy.
// finish() also writes RUN.xdmf beside RUN.h5 (problems/output/xdmf_sidecar.hpp): the snapshots as
// a time series of point clouds that ParaView opens.
//
// Checkpoints (problems/output/checkpoint.hpp) carry the output written so far: save_into copies
// the groups of the file into a group of the checkpoint, and the constructor from such a group
// starts the temporary file from them, so a restarted run appends where the checkpoint was
// taken and its /steps and /scene rows are those of the uninterrupted run.

#include "assembly/body_state.hpp"
#include "assembly/moreau_jean.hpp"
#include "problems/files/hdf5_file.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"

#include <array>
#include <span>
#include <string>
#include <vector>

namespace delassus {

struct RunDescription {
  std::string scene;
  double time_step = 0.0;
  double theta = 0.0;
  std::string command;  // the options of the run, as one line
  // What contactor_phases 0, 1, … mean, comma-separated (the wear scene's
  // "matrix,inclusion,upper_body,lower_body"); empty for scenes of one phase: not written.
  std::string phase_names;
  // The unit of every time of the run (/steps/time, /scene/time, the snapshots' time): the
  // scene's stepper's (MoreauJeanOptions::time_unit, taken when the scene starts): "s", or "us"
  // for the wear scene, which works in µm, µs and ng (docs/wear.md, "Units").
  std::string time_unit = "s";
};

class RunOutput {
 public:
  // Creates the temporary file. Throws Error naming `path` when it cannot.
  RunOutput(std::string path, const RunDescription& description, const BodyState& state);
  // The output of a restarted run: the temporary starts as a copy of `saved` (a group written
  // by save_into), and rows are appended after its last one. Throws Error naming `checkpoint`
  // when its /steps or /scene columns are missing or of different lengths.
  RunOutput(std::string path, hid_t saved, const std::string& checkpoint);
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;
  ~RunOutput();

  void append(const StepRecord& record);
  void snapshot(const BodyState& state, int step, double time);
  // Appends "from step <step>: <changes>" to the /run attribute solver_changes (one line per
  // restart that changed the contact solver's options; the attribute is absent otherwise).
  void note_solver_change(int step, const std::string& changes);
  // A per-contactor field (one value per contactor) into the snapshot of `step`, if that
  // snapshot was taken and has no such field yet.
  void snapshot_field(int step, const std::string& name, std::span<const double> values);
  // One step's measures of the scene, appended to /scene/<name> (the same names at every step).
  void append_measures(std::span<const SceneMeasure> measures);
  // A scene's own measure over the run, as /scene/<name> (1D doubles), replacing one there.
  void scene_series(const std::string& name, const std::vector<double>& values);
  // Writes what is buffered and copies /run, /steps, /snapshots and /scene into `group` (of
  // another open file). Throws Error on failure.
  void save_into(hid_t group);
  // Steps recorded so far (rows of /steps, written or buffered).
  std::size_t rows() const { return rows_written_ + pending_.size(); }
  // Writes what is buffered, closes, renames onto `path`. Throws Error on failure.
  void finish();

  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kRowBlock = 1024;
  static constexpr std::size_t kReasonBytes = 32;
  void flush_rows();
  void flush_measures();
  void remove_temporary_on_failure();
  Hdf5Handle scene_group();  // /scene, created when missing

  std::string path_;
  std::string temporary_;
  Hdf5ErrorSilence silence_;  // declared before the handles: HDF5 stays quiet while they close
  Hdf5Handle file_;
  bool finished_ = false;
  std::vector<StepRecord> pending_;
  std::size_t rows_written_ = 0;
  // The measures' names (from the first step that had any) and their buffered values, one
  // vector per name.
  std::vector<std::string> measure_names_;
  std::vector<std::vector<double>> pending_measures_;
  std::size_t measure_rows_written_ = 0;
};

}  // namespace delassus
