// Our strategies and Siconos numerics 4.4 side by side on every fclib problem (issue 7, part 3):
// per problem and strategy family, the median time of `-runs` solves in this one invocation,
// with every answer — ours and Siconos' — scored by our common error.
//
//   ./build-peer/perf/delassus_peer_table [-data ../shared/data/fclib] [-tol 1e-8] [-runs 3]
//       [-max_time 20] [-max_it 100000] [-newton_max_it 200] [-tighten 3] [-csv FILE]
//       [-cs_<type>_... options of our strategies]
//
// Families (ours vs Siconos): 2D nsgs vs fc2d_nsgs, pivoting lemke vs fc2d_lemke, newton nsn
// and prox (no fc2d counterpart); 3D nsgs vs fc3d_nsgs, newton nsn vs fc3d_nsn_ac, prox vs
// fc3d_prox. A "best" row per problem compares our fastest converged strategy with Siconos'
// fastest answer that our error accepts.
//
// Equal accuracy: the comparison means something only when both answers reach -tol in OUR
// error. Siconos measures its own error (and its 4.4 fc2d Lemke reports success at any error);
// when Siconos says it converged but our error of its answer is above -tol, its tolerance is
// lowered (by 10 at least, or by the factor between our error and its own) and it is run
// again, at most -tighten times; the tolerance of the runs reported is in siconos_tol.
//
// Budgets: ours -max_time seconds and -max_it iterations per solve; Siconos has no time limit,
// so its sweeps/pivots are bounded by -max_it and its Newton steps (fc3d_nsn_ac, fc3d_prox
// outer iterations) by -newton_max_it. A first run slower than -max_time is not repeated.
// Times are wall seconds of the solve call alone (Siconos: its driver call; the conversion of
// W, q, μ to its structures is measured apart and reported as siconos_conversion_s).

#include "perf/siconos_peer.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/options/options.hpp"
#include "solvers/common_error.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <petscsys.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace delassus;
using Clock = std::chrono::steady_clock;

constexpr char kHelp[] =
    "Our strategies and Siconos numerics 4.4 on every fclib problem, median of -runs solves.\n"
    "  -data DIR          fclib files (default <source>/../shared/data/fclib)\n"
    "  -tol T             tolerance on our common error, ours and Siconos' (default 1e-8)\n"
    "  -runs N            solves per entry, median time (default 3)\n"
    "  -max_time S        our time budget per solve; a first run slower is not repeated (20)\n"
    "  -max_it N          sweeps / pivots of both (default 100000)\n"
    "  -newton_max_it N   Newton steps of fc3d_nsn_ac and fc3d_prox (default 200)\n"
    "  -tighten K         times Siconos' tolerance may be lowered to reach -tol (default 3)\n"
    "  -csv FILE          also write the table as CSV\n";

struct Settings {
  std::string data_dir;
  double tolerance = 1e-8;
  int runs = 3;
  double max_time = 20.0;
  int max_iterations = 100000;
  int newton_max_iterations = 200;
  int tighten = 3;
  std::string csv_path;
};

struct Family {
  const char* name;
  const char* ours;     // our strategy, or nullptr
  const char* siconos;  // Siconos solver, or nullptr
};

constexpr Family kFamilies2d[] = {{"nsgs", "nsgs", "fc2d_nsgs"},
                                  {"pivoting", "lemke", "fc2d_lemke"},
                                  {"newton", "nsn", nullptr},
                                  {"prox", "prox", nullptr}};
constexpr Family kFamilies3d[] = {
    {"nsgs", "nsgs", "fc3d_nsgs"}, {"newton", "nsn", "fc3d_nsn_ac"}, {"prox", "prox", "fc3d_prox"}};

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct OursResult {
  bool ran = false;
  std::string strategy;
  double median_seconds = 0.0;
  double error = 0.0;
  std::string reason;  // our reason, or "refused: …"
  int iterations = 0;
  int runs = 0;
  bool converged = false;
};

