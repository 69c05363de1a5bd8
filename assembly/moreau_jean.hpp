#pragma once
// One Moreau–Jean time step (NSCD, θ-method; Jean 1999, Champagne et al. 2014 §2.1) for a
// scene of discs and fixed walls, in the order of DESIGN.md's data flow:
//   detect    candidate pairs within the alert distance at q (cell lists, periodic images) →
//             the persistent contact set (ids, last impulses);
//   assemble  frames, gaps g* and H at the predicted configuration q + (1 − θ) h v;
//             v_free = v + h M⁻¹ F_ext (driven dofs at their velocity, blocked ones at 0);
//             W = H M⁻¹ Hᵀ through DelassusAssembly (pattern rebuilt only when the contact set
//             changed, values refilled in place otherwise), or with matrix_free_delassus a
//             shell over H and M⁻¹ (the factors go with every problem, for NSGS's velocity
//             form); q = H v_free + max(g*, 0)/h e_n;
//   solve     u = W r + q with a law per contact — Signorini–Coulomb, or with an
//             InteractionTable (options.interactions) the law its pair's behaviour chooses from
//             the contact's gap and internal variables (assembly/pair_behaviour.hpp) — by the
//             ContactSolver given, warm-started from each persistent contact's previous r; then
//             the internal variables from u (a bond's β and δ);
//   update    v⁺ = v_free + M⁻¹ Hᵀ r, q⁺ = q + h (θ v⁺ + (1 − θ) v), r stored per contact.
// A solve whose common error does not confirm convergence stops the run: step() throws Error
// naming the step, the reason and the error — a run never goes on from an unusable impulse.
//
// Why here, in assembly/, and not in problems/: the step is the bodies' evolution under
// contact, the engine every scene shares; it sees the solver only through ContactSolver (type
// chosen by options, never a strategy by name), so assembly still knows nothing of strategies.
// Scenes (problems/scenes/validation/) set up states and measure.
//
// Periodic x: positions are never wrapped into [0, L); detection bins x modulo L and each disc
// pair keeps its image shift (assembly/cell_list.hpp), so a contact across the seam keeps its
// identity and displacements stay continuous.
//
// Unilateral condition (DESIGN.md, law 1): ũ_n = u_n + max(g*, 0)/h ≥ 0 with g* at the predicted
// configuration. A contact that enters the set before it closes (alert distance ≥ the approach
// of one step) then never overlaps: the step that catches it leaves g* (1 − θ) ≥ 0, the next
// one g* = 0 exactly. Overlap only comes from a pair already overlapping or closing faster than
// the alert distance per step; max(g*, 0) then stops it from growing, it does not push out.
//
// Where the time goes: the contact solve of a dense packing is the whole cost of a step;
// detection and assembly are linear in the discs (perf/step_benchmark.cpp measures them,
// docs/dynamics-benchmark.md has the figures).

#include "assembly/body_state.hpp"
#include "assembly/cell_list.hpp"
#include "assembly/contact_kinematics.hpp"
#include "assembly/contact_set.hpp"
#include "assembly/delassus_assembly.hpp"
#include "assembly/interaction_table.hpp"
#include "assembly/pair_behaviour.hpp"
#include "solvers/contact_solver.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace delassus {

struct MoreauJeanOptions {
  double time_step = 1e-3;       // h, s
  double theta = 0.5;            // θ ∈ [0, 1]
  double alert_distance = 0.0;   // m; a pair is a contact when its gap is ≤ this
  std::optional<double> period;  // L, m, when x is periodic
  double friction = 0.3;         // μ between discs
  double wall_friction = 0.3;    // μ between a disc and a wall
  bool warm_start = true;        // start each solve from the contacts' previous r
  // W as a shell over H and M⁻¹ (solvers/factored_delassus.hpp) instead of an assembled
  // matrix: no assembly, only strategies that multiply by W (nsgs -cs_nsgs_storage velocity,
  // eg). Every problem carries the factors either way.
  bool matrix_free_delassus = false;
  // Laws per pair of phases (bonds, cohesion, μ). Null: Signorini–Coulomb everywhere with
  // `friction` and `wall_friction`.
  std::shared_ptr<const InteractionTable> interactions;
  // The units of the scene's numbers, for the stepper's messages and the description of its
  // problems (the stepper itself is unit-free): the time unit, and the system as a phrase.
  std::string time_unit = "s";
  std::string unit_system = "SI units";
};

