#pragma once
// The wear case (Champagne, Renouf & Berthier 2014): a biphasic sample — a matrix with
// vertical inclusions — between two rigid first bodies, sheared under a normal load.
//
//   upper first body   a clump of discs along the top, bonded to the sample by the cohesive
//                      zone law, loaded by F downwards, only its y free;
//   sample             a periodic (in x) dense packing of polydisperse discs, every touching
//                      pair bonded at t = 0 (matrix–matrix, matrix–inclusion, inclusion–
//                      inclusion parameters); a broken bond leaves a third-body contact with the
//                      debris cohesion (cohesive contact law, γ, d_w);
//   lower first body   a rough wall (a clump of touching discs) driven at V along x, y and
//                      rotation blocked, touching the sample through the cohesive contact law.
//
// Units. The scene runs in µm, µs and ng (1e-12 kg): velocities are m/s, forces µN, stresses
// MPa, stiffnesses MPa/µm, energies per area J/m², impulses 1e-12 N·s. At the paper's scale
// (R̄ = 0.375 µm, h = 1e-10 s) masses and impulses are then of order one, like velocities, so
// the common error weighs them alike (in SI, impulses of 1e-12 against velocities of 1 would
// make r = 0 look converged: docs/wear-laws.md, "Units"). Options are read in these units.
//
// Geometry. The sample is deposited (problems/scenes/disc_packing.hpp, periodic drop-and-roll) with
// radii uniform in R̄ (1 ± p), to the height H, discs whose centre lies above H dropped. Phases:
// inclusions are vertical bands of width `inclusion_width` starting at the friction surface
// (y = 0), of length l, placed evenly along x; geometry 1 alternates long (l = 3H/4) and short
// (l = 3H/8) bands, geometry 2 has short bands only (l < H/2), geometry 3 long ones (l > H/2);
// the number of bands gives an inclusion area fraction of `inclusion_fraction` of L H.
// Geometry 0 is homogeneous (no inclusion).

#include "assembly/moreau_jean.hpp"
#include "problems/scenes/validation/validation_scenes.hpp"
#include "solvers/contact_solver.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace delassus {

inline constexpr int kMatrixPhase = 0;
inline constexpr int kInclusionPhase = 1;
inline constexpr int kUpperPhase = 2;
inline constexpr int kLowerPhase = 3;
// The phases' names, by number, as the run file's /run attribute phase_names gives them to
// readers of contactor_phases (tools/, ParaView users).
inline constexpr const char* kWearPhaseNames = "matrix,inclusion,upper_body,lower_body";
// The scene works in µm, µs and ng (docs/wear.md, "Units"): the run file's /run time_unit, and
// the units of the stepper's messages and of its dumped problems' descriptions.
inline constexpr const char* kWearTimeUnit = "us";
inline constexpr const char* kWearUnitSystem = "units um, us, ng (forces uN, stresses MPa)";

struct WearParameters {
  SceneStepping stepping{1500, 1e-4, 0.5};  // h = 1e-4 µs = 1e-10 s, the paper's
  double length = 20.0;                     // -wear_length: L, µm (paper: 100)
  double height = 10.0;                     // -wear_height: H, µm (paper: 50)
  double mean_radius = 0.375;               // -wear_radius: R̄, µm
  double polydispersity = 0.2;              // -wear_polydispersity: p
  double density = 2.5e-3;                  // -wear_density: ng/µm³ (2500 kg/m³)
  double depth = 1000.0;                    // -wear_depth: t, µm (1 mm)
  int geometry = 1;                         // -wear_geometry: 0 homogeneous, 1, 2, 3
  double inclusion_fraction = 0.1;          // -wear_inclusion_fraction
  double inclusion_width = 1.5;             // -wear_inclusion_width: µm (4 R̄)
  double pressure = 10.0;                   // -wear_pressure: P, MPa; F = P L t on the upper body
  double speed = 1.0;                       // -wear_speed: V of the lower body, µm/µs = m/s
  double speed_ramp = 0.02;          // -wear_speed_ramp: V reached linearly in this time, µs
  double matrix_stiffness = 1e5;     // -wear_matrix_stiffness: C of matrix–matrix, MPa/µm
  double inclusion_stiffness = 1e7;  // -wear_inclusion_stiffness: inclusion–inclusion
  double interface_stiffness = 1e5;  // -wear_interface_stiffness: matrix–inclusion
  double upper_stiffness = 1e7;      // -wear_upper_stiffness: sample–upper body
  double energy = 1e-2;              // -wear_energy: w, J/m²
  // -wear_czm_length_unit: the length unit C and w above are given in. "um" (the scene's): C in
  // MPa/µm, w in J/m² (= µN/µm). "mm": C in MPa/mm (N/mm³), w in N/mm (= 1000 J/m²): Table 1
  // read in N, mm and MPa (docs/wear.md, "Units", and docs/studies/wear-mm-reading.md, "Table 1
  // in N, mm and MPa"). The scene converts.
  std::string czm_length_unit = "um";
  double cutoff = 1e-3;         // -wear_cutoff: β below it breaks
  double cohesion = 0.0;        // -wear_cohesion: γ between debris, µN
  double lower_cohesion = 1e4;  // -wear_lower_cohesion: γ sample–lower body, µN (1e-2 N)
  // -wear_lower_radius_ratio: radius of the lower body's discs over R̄, i.e. its roughness (the
  // paper does not give it; 1 makes its asperities the sample's size).
  double lower_radius_ratio = 1.0;
  // -wear_upper_radius_ratio: the same for the upper body's discs (the paper gives none either).
  double upper_radius_ratio = 1.0;
  double cohesion_distance = 0.05;  // -wear_cohesion_distance: d_w, µm
  double bonding_distance = 0.02;   // -wear_bonding_distance: bond pairs closer, µm
  int seed = 1;                     // -wear_seed
  int settle_steps = 150;           // -wear_settle_steps: compaction under F before bonding
  double settle_time_step = 1e-3;   // -wear_settle_dt: its time step, µs
  // Local friction (the paper: "inter-particle friction is zero (μ = 0)", §2.2.1, for its one
  // law). -wear_friction: μ of the contacts without a bond — the third body's among itself and
  // with the first bodies, the friction surface — Signorini–Coulomb's or the cohesive contact
  // law's. -wear_bond_friction: μ of the bonds' Coulomb part (Raous's μ, acting on the reaction
  // less the adhesive one). Apart because their costs differ by an order of magnitude: friction
  // in the bonded network makes its contact problems hard for every strategy (docs/wear.md,
  // "Local friction"). The compaction before bonding is frictionless whatever they are.
  double friction = 0.0;
  double bond_friction = 0.0;
};

