#pragma once
// Validation scenes of the NSCD time stepper (assembly/moreau_jean.hpp): small scenes with an
// analytic answer, each a function that runs the scene with the solver given and returns what
// it measured next to the analytic value. `delassus run -scene NAME` runs them
// (each file's Scene, problems/scenes/scene.hpp); tests/test_dynamics.cpp asserts them.
//
// SI units (m, kg, s). Discs are cylinders of depth t (assembly/disc.hpp), so impulses are N·s.
// Parameters are the scene's command-line options too: a parameter that is out of range is
// refused with an Error naming its option (-drop_height, …), the same from the API and the CLI.

#include "assembly/moreau_jean.hpp"
#include "solvers/contact_solver.hpp"

#include <functional>
#include <initializer_list>
#include <span>
#include <vector>

namespace delassus {

// What every scene shares: the number of steps and the θ-method (-steps, -dt, -theta).
struct SceneStepping {
  int steps = 100;
  double time_step = 1e-3;
  double theta = 0.5;
  bool matrix_free_delassus = false;  // -delassus_matrix_free (MoreauJeanOptions)
};

// One of a scene's own measures of a step (the bond scene's opening, the wear scene's damage):
// the run recorder appends it to /scene/<name> of -output (problems/output/run_recorder.hpp).
struct SceneMeasure {
  const char* name;
  double value;
};

// What a caller sees of a running scene: the stepper before the first step (which it may
// configure, e.g. with a failure handler, or restore from a checkpoint: a scene runs its loop
// from stepper.steps(), not from 0) and after each step (the run command writes output files,
// checkpoints and problem dumps from here, tests keep the records).
// A scene hands its measures of a step to step() with the record, the same names in the same
// order at every step: `measured` sees them before `stepped`, so whatever `stepped` writes (a
// checkpoint of the output) holds the whole step.
struct SceneObserver {
  std::function<void(MoreauJeanStepper&)> started;
  std::function<void(const MoreauJeanStepper&, const StepRecord&)> stepped;
  std::function<void(std::span<const SceneMeasure>)> measured;
  // A per-contactor field of the step (one value per contactor, e.g. the wear scene's β_i),
  // handed before `stepped`: the run command puts the latest one into the snapshots it takes.
  std::function<void(const char* name, std::span<const double> values)> contactor_field;