// What one step did and where its time went.
struct StepRecord {
  int step = 0;       // 1 for the first step
  double time = 0.0;  // at the end of the step
  int contacts = 0;
  int added = 0;                // contacts new in this step
  int removed = 0;              // contacts of the previous step gone
  bool pattern_reused = false;  // W refilled on the previous step's pattern
  bool solved = false;          // false when there was no contact (nothing to solve)
  std::string reason;           // the solver's reason, or NO_CONTACTS
  int iterations = 0;
  double error = 0.0;  // common error of the impulse used
  int bonds = 0;       // bonded contacts after the step (PairBehaviour::bonded)
  int broken = 0;      // bonds broken in this step
  double seconds_detect = 0.0;
  double seconds_assemble = 0.0;
  double seconds_solve = 0.0;
  double seconds_update = 0.0;
};

// What a stepper carries from one step to the next that changes the next steps' results, as
// plain data (problems/output/checkpoint.hpp writes it to HDF5): the clock, the bodies'
// configuration, velocities and driving (scenes may change imposed values and kinds between steps),
// and the persistent contact set (ids, warm-start impulses, ages, internal variables) with the
// next contact id.
// Everything else (the W pattern, frames, laws of a step) is rebuilt by the next step; a
// restored stepper rebuilds W's pattern at its first step (StepRecord::pattern_reused false).
struct StepperSnapshot {
  double time = 0.0;
  int steps = 0;
  std::vector<Eigen::Vector2d> positions;
  std::vector<double> angles;
  std::vector<DiscVector> velocities;
  std::vector<DofKinds> kinds;
  std::vector<DiscVector> imposed;
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
  std::vector<PersistentContact> contacts;
  std::uint64_t next_contact_id = 0;
};

class MoreauJeanStepper {
 public:
  // Called with the problem of a step whose solve failed, before step() throws; what it returns
  // ends the error message (e.g. where it wrote the problem for replay).
  using FailureHandler = std::function<std::string(const ContactProblem& problem, int step)>;

  // Throws Error for an invalid state (BodyState::validate), h not positive, θ outside [0, 1],
  // a negative alert distance or μ, a wall whose normal is not unit. Sets the velocity of
  // blocked dofs to 0 and of velocity-driven dofs to their imposed value.
  MoreauJeanStepper(BodyState state, std::vector<Wall> walls, MoreauJeanOptions options);

  // One step with `solver` (its type, tolerance and budgets as configured; the initial-guess
  // flag is set here from options.warm_start). Throws Error if the solve is not converged.
  StepRecord step(ContactSolver& solver);

  // Bonds every pair (contactor–contactor of two bodies, contactor–wall) within
  // `bonding_distance` at the current configuration whose phases' behaviour forms bonds
  // (PairBehaviour::bond with the pair's gap and S = InteractionTable::bond_area).
  // Pairs of two immobile bodies are bonded too (a driven opening test needs them). Returns the
  // number of bonds created. Throws Error without an interaction table or for a negative or
  // non-finite distance.
  int create_bonds(double bonding_distance);

  const BodyState& state() const { return state_; }
  BodyState& state() { return state_; }  // for scenes that change imposed values between steps
  const std::vector<Wall>& walls() const { return walls_; }
  const MoreauJeanOptions& options() const { return options_; }
  const ContactSet& contact_set() const { return contacts_; }
  // Frames of the last step's contacts, at its predicted configuration, in the set's order.
  const std::vector<ContactKinematics>& kinematics() const { return kinematics_; }
  double time() const { return time_; }
  int steps() const { return steps_; }

  StepperSnapshot snapshot() const;
  // Continues from `snapshot` (taken from a stepper built the same way: same bodies, contactors
  // and walls). Throws Error when its arrays do not have one entry per body, a value is not
  // finite, a time or step count is negative, or a contact names a contactor or wall that does
  // not exist (ContactSet::restore checks the keys' order and the ids).
  void restore(const StepperSnapshot& snapshot);

  void set_failure_handler(FailureHandler handler) { failure_handler_ = std::move(handler); }