// The measures of one step (paper §2.4).
struct WearMeasures {
  double time = 0.0;    // µs
  double damage = 0.0;  // 1 − β, β = Σ β_α / n⁰ over the bonds created at t = 0 (eq. 8)
  double damage_matrix = 0.0, damage_interface = 0.0, damage_inclusion = 0.0;  // per pair
  double friction = 0.0;  // μ = |Σ R_x| / |Σ R_y| on the lower body (eq. 9)
  // Mean x-velocity of the lower body relative to the sample at their contact points, m/s:
  // ≈ V when the sample stays put and the lower body slides under it, ≈ 0 when it drags the
  // sample's bottom along and the motion is accommodated inside the sample.
  double friction_surface_slip = 0.0;
  int third_body = 0;                 // sample discs with all their initial bonds broken (β_i = 0)
  double third_body_area = 0.0;       // Σ π R² of those discs, µm²
  double third_body_thickness = 0.0;  // that area over L: the layer's equivalent thickness, µm
  double upper_height = 0.0;          // of the upper body's centre, µm
  // q/p of the granular stress tensor (eq. 10, σ = Σ f ⊗ l over the set's discs, symmetrised;
  // p = (σ₁ + σ₂)/2, q = |σ₁ − σ₂|/2 in 2D) of the first body (sample discs with β_i > 0) and of
  // the third body (β_i = 0); NaN while the set carries no force. Their interface: the
  // contacts between a third-body disc and the first body (an intact sample disc, or a part of
  // the upper or lower body), σ summed over the sample discs' sides of those contacts.
  double first_body_qp = 0.0, third_body_qp = 0.0, interface_qp = 0.0;
  double decohesion_energy = 0.0;  // Σ w S (1 − β) over the initial bonds, pJ (b = 0)
};

struct WearResult {
  int discs = 0, inclusion_discs = 0, bonds = 0, contacts = 0;
  // n⁰ of each class of the bonds (of `bonds`) made at t = 0: matrix–matrix, matrix–inclusion,
  // inclusion–inclusion, sample–upper body. A class's share of the global damage (eq. 8) is
  // its count times its damage over `bonds`.
  std::array<int, 4> bonds_per_class = {0, 0, 0, 0};
  std::vector<WearMeasures> series;  // one per step
  // β_i of each sample disc at the end (eq. 7: Σ β_α / n_i⁰ over its initial bonds; 1 for a
  // disc that had none), in the order of the discs (contactors 0 .. discs − 1).
  std::vector<double> particle_adhesion;
  RunTotals totals;
  // The settling before bonding: solver iterations, the largest disc speed at its end (m/s,
  // then set to 0), and how far the upper body went down (µm).
  long settle_iterations = 0;
  double settle_speed = 0.0, settle_descent = 0.0;
};

// WearMeasures::friction_surface_slip of a state: over the contacts between a part of
// `lower_body` and a sample disc (contactor < `sample_discs`), the mean of the x-velocity of the
// lower body's material point at the contact point minus the disc's (so a disc rolling on it
// without slipping adds 0); 0 when there are none. `kinematics` is one frame per contact.
double friction_surface_slip(const BodyState& state, std::span<const PersistentContact> contacts,
                             std::span<const ContactKinematics> kinematics, int lower_body,
                             int sample_discs);

// Builds the scene, bonds it, runs it. Throws Error naming the option of a parameter out of
// range, or the step whose solve failed.
WearResult run_wear_scene(const WearParameters& parameters, ContactSolver& solver,
                          const SceneObserver& observer = {});

}  // namespace delassus
