#include "perf/benchmark_record.hpp"

#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>

namespace delassus::benchmark {

void HistoryRecorder::start() {
  start_ = std::chrono::steady_clock::now();
  kept_.clear();
  last_kept_ = true;
}

void HistoryRecorder::record(int iteration, double error) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  last_ = {iteration, seconds, error};
  const bool keep = kept_.empty() || !(error <= 1.25 * kept_.back().error) ||
                    !(error >= 0.8 * kept_.back().error) || seconds >= 1.1 * kept_.back().seconds;
  if (keep) kept_.push_back(last_);
  last_kept_ = keep;
}

std::vector<HistorySample> HistoryRecorder::finish() {
  if (!last_kept_) kept_.push_back(last_);
  last_kept_ = true;
  return std::move(kept_);
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), out_(path) {
  if (!out_) throw Error("file " + path + ": cannot be opened for writing");
  write_row(header);
}

void CsvWriter::write_row(const std::vector<std::string>& fields) {
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out_ << ',';
    const std::string& field = fields[k];
    if (field.find_first_of(",\"\n") == std::string::npos) {
      out_ << field;
      continue;
    }
    out_ << '"';
    for (const char c : field) out_ << (c == '"' ? "\"\"" : std::string(1, c == '\n' ? ' ' : c));
    out_ << '"';
  }
  out_ << '\n';
  if (!out_) throw Error("file " + path_ + ": write failed");
}

void CsvWriter::flush() {
  out_.flush();
  if (!out_) throw Error("file " + path_ + ": write failed");
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::vector<std::string> summary_header() {
  return {"problem",  "family",     "parameter",  "value",    "dimension", "contacts",
          "unknowns", "dofs",       "option_set", "strategy", "options",   "repeat",
          "reason",   "iterations", "seconds",    "error",    "tolerance", "message"};
}

std::vector<std::string> history_header() {
  return {"problem", "option_set", "repeat", "iteration", "seconds", "error"};
}

void write_summary_row(CsvWriter& summary, const SummaryRow& row) {
  summary.write_row({row.problem, row.family, row.parameter, format_number(row.value),
                     std::to_string(row.dimension), std::to_string(row.contacts),
                     std::to_string(row.unknowns), std::to_string(row.dofs), row.option_set,
                     row.strategy, row.options, std::to_string(row.repeat), row.reason,
                     std::to_string(row.iterations), format_number(row.seconds),
                     format_number(row.error), format_number(row.tolerance), row.message});
}

void write_history(CsvWriter& history, const SummaryRow& row,
                   const std::vector<HistorySample>& samples) {
  for (const HistorySample& sample : samples)
    history.write_row({row.problem, row.option_set, std::to_string(row.repeat),
                       std::to_string(sample.iteration), format_number(sample.seconds),
                       format_number(sample.error)});
}

}  // namespace delassus::benchmark
