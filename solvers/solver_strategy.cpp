#include "solvers/solver_strategy.hpp"

#include "solvers/error.hpp"

namespace delassus {

SolveContext::SolveContext(std::function<double(Vec)> error_measure, double tolerance,
                           int max_iterations, double max_seconds,
                           std::function<void(int, double)> monitor)
    : error_measure_(std::move(error_measure)),
      tolerance_(tolerance),
      max_iterations_(max_iterations),
      max_seconds_(max_seconds),
      monitor_(std::move(monitor)),
      start_(std::chrono::steady_clock::now()) {}

double SolveContext::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double SolveContext::measure_error(Vec iterate, int iteration) {
  const double error = error_measure_(iterate);
  history_.push_back({iteration, seconds(), error});
  if (monitor_) monitor_(iteration, error);
  return error;
}

StrategyOutcome SolverStrategy::solve_lcp(const LcpProblem&, Vec, SolveContext&) {
  throw Error("strategy " + std::string(type()) + " cannot solve a linear complementarity problem");
}

std::string SolverStrategy::option_name(const char* name) const {
  return "-" + options_prefix_ + std::string(type()) + "_" + name;
}

}  // namespace delassus
