// The solver benchmark driver (issue 7): every option set (a strategy and its options) on every
// problem of the chosen problem sets, each solve with a time budget, recorded to two CSV files
// (perf/benchmark_record.hpp) that perf/benchmark_charts.py draws and perf/make_benchmarks.py
// turns into docs/benchmarks.md.
//
//   ./build/perf/delassus_benchmark [-bench_fclib DIR|none] [-bench_dumps DIR|none]
//       [-bench_families all|none|NAME,NAME] [-bench_option_sets all|NAME,NAME]
//       [-bench_tol 1e-8] [-bench_max_time 1] [-bench_max_it 100000] [-bench_repeat 1]
//       [-bench_summary bench-summary.csv] [-bench_history bench-history.csv] [-bench_list]
//
// Problem sets: the fclib files of DIR (default ../shared/data/fclib, relative to the working
// directory; global problems are listed as unreadable and skipped), the fclib files a `delassus
// run … -cs_dump_steps` wrote into a dumps folder (family "dump-<prefix>"), and the generated
// stress families of perf/benchmark_families.hpp. Each problem is solved by each option set
// from r = 0, `-bench_repeat` times, by a fresh ContactSolver: tolerance -bench_tol on the common
// error, at most -bench_max_it iterations and -bench_max_time seconds (ContactSolver::
// set_max_time); an option set may override both (enum counts bases, not iterations).
//
// Option sets are options databases of their own (OptionSetDatabase), so nested solvers (the
// KSP of nsn) are tuned the same way and one set never leaks into another.

#include "perf/benchmark_families.hpp"
#include "perf/benchmark_record.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/options/options.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace delassus;
using namespace delassus::benchmark;

constexpr char kHelp[] =
    "Solver benchmark: option sets x problem sets, time-limited, to a summary and a history CSV.\n"
    "  -bench_fclib DIR|none        fclib files (default ../shared/data/fclib)\n"
    "  -bench_dumps DIR|none        fclib dumps of delassus run -cs_dump_steps (default none)\n"
    "  -bench_families all|none|A,B generated stress families (default all)\n"
    "  -bench_option_sets all|A,B   strategies with options (default all; -bench_list shows them)\n"
    "  -bench_tol T                 tolerance on the common error (default 1e-8)\n"
    "  -bench_max_time S            seconds per solve (default 1)\n"
    "  -bench_max_it N              iterations per solve (default 100000)\n"
    "  -bench_repeat R              solves of each pair (default 1)\n"
    "  -bench_summary FILE          summary CSV (default bench-summary.csv)\n"
    "  -bench_history FILE          error history CSV (default bench-history.csv)\n"
    "  -bench_list                  print the problems and option sets, solve nothing\n";

struct OptionSet {
  std::string name;
  std::string options;  // without prefix, as on a delassus command line
};

// Every strategy, and the options that change a strategy's behaviour most on 2D packings.
const std::vector<OptionSet> kOptionSets = {
    {"nsgs", "-cs_type nsgs"},
    // Packing contacts are numbered bottom up; reverse sweeps carry the load from the top down.
    {"nsgs_reverse", "-cs_type nsgs -cs_nsgs_ordering reverse"},
    {"eg", "-cs_type eg"},
    {"nsn", "-cs_type nsn"},
    {"nsn_fb", "-cs_type nsn -cs_nsn_formulation fb"},
    {"prox", "-cs_type prox"},
    {"vi", "-cs_type vi"},
    {"tao", "-cs_type tao"},
    // Tao's default box form takes Signorini-Coulomb only; the exact LCP form takes every 2D law.
    {"tao_lcp", "-cs_type tao -cs_tao_form lcp"},
    {"lemke", "-cs_type lemke -cs_lemke_max_size 4000"},
    {"enum", "-cs_type enum -cs_max_it 2000000"},
};

double real_option(const char* name, double fallback) {
  const std::optional<std::string> text = string_option(name);
  if (!text) return fallback;
  char* end = nullptr;
  const double value = std::strtod(text->c_str(), &end);
  if (end == text->c_str() || *end != '\0' || !std::isfinite(value) || value <= 0.0)
    throw Error(std::string("option ") + name + ": value '" + *text +
                "' is not allowed; must be a finite number > 0");
  return value;
}

int int_option(const char* name, int fallback) {
  const double value = real_option(name, fallback);
  if (value != std::floor(value) || value > 2e9)
    throw Error(std::string("option ") + name + ": value " + format_number(value) +
                " is not allowed; must be an integer >= 1");
  return static_cast<int>(value);
}

