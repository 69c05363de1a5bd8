#include "problems/output/problem_dumps.hpp"

#include "problems/files/fclib_file.hpp"
#include "solvers/error.hpp"

#include <charconv>
#include <vector>

namespace delassus {

namespace {

bool parse_int(const std::string& text, int& value) {
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && stop == end && !text.empty();
}

}  // namespace

StepRange parse_step_range(const std::string& text, const std::string& option) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == ':')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  StepRange range;
  const auto refuse = [&]() -> StepRange {
    throw Error("option " + option + ": value '" + text +
                "' is not allowed; must be FIRST, FIRST:LAST or FIRST:LAST:STRIDE with integers "
                "1 <= FIRST <= LAST and STRIDE >= 1");
  };
  if (parts.size() > 3 || !parse_int(parts[0], range.first)) return refuse();
  range.last = range.first;
  if (parts.size() >= 2 && !parse_int(parts[1], range.last)) return refuse();
  if (parts.size() == 3 && !parse_int(parts[2], range.stride)) return refuse();
  if (range.first < 1 || range.last < range.first || range.stride < 1) return refuse();
  return range;
}

std::string ProblemDumps::path(int step) const {
  return prefix_ + "-" + std::to_string(step) + ".hdf5";
}

std::string ProblemDumps::failed_path(int step) const {
  return prefix_ + "-failed-" + std::to_string(step) + ".hdf5";
}

bool ProblemDumps::write_if_wanted(int step, const ContactProblem& problem, Vec impulse) const {
  if (!steps_ || !steps_->contains(step)) return false;
  const FclibSolution solution = fclib_solution(problem, impulse);
  write_fclib_problem(path(step), problem, &solution);
  return true;
}

std::string ProblemDumps::write_failed(int step, const ContactProblem& problem) const {
  const std::string file = failed_path(step);
  write_fclib_problem(file, problem);
  return file;
}

}  // namespace delassus