  // The contact problem of the last step (null when it had no contact) and its impulse r: after
  // a step that returned, the converged solution; after one that threw, the problem that failed
  // (for replay files) and an r not to be used.
  const ContactProblem* last_problem() const { return problem_ ? &*problem_ : nullptr; }
  Vec last_impulse() const { return impulse_; }

  // Gap of a contact key at the current configuration (minimum image for disc pairs).
  double current_gap(const ContactKey& key) const;

 private:
  void update_contactor_geometry();  // centres_ and radii_ at the current configuration
  void detect(StepRecord& record);
  // Wall `index` with its carrier (if any) at `body_positions`.
  Wall wall_at(int index, std::span<const Eigen::Vector2d> body_positions) const;
  void assemble(StepRecord& record);
  // q + (1 − θ) h v, M⁻¹ and v_free of every body.
  void predict_bodies();
  Eigen::Vector2d predicted_centre(int contactor) const;
  // Frames, H's block rows, gaps and the default μ of the contacts at the predicted configuration.
  void contact_frames();
  // W (its pattern rebuilt when the set changed), its factors and q.
  void fill_problem_operators(StepRecord& record);
  // The phases of a contact's two sides, and the behaviour of that pair (null: none, or no
  // interaction table).
  std::pair<int, int> phase_pair(const ContactKey& key) const;
  const PairBehaviour* behaviour_of(const ContactKey& key) const;
  ContactStep contact_step(std::size_t alpha);
  // The law and μ of each contact for this step from its pair's behaviour, into laws_ /
  // law_index_ / friction_.
  void choose_laws();
  // Solves the step's problem from the warm start; throws Error when it is not usable.
  void solve_contacts(ContactSolver& solver, StepRecord& record);
  void describe_problem(ContactProblem& problem, int step) const;
  // The contacts' internal variables after a converged solve, from u = W r + q.
  void update_internal_variables(StepRecord& record);
  // r stored per contact, v⁺ = v_free + M⁻¹ Hᵀ r, q⁺ = q + h (θ v⁺ + (1 − θ) v).
  void advance_bodies();
  // The pairs create_bonds bonds, sorted.
  std::vector<ContactKey> bond_candidates(double bonding_distance);
  void check_snapshot(const StepperSnapshot& snapshot) const;  // restore's checks

  BodyState state_;
  std::vector<Wall> walls_;
  MoreauJeanOptions options_;
  double time_ = 0.0;
  int steps_ = 0;

  CellList cell_list_;
  std::vector<DiscPair> pairs_;
  std::vector<ContactKey> keys_;
  ContactSet contacts_;
  bool pattern_valid_ = false;

  std::vector<Eigen::Vector2d> centres_;  // of the contactors, at q
  std::vector<double> radii_;             // of the contactors
  std::vector<char> immobile_;            // per body
  std::vector<Wall> current_walls_;       // at q
  std::vector<Eigen::Vector2d> predicted_;
  std::vector<double> predicted_angles_;
  std::vector<DiscVector> inverse_masses_;
  std::vector<DiscVector> free_velocities_;
  std::vector<ContactKinematics> kinematics_;
  std::vector<ContactJacobian> jacobians_;
  std::vector<double> gaps_;
  std::vector<double> friction_;
  std::vector<DiscVector> body_impulses_;

  std::unique_ptr<DelassusAssembly> assembly_;
  OwnedMat delassus_;
  std::shared_ptr<const FactoredDelassus> factors_;  // H and M⁻¹ of the step's W
  OwnedVec free_velocity_;
  OwnedVec impulse_;
  std::optional<ContactProblem> problem_;
  // Law choice of the step: the table handed to the problem, each contact's index into it, its
  // pair's behaviour and whether that updates its state, the laws the contacts of a pair share
  // and their index in the table.
  LawTable laws_;
  std::vector<int> law_index_;
  std::vector<const PairBehaviour*> behaviours_;
  std::vector<char> updates_state_;
  std::vector<std::shared_ptr<const InteractionLaw>> pair_laws_;
  std::vector<int> pair_law_index_;
  std::vector<ContactKey> bonded_keys_;
  OwnedVec velocity_;  // u = W r + q for the internal variables' update
  FailureHandler failure_handler_;
};

}  // namespace delassus
