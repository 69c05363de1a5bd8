#pragma once
// The benchmark driver's records: one summary row per solve and the error history of each solve
// against time, written as two CSV files (perf/benchmark.cpp; read by perf/benchmark_charts.py).
//
// Summary columns: problem, family, parameter, value, dimension, contacts, unknowns, dofs,
// option_set, strategy, options, repeat, reason, iterations, seconds, error, tolerance, message.
// `reason` is the solver's (CONVERGED_ERROR_TOL, DIVERGED_…), "refused" when the strategy
// cannot take the problem (it threw before measuring any error, or a size guard stopped it
// before any iteration), or "thrown" when it threw an Error after it had started iterating.
// History columns: problem, option_set, repeat, iteration, seconds, error — the framework's
// error at each measurement, thinned (HistoryRecorder) so a 100 000-sweep solve stays small.

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

namespace delassus::benchmark {

struct SummaryRow {
  std::string problem, family, parameter;
  double value = 0.0;
  int dimension = 0, contacts = 0, unknowns = 0, dofs = 0;
  std::string option_set, strategy, options;
  int repeat = 0;
  std::string reason;
  int iterations = 0;
  double seconds = 0.0, error = 0.0, tolerance = 0.0;
  std::string message;
};

struct HistorySample {
  int iteration;
  double seconds;  // since the solve started
  double error;
};

// Keeps a sample when the error has moved by a factor 1.25 either way or the time by 10 % since
// the last kept one, and always the first and last: a log–log curve loses nothing visible.
class HistoryRecorder {
 public:
  void start();
  void record(int iteration, double error);
  // The kept samples, with the last one seen appended if it was thinned away.
  std::vector<HistorySample> finish();

 private:
  std::chrono::steady_clock::time_point start_;
  std::vector<HistorySample> kept_;
  HistorySample last_{0, 0.0, 0.0};
  bool last_kept_ = true;
};

// A CSV file with a header row; fields with commas, quotes or newlines are quoted. Throws Error
// naming the file if it cannot be opened or written.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void write_row(const std::vector<std::string>& fields);
  void flush();

 private:
  std::string path_;
  std::ofstream out_;
};

// %.6g, with NaN and infinities spelled as Python reads them.
std::string format_number(double value);

void write_summary_row(CsvWriter& summary, const SummaryRow& row);
void write_history(CsvWriter& history, const SummaryRow& row,
                   const std::vector<HistorySample>& samples);

std::vector<std::string> summary_header();
std::vector<std::string> history_header();

}  // namespace delassus::benchmark