std::vector<OptionSet> chosen_option_sets() {
  const std::string text = string_option("-bench_option_sets").value_or("all");
  if (text == "all") return kOptionSets;
  std::vector<OptionSet> chosen;
  for (const std::string& name : split_list(text)) {
    const auto found = std::find_if(kOptionSets.begin(), kOptionSets.end(),
                                    [&](const OptionSet& set) { return set.name == name; });
    if (found == kOptionSets.end()) {
      std::string known;
      for (const OptionSet& set : kOptionSets) known += (known.empty() ? "" : ", ") + set.name;
      throw Error("option -bench_option_sets: value '" + name +
                  "' is not an option set; known: " + known);
    }
    chosen.push_back(*found);
  }
  return chosen;
}

// The fclib files of `folder` in name order, as problem sources of `family` (for dumps, the
// family is "dump-" and the file's prefix, e.g. dump-packing for packing-40.hdf5).
std::vector<BenchmarkProblemSource> file_sources(const std::string& folder, bool dumps) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(folder))
    throw Error(std::string("option ") + (dumps ? "-bench_dumps" : "-bench_fclib") + ": '" +
                folder + "' is not a folder");
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() == ".hdf5")
      paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  std::vector<BenchmarkProblemSource> sources;
  for (const fs::path& path : paths) {
    const std::string stem = path.stem().string();
    std::string family = "fclib";
    double value = 0.0;
    if (dumps) {
      const std::size_t dash = stem.rfind('-');
      family = "dump-" + stem.substr(0, dash);
      if (dash != std::string::npos) value = std::atof(stem.c_str() + dash + 1);
    }
    sources.push_back(
        {path.filename().string(), family, dumps ? "step" : "", value,
         [file = path.string()] { return BenchmarkProblem{read_fclib_problem(file)}; }});
  }
  return sources;
}

// One options database per option set, holding its options only (not the command line's):
// pushed as the default database for the set's solves (nested KSP/SNES objects created during
// a solve read it too) and popped after, so one set never leaks into another. Not an options
// prefix: a ContactSolver with a prefix reads its strategy's own options under the prefix twice
// (-b1_b1_cs_nsgs_ordering), so -cs_nsgs_ordering would be ignored.
class OptionSetDatabase {
 public:
  explicit OptionSetDatabase(const OptionSet& set) {
    DELASSUS_PETSC(PetscOptionsCreate(&options_));
    DELASSUS_PETSC(PetscOptionsInsertString(options_, set.options.c_str()));
  }
  ~OptionSetDatabase() { PetscOptionsDestroy(&options_); }
  OptionSetDatabase(const OptionSetDatabase&) = delete;
  OptionSetDatabase& operator=(const OptionSetDatabase&) = delete;

