#pragma once
// The program's own contact problem for its main job: a 2D packing of discs at rest in a box
// (a floor and two side walls), under gravity and an extra load on its top layer; the contact
// problem u = W r + q of one Moreau–Jean step from that state (DESIGN.md, data flow), with
// W = H M⁻¹ Hᵀ assembled explicitly (assembly/delassus_assembly.hpp). SI units throughout:
// m, kg, s; impulses r in N·s, velocities u in m/s.
//
// Geometry — sequential deposition, "drop and roll" (Visscher & Bolsterli, Nature 239, 1972, in
// 2D): discs are placed one at a time, never moved again. Each is dropped at a random x and
// falls vertically until it touches the floor or a placed disc; on a disc it rolls (keeps
// touching it) downhill away from the top, until
//   - it touches the floor or the side wall ahead: it rests there;
//   - it touches a second disc whose centre is ahead or directly below (the upward vertical
//     then lies in the cone of the two contact normals): it rests in that pocket;
//   - it touches a second disc behind it: it rolls on on that one, same direction;
//   - it reaches the level of its support's centre: it falls vertically again.
// So every disc rests stably under gravity on the floor, on two discs, or on a disc and a wall,
// touching them to rounding (|g| ≲ 1e-13 R); the solid fraction up to the highest top is
// ≈ 0.75, that of a loose random packing. Radii and drop abscissae come from one
// std::mt19937_64 stream, which the standard fixes bit for bit, so the packing depends on the
// parameters and the seed alone (up to libm's last bits in atan2/asin, which only order events).
//
// Contacts are then every disc–disc and disc–wall pair whose gap is below the alert distance
// (1e-3 of the mean radius by default): the touching pairs of the deposition, plus the few near
// misses, which enter q with their gap term max(g, 0)/h.
//
// Periodic variant (DiscPackingParameters::periodic): no side walls, a floor only, and x
// periodic of period L = box_width · 2R̄, the way a wide bed is sampled by one cell of it
// (for the dynamics benchmark and the periodic validation scenes). Drop abscissae are
// uniform in [0, L); a falling or rolling disc follows one continuous (unwrapped) path and sees
// every placed disc at each of its images x_k + j L near that path, so it can land or rest on a
// neighbour across the seam. Placed centres are stored wrapped into [0, L). A disc–disc contact
// then carries the image j of its body b (PackingContact::image): the branch vector is
// x_a − (x_b + j L e_x), the minimum image. The same random stream is drawn (two numbers per
// disc), and the box variant is untouched: its packings are bit for bit those of before.
// L must hold 3 cells of (max diameter + alert distance), as the cell list of the stepper
// requires (assembly/cell_list.hpp), so a disc touches at most one image of another.
// Cost: a falling or rolling disc scans a few columns of ≈ height / 2R̄ discs each, so a bed
// about as high as wide costs O(N^1.5): 64 000 discs in 1.8–2.7 s on the shared 2-core machine
// (docs/dynamics-benchmark.md). Each disc is stable on its supports taken as fixed; the bed as a
// whole is a frictional equilibrium only for μ large enough: under gravity in the stepper a
// 200-disc periodic bed stays at rest at μ = 1, while at μ = 0.3 a few discs slip
// (tests/test_periodic_packing.cpp).

#include "assembly/body_state.hpp"
#include "assembly/contact_kinematics.hpp"
#include "assembly/delassus_assembly.hpp"
#include "assembly/disc.hpp"
#include "solvers/contact_problem.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace delassus {

