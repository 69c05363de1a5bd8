#pragma once
// What a contact solve returns (after Ceres' Solver::Summary): why it stopped, whether the
// answer may be used, counts, time, the common error and its history.

#include <string>
#include <string_view>
#include <vector>

namespace delassus {

enum class ConvergedReason {
  converged_error_tol,     // common error ≤ tolerance
  diverged_max_it,         // iteration budget spent with the error above tolerance
  diverged_max_time,       // time budget (-cs_max_time) spent with the error above tolerance
  diverged_nan,            // NaN or Inf in the iterate
  diverged_local_solve,    // a one-contact solve failed and the strategy could not go on
  diverged_false_success,  // the strategy said converged, the common error says no
  diverged_breakdown,      // the strategy could not continue (singular system, …)
};

// PETSc-style name, e.g. CONVERGED_ERROR_TOL.
std::string_view to_string(ConvergedReason reason);
inline bool is_converged(ConvergedReason reason) {
  return reason == ConvergedReason::converged_error_tol;
}

struct ErrorSample {
  int iteration;
  double seconds;
  double error;
};

struct SolveSummary {
  std::string strategy;
  ConvergedReason reason = ConvergedReason::diverged_breakdown;
  std::string message;  // why it stopped, in words
  int iterations = 0;
  double seconds = 0.0;
  double error = 0.0;  // the common error of the returned iterate, computed by the framework
  double tolerance = 0.0;
  std::vector<ErrorSample> history;
  // With -cs_fallback: the brief report of every attempt, first to last (empty otherwise).
  std::vector<std::string> attempts;

  bool converged() const { return is_converged(reason); }
  // The answer may be used as a solution only when the solve converged.
  bool usable() const { return converged(); }
  // "solver=nsgs reason=CONVERGED_ERROR_TOL iterations=766 time_s=0.0123 error=9.8e-09"
  std::string brief_report() const;
};

}  // namespace delassus
