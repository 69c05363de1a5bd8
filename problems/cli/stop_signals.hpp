#pragma once
// SIGINT and SIGTERM during `delassus run`: remembered, not acted on at once, so that the run
// finishes its step and writes a checkpoint (problems/output/run_recorder.hpp, docs/run.md).

#include <csignal>

namespace delassus {

// While alive, SIGINT and SIGTERM set the pending signal instead of ending the process (or
// running PETSc's handler, which PetscInitialize installed: it prints a traceback and aborts).
// Made after PetscInitialize, so ours is the one that runs; the previous handlers come back
// afterwards. SA_RESETHAND: a second Ctrl-C ends the run at once, as the user then expects.
class StopSignals {
 public:
  StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals();

  // The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none did.
  static int pending();

 private:
  struct sigaction previous_interrupt_ = {}, previous_terminate_ = {};
};

}  // namespace delassus