// Defaults: 1500 glass discs of 1 mm (± 20 %) in a box 40 diameters wide, ≈ 40 diameters
// high, ≈ 2980 contacts (2 per disc: each rests on two supports, a floor disc on one).
struct DiscPackingParameters {
  int discs = 1500;
  double mean_radius = 1e-3;     // R̄, m
  double polydispersity = 0.2;   // p: radii uniform in R̄ [1 − p, 1 + p], 0 ≤ p < 1
  double density = 2600.0;       // ρ, kg/m³
  double depth = 1e-3;           // t, m (out of plane)
  double friction = 0.3;         // μ of every contact
  double time_step = 1e-3;       // h, s
  double gravity = 9.81;         // |g|, m/s², along −y
  double top_load = 10.0;        // extra downward force on the top layer, in packing weights
  double box_width = 40.0;       // between the side walls, in mean diameters 2R̄
  double alert_distance = 1e-3;  // a pair is a contact when its gap is below this, in R̄
  std::uint64_t seed = 1;
  // x periodic of period box_width · 2R̄ instead of side walls (see the header comment).
  bool periodic = false;
};

// Indices of DiscPacking::walls (a periodic packing has the floor only).
inline constexpr int kFloorWall = 0;
inline constexpr int kLeftWall = 1;
inline constexpr int kRightWall = 2;

// One contact of the packing. Body a is always a disc: of two discs, the later deposited, so
// n mostly points from the support up to the disc it carries, as on the floor.
struct PackingContact {
  int disc = 0;               // body a
  int other = 0;              // body b: a disc, or a wall index when against_wall
  bool against_wall = false;  // b is fixed
  int image = 0;              // periodic packing: b is seen at x_b + image · L e_x; else 0
  bool operator==(const PackingContact&) const = default;
};

struct DiscPacking {
  double box_width = 0.0;        // m, the side walls are x = 0 and x = box_width; or the period L
  double alert_distance = 0.0;   // m
  std::optional<double> period;  // L, m, when x is periodic (then centres x ∈ [0, L))
  std::vector<Disc> discs;       // in deposition order
  std::vector<Eigen::Vector2d> centres;
  std::vector<Wall> walls;               // floor y = 0, left wall, right wall; or the floor only
  std::vector<PackingContact> contacts;  // by body a, then walls before discs, then body b, image
};

// The deposition above. Throws Error for parameters out of range, or if a disc does not come
// to rest (a bug, not a property of the input).
DiscPacking generate_disc_packing(const DiscPackingParameters& parameters);

// Frame, gap and H blocks of every contact, in the packing's order.
std::vector<ContactKinematics> packing_contact_kinematics(const DiscPacking& packing);

// The contacts' rows of H with their body indices (disc k is body k; walls are fixed).
std::vector<ContactJacobian> packing_contact_jacobians(
    const DiscPacking& packing, const std::vector<ContactKinematics>& kinematics);

// The discs that carry the extra load, ascending: the free surface seen from above, i.e. the
// discs that are the highest at one of the abscissae x_i = (i + 1/2) R̄/2 across the box (as a
// lid lowered on the pile would meet them, but taking the rough surface as it is).
std::vector<int> packing_top_layer(const DiscPacking& packing,
                                   const DiscPackingParameters& parameters);

// External forces (F_x, F_y, torque) on each disc: its weight, plus an equal share of
// top_load × the packing's weight on each disc of the top layer.
std::vector<DiscVector> packing_external_forces(const DiscPacking& packing,
                                                const DiscPackingParameters& parameters);

// v_free = v + h M⁻¹ F_ext of each disc, with the discs at rest (v = 0).
std::vector<DiscVector> packing_free_velocities(const DiscPacking& packing,
                                                const DiscPackingParameters& parameters);

// The contact problem of one step from the packing: W, q with the gap term, μ per contact,
// a title and a description of the scene.
ContactProblem assemble_packing_problem(const DiscPacking& packing,
                                        const DiscPackingParameters& parameters);

// The packing's discs as free bodies of a time-stepping state under gravity (−y), at rest;
// `top_down`: numbered from the highest centre down (NSGS sweeps contacts by body a, so it then
// carries the weight from the free surface to the floor in one sweep), else in deposition order.
BodyState packing_body_state(const DiscPacking& packing, double gravity, bool top_down);

// generate_disc_packing, then assemble_packing_problem.
ContactProblem make_disc_packing_problem(const DiscPackingParameters& parameters = {});

}  // namespace delassus