  void start(MoreauJeanStepper& stepper) const {
    if (started) started(stepper);
  }
  void field(const char* name, std::span<const double> values) const {
    if (contactor_field) contactor_field(name, values);
  }
  void step(const MoreauJeanStepper& stepper, const StepRecord& record,
            std::initializer_list<SceneMeasure> measures = {}) const {
    if (measured && measures.size() > 0)
      measured(std::span<const SceneMeasure>(measures.begin(), measures.size()));
    if (stepped) stepped(stepper, record);
  }
};

// An observer that keeps every step's record.
SceneObserver recording_observer(std::vector<StepRecord>& records);

// Totals of a run, from its step records.
struct RunTotals {
  int steps = 0;
  long iterations = 0;
  double max_error = 0.0;  // largest common error of a solved step
  double seconds_detect = 0.0, seconds_assemble = 0.0, seconds_solve = 0.0, seconds_update = 0.0;
};

// (a) A disc dropped from rest at gap H above a fixed floor under gravity. NSCD with the
// Signorini condition has no restitution: the impact is inelastic, then the disc rests on the
// floor with r_n / h = m g and never bounces. The alert distance is 2 h (√(2 g H) + g h), twice
// the approach of one step, so the contact is caught before it closes (no overlap).
struct DropParameters {
  SceneStepping stepping{300, 1e-3, 0.5};
  double radius = 0.01;   // -drop_radius, m
  double density = 1000;  // -drop_density, kg/m³
  double depth = 0.01;    // -drop_depth, m
  double height = 0.05;   // -drop_height: initial gap H, m
  double gravity = 9.81;  // -drop_gravity, m/s²
  double friction = 0.3;  // -drop_friction, μ against the floor
};

struct DropResult {
  double impact_time = -1.0;        // end of the first step with r_n > 0, s
  double analytic_impact_time = 0;  // √(2H/g)
  double max_penetration = 0.0;     // max(−gap) over the steps after impact, m (≥ 0)
  double max_rebound_velocity = 0;  // max v_y after the impact step, m/s (≥ 0 means up)
  double impact_velocity = 0.0;     // |v_y| before the impact step, m/s
  double final_gap = 0.0;           // m
  double final_velocity = 0.0;      // ‖(v_x, v_y)‖ at the end, m/s
  double rest_force = 0.0;          // r_n / h of the last step, N
  double weight = 0.0;              // m g, N
  RunTotals totals;
};

DropResult run_drop_scene(const DropParameters& parameters, ContactSolver& solver,
                          const SceneObserver& observer = {});

// (b) A disc released from rest on a fixed incline of angle α with friction μ under gravity.
// It rolls without slipping, a = (2/3) g sin α and ω̇ = a / R, when μ ≥ tan α / 3; otherwise
// it slides, a = g (sin α − μ cos α) and ω̇ = 2 μ g cos α / R. Both are constant, so the
// θ-method's velocities are exact: a is measured as v(T)/T along the slope, ω̇ as ω(T)/T.
struct InclineParameters {
  SceneStepping stepping{100, 1e-3, 0.5};
  double angle_degrees = 30.0;  // -incline_angle, α in (0, 90)
  double friction = 0.5;        // -incline_friction, μ
  double radius = 0.01;         // -incline_radius, m
  double density = 1000;        // -incline_density, kg/m³
  double depth = 0.01;          // -incline_depth, m
  double gravity = 9.81;        // -incline_gravity, m/s²
};

struct InclineResult {
  bool rolls = false;                                      // the analytic regime: μ ≥ tan α / 3
  double acceleration = 0.0, analytic_acceleration = 0.0;  // along the slope
  double angular_acceleration = 0.0, analytic_angular_acceleration = 0.0;  // rad/s²
  double slip_velocity = 0.0;  // v − ω R at the contact point at the end, m/s
  double max_gap = 0.0;        // max |gap| to the incline over the run, m
  RunTotals totals;
};

InclineResult run_incline_scene(const InclineParameters& parameters, ContactSolver& solver,
                                const SceneObserver& observer = {});

// (c) A vertical column of n equal discs at rest on a fixed floor under gravity. At every step
// the contact below disc k carries the weight above it: r_n / h = (n − k) m g, r_t = 0.
struct ColumnParameters {
  SceneStepping stepping{20, 1e-3, 0.5};
  int discs = 10;         // -column_discs, n
  double radius = 0.01;   // -column_radius, m
  double density = 1000;  // -column_density, kg/m³
  double depth = 0.01;    // -column_depth, m
  double gravity = 9.81;  // -column_gravity, m/s²
  double friction = 0.3;  // -column_friction, μ of every contact
};

struct ColumnResult {
  // Over all steps and contacts: max |r_n / h − weight above| and max |r_t / h|, N.
  double max_force_deviation = 0.0;
  double max_tangential_force = 0.0;
  double floor_force = 0.0;    // r_n / h of the floor contact at the last step, N
  double column_weight = 0.0;  // n m g, N
  double max_velocity = 0.0;   // max ‖v‖ of any disc over the run, m/s
  int contacts = 0;            // at the last step (n expected)
  RunTotals totals;
};

ColumnResult run_column_scene(const ColumnParameters& parameters, ContactSolver& solver,
                              const SceneObserver& observer = {});

// (d) A horizontal chain of n equal touching discs at rest, without gravity, hit at its left end
// by one more equal disc moving at V (n + 1 discs in all) from a gap of 2.5 h V. The impact is
// inelastic (NSCD, no restitution): momentum is conserved and the whole chain, striker included,
// moves as one at V / (n + 1). The alert distance is 4 h V.
struct ChainParameters {
  SceneStepping stepping{10, 1e-3, 0.5};
  int discs = 5;          // -chain_discs, n discs at rest (the striker is one more)
  double velocity = 1.0;  // -chain_velocity, V of the striker, m/s
  double radius = 0.01;   // -chain_radius, m
  double density = 1000;  // -chain_density, kg/m³
  double depth = 0.01;    // -chain_depth, m
  double friction = 0.3;  // -chain_friction, μ of every contact
};

struct ChainResult {
  double common_velocity = 0.0;         // mean v_x of the discs at the end, m/s
  double analytic_velocity = 0.0;       // V / (n + 1)
  double max_velocity_deviation = 0.0;  // max |v_x − V/(n + 1)| and |v_y|, ω R at the end
  double momentum_before = 0.0, momentum_after = 0.0;  // Σ m v_x, N·s
  double max_penetration = 0.0;                        // max(−gap) over the run, m
  int impact_step = 0;                                 // first step with an impulse
  RunTotals totals;
};

ChainResult run_chain_scene(const ChainParameters& parameters, ContactSolver& solver,
                            const SceneObserver& observer = {});

// (e) A periodic dense packing compacted between two walls: discs deposited under gravity
// (problems/scenes/disc_packing.hpp, periodic in x, period L), then, without gravity, pressed by a
// flat platen — a wall carried by a body whose y is free and loaded by F, its x and rotation
// blocked — against the fixed floor. At equilibrium three measures of the same load agree:
//   the wall force F;  the sum of the contact forces on the platen and on the floor (r_n / h);
//   the granular stress σ = 1/V Σ_p Σ_{c∈p} f_c ⊗ (x_c − x_p) over the sample's discs
//   (Love–Weber; with branch vectors across the seam taken at the minimum image) with
//   V = L H t, H the platen's height above the floor: −σ_yy L t = F.
// The last of these holds only where every disc is in equilibrium (Σ_c f_c = 0), so it is the
// test that the run has come to rest, the first two check the solver and the assembly.
struct PackingSceneParameters {
  SceneStepping stepping{400, 1e-4, 0.5};
  int discs = 150;              // -packing_discs
  double width = 12.0;          // -packing_width: period L in mean diameters
  double mean_radius = 1e-3;    // -packing_radius, m
  double polydispersity = 0.2;  // -packing_polydispersity, radii in R̄ [1 − p, 1 + p]
  double density = 2600.0;      // -packing_density, kg/m³
  double depth = 1e-3;          // -packing_depth, m
  double friction = 0.3;        // -packing_friction, μ of every contact
  double force = 1.0;           // -packing_force: F on the platen, N
  int seed = 1;                 // -packing_seed of the deposition
};

struct PackingSceneResult {
  int discs = 0;
  int contacts = 0;                                  // at the last step
  double period = 0.0;                               // L, m
  double height = 0.0;                               // H, m
  double wall_force = 0.0;                           // F, N
  double platen_force = 0.0;                         // Σ r_n / h of the platen's contacts, N
  double floor_force = 0.0;                          // Σ r_n / h of the floor's contacts, N
  Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();  // σ, Pa (compression < 0)
  double stress_force = 0.0;                         // −σ_yy L t, N
  double max_overlap = 0.0;                          // max −g of a contact at the last step, m
  double inertial_force = 0.0;                       // Σ_p m_p a_y,p y_p / H, N: 0 at equilibrium
  double max_speed = 0.0;                            // max ‖v‖ of a disc at the end, m/s
  double solid_fraction = 0.0;                       // Σ π R² / (L H)
  RunTotals totals;
};

PackingSceneResult run_packing_scene(const PackingSceneParameters& parameters,
                                     ContactSolver& solver, const SceneObserver& observer = {});

// (f) One cohesive zone bond (laws/cohesive_zone_law.hpp) between a disc and the fixed floor,
// opened by driving the disc at constant speed V along a path at angle φ from the normal
// (φ = 0: pure opening, 90°: pure shear, between: mixed), until it breaks at the cut-off. With
// C_n = C_t = C the radial paths share one analytic curve in |δ|: elastic C |δ| up to the peak
// √(w C) at |δ| = √(w / C), then w² / (C |δ|³), and the work to full separation w per area.
// The default h V = δ_c / 1000. Optionally the path reverses at `unload_at` δ_c and comes back
// to the floor (elastic unloading with β² C, β frozen).
struct BondSceneParameters {
  SceneStepping stepping{0, 1e-6, 0.5};  // steps 0: until the bond breaks (at most 10⁷)
  double stiffness = 1e12;               // -bond_stiffness: C_n = C_t, Pa/m
  double energy = 1.0;                   // -bond_energy: w, J/m²
  double viscosity = 0.0;                // -bond_viscosity: b, J·s/m²
  double cutoff = 1e-3;                  // -bond_cutoff: β below it breaks
  double speed = 1e-3;                   // -bond_speed: V, m/s
  double angle_degrees = 0.0;            // -bond_angle: φ, degrees in [0, 90]
  double unload_at = 0.0;                // -bond_unload_at: reverse at this |δ| / δ_c (0: never)
  double radius = 1e-3;                  // -bond_radius, m
  double depth = 1e-3;                   // -bond_depth: t, m (S = t R)
};

struct BondSceneResult {
  double area = 0.0;                     // S, m²
  double peak_traction = 0.0;            // max |traction|, Pa
  double peak_opening = 0.0;             // |δ| there, m
  double analytic_peak_traction = 0.0;   // √(w C)
  double analytic_peak_opening = 0.0;    // √(w / C)
  double energy = 0.0;                   // ∫ traction · dδ, J/m²
  double analytic_energy = 0.0;          // w (1 − β_cut / 2): the work up to the cut-off
  double max_softening_deviation = 0.0;  // max relative |traction − w²/(C|δ|³)| past 1.5 δ_c
  bool broken = false;
  // Per step of this run (from the restart step on after -restart); also handed to the
  // observer as SceneMeasures of the same names.
  std::vector<double> opening, shear, traction_normal, traction_shear, adhesion;
  RunTotals totals;
};

BondSceneResult run_bond_scene(const BondSceneParameters& parameters, ContactSolver& solver,
                               const SceneObserver& observer = {});

// Adds one step's record to the totals.
void accumulate(RunTotals& totals, const StepRecord& record);

}  // namespace delassus
