#pragma once
// Contact problems of a run written to fclib files (`-cs_dump_steps a:b:k -cs_dump_prefix P`):
// the problems of steps a, a + k, … ≤ b go to P-<step>.hdf5 with the solution the run used
// (/solution/r, /solution/u = W r + q), so `delassus solve -problem P-<step>.hdf5` reloads them
// and any strategy can re-solve them. A step whose solve fails is written to
// P-failed-<step>.hdf5 (problem only) whether or not it was asked for, so it can be replayed.
// Files are written atomically (problems/files/atomic_write.hpp).

#include "solvers/contact_problem.hpp"

#include <optional>
#include <string>

namespace delassus {

struct StepRange {
  int first = 1;
  int last = 1;
  int stride = 1;
  bool contains(int step) const {
    return step >= first && step <= last && (step - first) % stride == 0;
  }
};

// "a", "a:b" or "a:b:k" with 1 ≤ a ≤ b and k ≥ 1. Throws Error naming `option` and the text.
StepRange parse_step_range(const std::string& text, const std::string& option);

class ProblemDumps {
 public:
  ProblemDumps(std::optional<StepRange> steps, std::string prefix)
      : steps_(steps), prefix_(std::move(prefix)) {}

  // The file name of a dump of `step`.
  std::string path(int step) const;
  std::string failed_path(int step) const;

  // Writes the problem of `step` with its solution r if the step is in the range; returns
  // whether it did.
  bool write_if_wanted(int step, const ContactProblem& problem, Vec impulse) const;
  // Writes the problem of a failed step; returns the file's name.
  std::string write_failed(int step, const ContactProblem& problem) const;

 private:
  std::optional<StepRange> steps_;
  std::string prefix_;
};

}  // namespace delassus
