#pragma once
// Validation scenes of the NSCD time stepper (assembly/moreau_jean.hpp): small scenes with an
// analytic answer, each a function that runs the scene with the solver given and returns what
// it measured next to the analytic value. `delassus run -scene NAME` runs them
// (problems/run_command.cpp); tests/test_dynamics.cpp asserts them.
//
// SI units (m, kg, s). Discs are cylinders of depth t (assembly/disc.hpp), so impulses are N·s.
// Parameters are the scene's command-line options too: a parameter that is out of range is
// refused with an Error naming its option (-drop_height, …), the same from the API and the CLI.

#include "assembly/moreau_jean.hpp"
#include "solvers/contact_solver.hpp"

#include <vector>

namespace delassus {

// What every scene shares: the number of steps and the θ-method (-steps, -dt, -theta).
struct SceneStepping {
  int steps = 100;
  double time_step = 1e-3;
  double theta = 0.5;
};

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
                          std::vector<StepRecord>* records = nullptr);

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
                                std::vector<StepRecord>* records = nullptr);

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
                              std::vector<StepRecord>* records = nullptr);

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
                            std::vector<StepRecord>* records = nullptr);

// Adds one step's record to the totals.
void accumulate(RunTotals& totals, const StepRecord& record);

}  // namespace delassus