  // While alive, the set's database is the default one.
  class Scope {
   public:
    explicit Scope(PetscOptions options) { DELASSUS_PETSC(PetscOptionsPush(options)); }
    ~Scope() { PetscOptionsPop(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
  };
  Scope use() const { return Scope(options_); }

 private:
  PetscOptions options_ = nullptr;
};

bool is_size_refusal(const SolveSummary& summary) {
  return summary.iterations == 0 && summary.message.find(" exceeds -") != std::string::npos;
}

struct Budget {
  double tolerance = 1e-8;
  double max_seconds = 1.0;
  int max_iterations = 100000;
};

SummaryRow solve_one(const BenchmarkProblemSource& source, const BenchmarkProblem& loaded,
                     const OptionSet& set, const OptionSetDatabase& database, int repeat,
                     const Budget& budget, std::vector<HistorySample>* history) {
  const ContactProblem& problem = loaded.problem;
  SummaryRow row;
  row.problem = source.name;
  row.family = source.family;
  row.parameter = source.parameter;
  row.value = source.value;
  row.dimension = problem.dimension();
  row.contacts = static_cast<int>(problem.contacts());
  row.unknowns = static_cast<int>(problem.size());
  row.dofs = loaded.dofs;
  row.option_set = set.name;
  row.options = set.options;
  row.repeat = repeat;
  row.tolerance = budget.tolerance;

  const auto scope = database.use();
  ContactSolver solver;
  solver.set_tolerance(budget.tolerance);
  solver.set_max_iterations(budget.max_iterations);
  solver.set_max_time(budget.max_seconds);
  solver.set_from_options();
  row.strategy = solver.type();
  HistoryRecorder recorder;
  solver.set_monitor_callback(
      [&recorder](int iteration, double error) { recorder.record(iteration, error); });
  OwnedVec impulse = create_impulse_vector(problem);
  recorder.start();
  try {
    const SolveSummary summary = solver.solve(problem, impulse);
    row.reason = is_size_refusal(summary) ? "refused" : std::string(to_string(summary.reason));
    row.iterations = summary.iterations;
    row.seconds = summary.seconds;
    row.error = summary.error;
    row.message = summary.message;
  } catch (const Error& error) {
    // A strategy that cannot take this problem says so before iterating (no LCP form, …); one
    // that throws after it has measured an error broke down on the way.
    *history = recorder.finish();
    row.reason = history->empty() ? "refused" : "thrown";
    row.error = std::nan("");
    row.seconds = std::nan("");
    row.message = error.what();
    return row;
  }
  *history = recorder.finish();
  return row;
}

int run_benchmark() {
  std::vector<BenchmarkProblemSource> sources;
  const std::string fclib = string_option("-bench_fclib").value_or("../shared/data/fclib");
  if (fclib != "none") sources = file_sources(fclib, false);
  const std::string dumps = string_option("-bench_dumps").value_or("none");
  if (dumps != "none")
    for (auto& source : file_sources(dumps, true)) sources.push_back(std::move(source));
  const std::string families = string_option("-bench_families").value_or("all");
  if (families != "none")
    for (auto& source :
         generated_families(families == "all" ? std::vector<std::string>{} : split_list(families)))
      sources.push_back(std::move(source));
  const std::vector<OptionSet> sets = chosen_option_sets();

  if (flag_option("-bench_list")) {
    for (const auto& source : sources)
      std::printf("problem %s family %s\n", source.name.c_str(), source.family.c_str());
    for (const auto& set : sets)
      std::printf("option set %s: %s\n", set.name.c_str(), set.options.c_str());
    return 0;
  }
  Budget budget;
  budget.tolerance = real_option("-bench_tol", budget.tolerance);
  budget.max_seconds = real_option("-bench_max_time", budget.max_seconds);
  budget.max_iterations = int_option("-bench_max_it", budget.max_iterations);
  const int repeats = int_option("-bench_repeat", 1);
  std::vector<std::unique_ptr<OptionSetDatabase>> databases;
  for (const OptionSet& set : sets) databases.push_back(std::make_unique<OptionSetDatabase>(set));

  CsvWriter summary(string_option("-bench_summary").value_or("bench-summary.csv"),
                    summary_header());
  CsvWriter history(string_option("-bench_history").value_or("bench-history.csv"),
                    history_header());
  int solves = 0, converged = 0;
  for (const BenchmarkProblemSource& source : sources) {
    std::optional<BenchmarkProblem> loaded;
    try {
      loaded.emplace(source.build());
      loaded->problem.validate();
    } catch (const Error& unreadable) {
      SummaryRow row;
      row.problem = source.name;
      row.family = source.family;
      row.reason = "unreadable";
      row.message = unreadable.what();
      write_summary_row(summary, row);
      std::fprintf(stderr, "benchmark: skipped %s: %s\n", source.name.c_str(), unreadable.what());
      continue;
    }
    for (std::size_t k = 0; k < sets.size(); ++k)
      for (int repeat = 0; repeat < repeats; ++repeat) {
        std::vector<HistorySample> samples;
        const SummaryRow row =
            solve_one(source, *loaded, sets[k], *databases[k], repeat, budget, &samples);
        write_summary_row(summary, row);
        write_history(history, row, samples);
        ++solves;
        converged += row.reason == "CONVERGED_ERROR_TOL";
        std::printf("%-40s %-13s %-22s it %7d  %9.4f s  error %.3e\n", source.name.c_str(),
                    row.option_set.c_str(), row.reason.c_str(), row.iterations, row.seconds,
                    row.error);
        std::fflush(stdout);
      }
    summary.flush();
    history.flush();
  }
  std::printf("benchmark: %zu problems, %d solves, %d converged\n", sources.size(), solves,
              converged);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, kHelp) != 0) return 1;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  int status = 1;
  try {
    status = run_benchmark();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "delassus_benchmark: error: %s\n", error.what());
    status = 1;
  }
  PetscPopErrorHandler();
  PetscFinalize();
  return status;
}
