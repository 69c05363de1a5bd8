// The wear case as a scene of `delassus run -scene wear` (problems/scenes/scene.hpp): its
// options (-wear_…, in the scene's units: µm, µs, ng, problems/scenes/wear/wear_scene.hpp; their
// ranges are checked when the scene is built), its solver, its summary and its figures.

#include "problems/scenes/scene.hpp"
#include "problems/scenes/wear/wear_scene.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace delassus {

namespace {

std::vector<SceneOption> wear_options(WearParameters& wear) {
  return {
      {"length", "sample length L, um", &wear.length},
      {"height", "sample height H, um", &wear.height},
      {"radius", "mean disc radius, um", &wear.mean_radius},
      {"polydispersity", "radii uniform in R (1 -/+ p)", &wear.polydispersity},
      {"density", "density, ng/um^3 (2.5e-3 = 2500 kg/m^3)", &wear.density},
      {"depth", "out-of-plane depth t, um", &wear.depth},
      {"inclusion_fraction", "area fraction of inclusions", &wear.inclusion_fraction},
      {"inclusion_width", "width of an inclusion band, um", &wear.inclusion_width},
      {"pressure", "normal pressure P, MPa (F = P L t on the upper body)", &wear.pressure},
      {"speed", "sliding velocity V of the lower body, m/s", &wear.speed},
      {"speed_ramp", "V is reached linearly over this time, us (0: at once)", &wear.speed_ramp},
      {"matrix_stiffness", "CZM C matrix-matrix, MPa/um", &wear.matrix_stiffness},
      {"inclusion_stiffness", "CZM C inclusion-inclusion, MPa/um", &wear.inclusion_stiffness},
      {"interface_stiffness", "CZM C matrix-inclusion, MPa/um", &wear.interface_stiffness},
      {"upper_stiffness", "CZM C sample-upper body, MPa/um", &wear.upper_stiffness},
      {"energy", "CZM decohesion energy w, J/m^2", &wear.energy},
      {"cutoff", "adhesion below which a bond breaks", &wear.cutoff},
      {"cohesion", "cohesion gamma between debris, uN", &wear.cohesion},
      {"lower_cohesion", "cohesion gamma sample-lower body, uN", &wear.lower_cohesion},
      {"lower_radius_ratio", "radius of the lower body's discs over the mean radius",
       &wear.lower_radius_ratio},
      {"upper_radius_ratio", "radius of the upper body's discs over the mean radius",
       &wear.upper_radius_ratio},
      {"cohesion_distance", "attraction distance d_w, um", &wear.cohesion_distance},
      {"friction", "friction coefficient mu of unbonded contacts (paper: 0)", &wear.friction},
      {"bond_friction", "friction coefficient mu of the bonds' Coulomb part (paper: 0)",
       &wear.bond_friction},
      {"bonding_distance", "pairs closer than this are bonded at t = 0, um",
       &wear.bonding_distance},
      {"czm_length_unit",
       "length unit of the CZM's C and w: um (C MPa/um, w J/m^2) or mm (C MPa/mm, w N/mm: "
       "Table 1 in N, mm, MPa)",
       &wear.czm_length_unit},
      {"geometry", "0 homogeneous, 1 mixed, 2 short, 3 long inclusions", &wear.geometry},
      {"seed", "seed of the deposition", &wear.seed},
      {"settle_steps", "steps of compaction under F before bonding (0: bond as deposited)",
       &wear.settle_steps},
      {"settle_dt", "time step of the compaction, us", &wear.settle_time_step},
  };
}

// PREFIX-damage.png and PREFIX-particles.png beside RUN.h5 (PREFIX = RUN without .h5), by
// tools/plot_wear.py. A figure that cannot be drawn does not undo the run: it says so and how
// to draw it again.
// The folder of plot_wear.py: an installed delassus (P/bin) has it in P/share/delassus/tools;
// a program of the build tree takes the source tree's tools/.
std::string figure_tools_directory() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        self.parent_path() / ".." / "share" / "delassus" / "tools";
    if (std::filesystem::exists(installed / "plot_wear.py", error)) return installed.string();
  }
  return DELASSUS_TOOLS_DIR;
}

void draw_wear_figures(const std::string& output) {
  std::string prefix = output;
  if (prefix.size() > 3 && prefix.compare(prefix.size() - 3, 3, ".h5") == 0)
    prefix.resize(prefix.size() - 3);
  const std::string command = std::string("/usr/bin/python3 '") + figure_tools_directory() +
                              "/plot_wear.py' '" + output + "' '" + prefix + "'";
  std::fflush(stdout);
  if (std::system(command.c_str()) != 0)
    std::fprintf(stderr, "delassus: warning: the figures were not drawn; run: %s\n",
                 command.c_str());
}

// The mean of the friction coefficient over the second half of the run.
double late_friction(const std::vector<WearMeasures>& series) {
  double friction = 0.0;
  const std::size_t half = series.size() / 2;
  for (std::size_t k = half; k < series.size(); ++k) friction += series[k].friction;
  return friction / static_cast<double>(series.size() - half);
}

class WearScene final : public SceneOf<WearParameters, WearResult, run_wear_scene> {
 public:
  std::vector<SceneOption> options() override {
    std::vector<SceneOption> options = wear_options(parameters_);
    options.push_back(
        {"figures", "draw PNG figures of -output with tools/plot_wear.py", &figures_});
    return options;
  }
  // The bonded sample: the semismooth Newton needs ≈ 5 iterations a step where NSGS needs
  // ≈ 1000 sweeps (the springs couple the whole sample): docs/wear.md, "Solver".
  SceneSolverDefaults solver_defaults() const override {
    SceneSolverDefaults defaults = dense_packing_solver_defaults();
    defaults.type = "nsn";
    return defaults;
  }
  std::string phase_names() const override { return kWearPhaseNames; }
  // β_i at four times (the paper's Fig. 10).
  int default_output_every() override { return parameters_.stepping.steps / 4; }

  void print_summary() const override {
    const WearResult& r = result_;
    const WearMeasures& last = r.series.back();
    std::printf(
        "wear: %d discs (%d in inclusions), %d bonds at t = 0, %d contacts at the end; after %.4g "
        "us: damage %.4f (matrix-matrix %.4f, matrix-inclusion %.4f, inclusion-inclusion %.4f), "
        "%d third-body discs, mean friction (second half) %.4f\n",
        r.discs, r.inclusion_discs, r.bonds, r.contacts, last.time, last.damage, last.damage_matrix,
        last.damage_interface, last.damage_inclusion, last.third_body, late_friction(r.series));
    std::printf(
        "  settling before bonding: %d steps, %ld solver iterations, upper body down %.4g um, "
        "largest speed at its end %.3g m/s (then set to 0)\n",
        parameters_.settle_steps, r.settle_iterations, r.settle_descent, r.settle_speed);
    print_run_totals(r.totals);
  }
  std::vector<SceneSeries> series() const override {
    const auto& classes = result_.bonds_per_class;
    return {{"particle_adhesion", result_.particle_adhesion},
            {"bonds_per_class", std::vector<double>(classes.begin(), classes.end())}};
  }
  void finished(const std::optional<std::string>& output) override {
    if (output && figures_) draw_wear_figures(*output);
  }

 private:
  bool figures_ = true;  // -wear_figures
};

}  // namespace

extern const SceneRegistration wear_scene{
    "wear", "a biphasic sample sheared between two first bodies: damage, third body, friction",
    make_scene<WearScene>};

}  // namespace delassus
