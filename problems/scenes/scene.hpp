#pragma once
// A scene of `delassus run -scene NAME`: what the run command needs of it, so that it knows no
// scene by name. A scene owns its parameters (read from its options, -NAME_…), says how its
// contact problems are solved by default, runs with the solver and observer it is given and
// prints its summary. Scenes are registered by name (problems/scenes/scene_registry.hpp), as
// the solver strategies are (solvers/strategy_registry.hpp).

#include "problems/scenes/validation/validation_scenes.hpp"
#include "solvers/contact_solver.hpp"

#include <petscsys.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace delassus {

// One of a scene's options: its name under the scene's prefix ("height" is -drop_height), its
// help line and the parameter it sets (whose value is the default -help shows).
struct SceneOption {
  const char* name;
  const char* help;
  std::variant<double*, int*, bool*, std::string*> value;
};

// How a scene's contact problems are solved unless -cs_… options say otherwise.
struct SceneSolverDefaults {
  // Small scenes are solved to near rounding.
  double tolerance = 1e-10;
  int max_iterations = 100000;
  std::string fallback;  // -cs_fallback; empty: the solver's own
  std::string type;      // -cs_type; empty: the solver's own (NSGS)
};

// The dense packings' (packing, wear): NSGS to 1e-8 with at most 20 000 sweeps, then prox.
SceneSolverDefaults dense_packing_solver_defaults();

// A named series of a whole run, written to /scene/<name> of -output after the last step.
using SceneSeries = std::pair<std::string, std::vector<double>>;

class Scene {
 public:
  virtual ~Scene() = default;

  // -steps, -dt, -theta and -delassus_matrix_free, with the scene's defaults.
  virtual SceneStepping& stepping() = 0;
  // Its own options, read under the prefix NAME_ inside one options block.
  virtual std::vector<SceneOption> options() = 0;
  virtual SceneSolverDefaults solver_defaults() const { return {}; }
  // What contactor_phases 0, 1, … mean (RunDescription::phase_names); empty for one phase.
  virtual std::string phase_names() const { return ""; }
  // The snapshot interval of -output when -output_every is not given (0: first and last only).
  virtual int default_output_every() { return 0; }

  // Runs the scene and keeps what it measured; throws Error naming a bad option or failed step.
  virtual void run(ContactSolver& solver, const SceneObserver& observer) = 0;
  // Prints what the run measured next to the analytic values, then its totals.
  virtual void print_summary() const = 0;
  // Per-run series for the run file, handed over after print_summary().
  virtual std::vector<SceneSeries> series() const { return {}; }
  // After the run file (if any) is complete.
  virtual void finished(const std::optional<std::string>& /*output*/) {}
};

// A scene that is one run function of its parameters (run_drop_scene, …): it keeps them and the
// result; the scene adds its options and its summary.
template <class Parameters, class Result,
          Result (*run_scene)(const Parameters&, ContactSolver&, const SceneObserver&)>
class SceneOf : public Scene {
 public:
  SceneStepping& stepping() override { return parameters_.stepping; }
  void run(ContactSolver& solver, const SceneObserver& observer) override {
    result_ = run_scene(parameters_, solver, observer);
  }

 protected:
  Parameters parameters_;
  Result result_;
};

// The factory of a registration: make_scene<DropScene>.
template <class SceneType>
std::unique_ptr<Scene> make_scene() {
  return std::make_unique<SceneType>();
}

struct SceneRegistration {
  const char* name;
  const char* description;  // one line, for -help and docs/run.md
  std::unique_ptr<Scene> (*create)();
};

// The last line of every scene's summary: counts and where the time went.
void print_run_totals(const RunTotals& totals);

// The four options -<scene>_radius, _density, _depth and _friction of a scene's discs.
std::vector<SceneOption> disc_options(const char* radius_help, double* radius, double* density,
                                      double* depth, double* friction);

}  // namespace delassus