struct SiconosResult {
  bool ran = false;
  std::string solver;
  double tolerance = 0.0;  // the tolerance it was given on the runs reported
  double median_seconds = 0.0;
  double conversion_seconds = 0.0;
  int info = -1;
  double own_error = 0.0;
  double our_error = 0.0;
  int iterations = 0;
  int runs = 0;
  std::string refused;       // the Error message when it could not run
  std::string false_claims;  // tolerances at which it said converged and our error said no
  bool converged = false;    // by OUR error
};

std::string format(double value, const char* pattern = "%.4g") {
  if (std::isnan(value)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

OursResult run_ours(const ContactProblem& problem, const std::string& strategy,
                    const Settings& settings) {
  OursResult result;
  result.ran = true;
  result.strategy = strategy;
  std::vector<double> times;
  try {
    for (int run = 0; run < settings.runs; ++run) {
      ContactSolver solver;
      solver.set_type(strategy);
      solver.set_tolerance(settings.tolerance);
      solver.set_max_iterations(settings.max_iterations);
      solver.set_max_time(settings.max_time);
      solver.set_from_options();  // -cs_<type>_… options; -cs_type is refused in main
      OwnedVec impulse = create_impulse_vector(problem);
      const auto start = Clock::now();
      const SolveSummary summary = solver.solve(problem, impulse);
      times.push_back(seconds_since(start));
      result.error = summary.error;
      result.reason = std::string(to_string(summary.reason));
      result.iterations = summary.iterations;
      result.converged = summary.converged();
      if (times.back() > settings.max_time) break;
    }
  } catch (const Error& error) {
    result.reason = std::string("refused: ") + error.what();
    result.converged = false;
  }
  result.runs = static_cast<int>(times.size());
  result.median_seconds = median(times);
  return result;
}

double our_error_of(const ContactProblem& problem, const std::vector<double>& impulse) {
  OwnedVec r = vector_from_values(impulse, problem.dimension());
  OwnedVec u = create_impulse_vector(problem);
  return common_error(problem, r, u).error;
}

SiconosResult run_siconos(const ContactProblem& problem, const std::string& solver,
                          const Settings& settings) {
  SiconosResult result;
  result.ran = true;
  result.solver = solver;
  const bool newton = solver == "fc3d_nsn_ac" || solver == "fc3d_prox";
  const int budget = newton ? settings.newton_max_iterations : settings.max_iterations;
  try {
    double tolerance = settings.tolerance;
    for (int attempt = 0;; ++attempt) {
      std::vector<double> times, conversions;
      for (int run = 0; run < settings.runs; ++run) {
        const peer::PeerRun answer = peer::solve_with_siconos(problem, solver, tolerance, budget);
        times.push_back(answer.seconds);
        conversions.push_back(answer.conversion_seconds);
        result.info = answer.siconos_info;
        result.own_error = answer.siconos_error;
        result.iterations = answer.iterations;
        result.our_error = our_error_of(problem, answer.impulse);
        if (answer.seconds > settings.max_time) break;
      }
      result.tolerance = tolerance;
      result.runs = static_cast<int>(times.size());
      result.median_seconds = median(times);
      result.conversion_seconds = median(conversions);
      result.converged = std::isfinite(result.our_error) && result.our_error <= settings.tolerance;
      if (!result.converged && result.info == 0)
        result.false_claims += std::string(result.false_claims.empty() ? "" : "; ") + "tol " +
                               format(tolerance, "%.0e") + ": our error " +
                               format(result.our_error, "%.3e");
      // Only an answer Siconos believes converged is worth a tighter tolerance; one that
      // spent its budget would only spend it again. Its own error and ours may differ by many
      // orders (fc2d's error is not relative: on a problem with ‖q‖ ≈ 4e-18 they differ by
      // 1e17), so the next tolerance scales its own error by the factor still missing.
      if (result.converged || result.info != 0 || attempt >= settings.tighten) break;
      if (!(result.own_error > 0.0) || !std::isfinite(result.our_error)) break;
      tolerance = std::min(tolerance / 10.0,
                           0.5 * result.own_error * settings.tolerance / result.our_error);
    }
  } catch (const Error& error) {
    result.refused = error.what();
  }
  return result;
}

// ours / theirs only at equal accuracy (both ≤ tol in our error); otherwise who failed.
std::string ratio_text(const OursResult& ours, const SiconosResult& theirs) {
  if (!ours.ran || !theirs.ran) return "";
  if (!theirs.refused.empty()) return "siconos refused";
  if (ours.converged && theirs.converged)
    return format(ours.median_seconds / theirs.median_seconds, "%.3g");
  if (!ours.converged && !theirs.converged) return "both failed";
  return ours.converged ? "siconos failed" : "ours failed";
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

struct Row {
  std::string problem;
  int dimension = 0;
  long long contacts = 0;
  std::string family;
  OursResult ours;
  SiconosResult theirs;
};

constexpr const char* kColumns =
    "problem,dimension,contacts,family,our_strategy,our_runs,our_median_s,our_error,our_reason,"
    "our_iterations,siconos_solver,siconos_tol,siconos_runs,siconos_median_s,"
    "siconos_conversion_s,siconos_info,siconos_own_error,siconos_our_error,siconos_iterations,"
    "ratio_ours_over_siconos,siconos_false_claims";

std::string csv_line(const Row& row) {
  const OursResult& o = row.ours;
  const SiconosResult& s = row.theirs;
  std::vector<std::string> fields = {row.problem, std::to_string(row.dimension),
                                     std::to_string(row.contacts), row.family};
  if (o.ran)
    fields.insert(fields.end(), {o.strategy, std::to_string(o.runs), format(o.median_seconds),
                                 format(o.error, "%.3e"), o.reason, std::to_string(o.iterations)});
  else
    fields.insert(fields.end(), {"", "", "", "", "", ""});
  if (s.ran && s.refused.empty())
    fields.insert(fields.end(), {s.solver, format(s.tolerance, "%.0e"), std::to_string(s.runs),
                                 format(s.median_seconds), format(s.conversion_seconds),
                                 std::to_string(s.info), format(s.own_error, "%.3e"),
                                 format(s.our_error, "%.3e"), std::to_string(s.iterations)});
  else if (s.ran)
    fields.insert(fields.end(), {s.solver, "", "", "", "", "",
                                 std::string("refused: ").append(s.refused), "", ""});
  else
    fields.insert(fields.end(), {"", "", "", "", "", "", "", "", ""});
  fields.push_back(ratio_text(o, s));
  fields.push_back(s.false_claims);
  std::string line;
  for (const auto& field : fields) {
    if (!line.empty()) line += ',';
    line += csv_field(field);
  }
  return line;
}

// The fastest converged entry of each side (by our error), for the "best" row.
Row best_row(const std::vector<Row>& rows) {
  Row best = rows.front();
  best.family = "best";
  best.ours = OursResult{};
  best.theirs = SiconosResult{};
  for (const Row& row : rows) {
    if (row.ours.converged &&
        (!best.ours.converged || row.ours.median_seconds < best.ours.median_seconds))
      best.ours = row.ours;
    if (row.theirs.converged &&
        (!best.theirs.converged || row.theirs.median_seconds < best.theirs.median_seconds))
      best.theirs = row.theirs;
  }
  // A side with no converged entry is still "ran" so that the ratio says which failed.
  best.ours.ran = best.theirs.ran = true;
  if (!best.ours.converged) best.ours.strategy = "none converged";
  if (!best.theirs.converged) best.theirs.solver = "none converged";
  return best;
}

Settings read_settings() {
  Settings settings;
  settings.data_dir = std::string(DELASSUS_SOURCE_DIR) + "/../shared/data/fclib";
  if (auto data = string_option("-data")) settings.data_dir = *data;
  if (auto csv = string_option("-csv")) settings.csv_path = *csv;
  PetscReal tolerance = settings.tolerance, max_time = settings.max_time;
  PetscInt runs = settings.runs, max_it = settings.max_iterations,
           newton_max_it = settings.newton_max_iterations, tighten = settings.tighten;
  DELASSUS_PETSC(PetscOptionsGetReal(nullptr, nullptr, "-tol", &tolerance, nullptr));
  DELASSUS_PETSC(PetscOptionsGetReal(nullptr, nullptr, "-max_time", &max_time, nullptr));
  DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-runs", &runs, nullptr));
  DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-max_it", &max_it, nullptr));
  DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-newton_max_it", &newton_max_it, nullptr));
  DELASSUS_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-tighten", &tighten, nullptr));
  if (!(tolerance > 0.0))
    throw Error("option -tol: value " + format(tolerance) + " is not allowed; must be > 0");
  if (!(max_time > 0.0))
    throw Error("option -max_time: value " + format(max_time) + " is not allowed; must be > 0");
  if (runs < 1)
    throw Error("option -runs: value " + std::to_string(runs) + " is not allowed; must be >= 1");
  if (max_it < 1 || newton_max_it < 1)
    throw Error("options -max_it / -newton_max_it: values " + std::to_string(max_it) + " / " +
                std::to_string(newton_max_it) + " are not allowed; must be >= 1");
  if (tighten < 0)
    throw Error("option -tighten: value " + std::to_string(tighten) +
                " is not allowed; must be >= 0");
  if (flag_option("-cs_type"))
    throw Error("option -cs_type is not allowed: the table runs every family's strategy itself");
  settings.tolerance = tolerance;
  settings.max_time = max_time;
  settings.runs = static_cast<int>(runs);
  settings.max_iterations = static_cast<int>(max_it);
  settings.newton_max_iterations = static_cast<int>(newton_max_it);
  settings.tighten = static_cast<int>(tighten);
  return settings;
}

int run_table() {
  const Settings settings = read_settings();
  // Our Lemke's dense guard (default 1000 unknowns) would refuse fc2d_granularflowonwall's
  // LCP of 2001; Siconos' Lemke has no such guard, so ours gets room too, unless set.
  if (!flag_option("-cs_lemke_max_size"))
    DELASSUS_PETSC(PetscOptionsSetValue(nullptr, "-cs_lemke_max_size", "4000"));

  namespace fs = std::filesystem;
  if (!fs::is_directory(settings.data_dir))
    throw Error("option -data: '" + settings.data_dir + "' is not a directory of fclib files");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(settings.data_dir))
    if (entry.path().extension() == ".hdf5") files.push_back(entry.path());
  std::sort(files.begin(), files.end());

  std::vector<std::string> lines = {kColumns};
  std::printf("%s\n", kColumns);
  std::fflush(stdout);
  for (const fs::path& file : files) {
    std::optional<ContactProblem> problem;
    try {
      problem.emplace(read_fclib_problem(file.string()));
    } catch (const Error& error) {
      // Global problems (Box_Stacks) have no W: refused by design, said on stderr.
      std::fprintf(stderr, "skipped %s: %s\n", file.filename().c_str(), error.what());
      continue;
    }
    std::vector<Row> rows;
    const bool planar = problem->dimension() == 2;
    const auto families = planar
                              ? std::vector<Family>(std::begin(kFamilies2d), std::end(kFamilies2d))
                              : std::vector<Family>(std::begin(kFamilies3d), std::end(kFamilies3d));
    for (const Family& family : families) {
      Row row;
      row.problem = file.filename().string();
      row.dimension = problem->dimension();
      row.contacts = static_cast<long long>(problem->contacts());
      row.family = family.name;
      if (family.ours) row.ours = run_ours(*problem, family.ours, settings);
      if (family.siconos) row.theirs = run_siconos(*problem, family.siconos, settings);
      rows.push_back(row);
      lines.push_back(csv_line(row));
      std::printf("%s\n", lines.back().c_str());
      std::fflush(stdout);
    }
    lines.push_back(csv_line(best_row(rows)));
    std::printf("%s\n", lines.back().c_str());
    std::fflush(stdout);
  }
  if (!settings.csv_path.empty()) {
    std::ofstream csv(settings.csv_path);
    for (const auto& line : lines) csv << line << '\n';
    if (!csv) throw Error("option -csv: could not write '" + settings.csv_path + "'");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, kHelp) != 0) return 1;
  int status = 0;
  try {
    if (!flag_option("-help") && !flag_option("-h")) status = run_table();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "delassus_peer_table: error: %s\n", error.what());
    status = 1;
  }
  if (PetscFinalize() != 0) return 1;
  return status;
}
