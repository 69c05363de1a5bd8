#include "solvers/solve_summary.hpp"

#include <cstdio>

namespace delassus {

std::string_view to_string(ConvergedReason reason) {
  switch (reason) {
    case ConvergedReason::converged_error_tol:
      return "CONVERGED_ERROR_TOL";
    case ConvergedReason::diverged_max_it:
      return "DIVERGED_MAX_IT";
    case ConvergedReason::diverged_max_time:
      return "DIVERGED_MAX_TIME";
    case ConvergedReason::diverged_nan:
      return "DIVERGED_NAN";
    case ConvergedReason::diverged_local_solve:
      return "DIVERGED_LOCAL_SOLVE";
    case ConvergedReason::diverged_false_success:
      return "DIVERGED_FALSE_SUCCESS";
    case ConvergedReason::diverged_breakdown:
      return "DIVERGED_BREAKDOWN";
  }
  return "UNKNOWN";
}

std::string SolveSummary::brief_report() const {
  char text[256];
  std::snprintf(text, sizeof text, "solver=%s reason=%s iterations=%d time_s=%.4g error=%.3e",
                strategy.c_str(), std::string(to_string(reason)).c_str(), iterations, seconds,
                error);
  return text;
}

}  // namespace delassus
