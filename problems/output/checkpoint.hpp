#pragma once
// Checkpoints of `delassus run` (-checkpoint FILE, -restart FILE; docs/run.md "Checkpoint and
// restart"): one HDF5 file holding everything a continued run needs to compute exactly what
// the uninterrupted run computes, and the output written so far:
//   /checkpoint            attributes format ("delassus-checkpoint-2"), scene, command (the
//                          options of the run, as one line), steps, time, next_contact_id
//   /checkpoint/bodies     positions (bodies × 2), angles, velocities (bodies × 3), imposed
//                          (bodies × 3), kinds (bodies × 3: 0 free, 1 blocked, 2 imposed
//                          velocity, 3 imposed force), gravity (2); masses and inertias, to
//                          check that the scene rebuilt from the options is the same
//   /checkpoint/contactors radii, bodies (the same check)
//   /checkpoint/contacts   one row per persistent contact, in the set's order: against_wall, a,
//                          b, image, id, age, impulses (contacts × 2), internal (contacts ×
//                          kMaxInternalVariables: the internal variables, whose meaning the
//                          behaviour of the contact's pair documents, assembly/pair_behaviour.hpp)
//   /output                a copy of the run's -output file so far (problems/output/run_output.hpp)
// It is written under a temporary name and renamed when complete (problems/files/atomic_write.hpp),
// so FILE is always the previous checkpoint or the whole new one.
//
// Reading validates before anything is used: the format, every group and dataset, dimensions
// against the counts of the file and the scene rebuilt from the options, sizes against the
// file's size (before allocating), finite values, contact keys naming existing contactors. A
// malformed checkpoint is an Error naming the file and what is wrong; so is one of the previous
// format, delassus-checkpoint-1 (a bond's variables in five named datasets), which is not read.

#include "assembly/moreau_jean.hpp"
#include "problems/files/hdf5_file.hpp"
#include "problems/output/run_output.hpp"

#include <string>
#include <vector>

namespace delassus {

class CheckpointReader;

// Writes the checkpoint of `stepper` (and of `output`, when the run writes one) at `path`.
// Throws Error naming `path` when it cannot.
void write_checkpoint(const std::string& path, const std::string& scene, const std::string& command,
                      const MoreauJeanStepper& stepper, RunOutput* output);

// An open, validated checkpoint file.
class Checkpoint {
 public:
  // Opens and validates `path` (format, groups, datasets, counts, sizes, finite values). Throws
  // Error naming it.
  explicit Checkpoint(std::string path);

  const std::string& path() const { return path_; }
  const std::string& scene() const { return scene_; }
  const std::string& command() const { return command_; }
  int steps() const { return snapshot_.steps; }

  // Refuses (Error naming the option and both values) when `command`, the restarted run's
  // options, differs from the checkpoint's in anything but what may change on a restart:
  // -steps (which must exceed the checkpoint's step, unless 0), -restart, -checkpoint*,
  // -output*, -cs_dump_*, -help, -log_view, -wear_figures and monitors / views; with
  // `other_solver` (-restart_other_solver) the contact solver's -cs_* options too, and then
  // returns those that differ ("-cs_tol '1e-6' (checkpoint: not given)"), for the run to say so.
  std::vector<std::string> check_options(const std::string& scene, const std::string& command,
                                         int steps, bool other_solver) const;

  // The stepper's state, after checking that `stepper` (built from the options) has the same
  // bodies (masses, inertias), contactors (radii, owners) and walls as the checkpoint's (Error
  // saying what differs; the caller names the file).
  const StepperSnapshot& snapshot_for(const MoreauJeanStepper& stepper) const;

  // The /output group, or nothing when the checkpointed run had no -output.
  bool has_output() const { return has_output_; }
  hid_t output_group() const { return output_.get(); }

 private:
  void read_header(const CheckpointReader& read);  // /checkpoint's attributes
  void read_bodies(const CheckpointReader& read);  // /checkpoint/bodies

  std::string path_;
  Hdf5ErrorSilence silence_;
  Hdf5Handle file_;
  Hdf5Handle output_;
  bool has_output_ = false;
  std::string scene_, command_;
  long long walls_ = 0;
  std::vector<double> masses_, inertias_, radii_;
  std::vector<long long> owners_;
  StepperSnapshot snapshot_;
};

}  // namespace delassus
