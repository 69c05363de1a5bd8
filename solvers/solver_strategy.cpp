#include "solvers/solver_strategy.hpp"

namespace delassus {

SolveContext::SolveContext(const ContactProblem& problem, double tolerance, int max_iterations,
                           double max_seconds, std::function<void(int, double)> monitor)
    : problem_(problem),
      tolerance_(tolerance),
      max_iterations_(max_iterations),
      max_seconds_(max_seconds),
      monitor_(std::move(monitor)),
      start_(std::chrono::steady_clock::now()),
      velocity_(create_impulse_vector(problem)) {}

double SolveContext::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double SolveContext::measure_error(Vec impulse, int iteration) {
  const double error = common_error(problem_, impulse, velocity_).error;
  history_.push_back({iteration, seconds(), error});
  if (monitor_) monitor_(iteration, error);
  return error;
}

std::string SolverStrategy::option_name(const char* name) const {
  return "-" + options_prefix_ + std::string(type()) + "_" + name;
}

}  // namespace delassus
