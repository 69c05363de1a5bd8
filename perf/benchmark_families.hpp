#pragma once
// The generated stress families of the benchmark driver (issue 7, the failure map): 2D disc
// contact problems built in memory, each family a sweep of one parameter that is known to break
// some strategy. Every point but `column` starts from one small box packing (problems/
// disc_packing.hpp: 120 discs of R̄ = 1 mm ± 20 %, 10 diameters wide, μ = 0.3, h = 1e-3 s, top
// load 10 packing weights, alert distance 1e-3 R̄; 233 contacts, 466 unknowns on 360 dofs) and
// changes one thing:
//   mass_ratio        odd-numbered discs (every other disc deposited: two interleaved
//                     populations) get mass and inertia × ratio, 1 … 1e7. A rigid model has no
//                     stiffness but M⁻¹: this is the stiffness contrast of W's blocks, and W's
//                     condition number grows with it;
//   friction          μ of every contact, 0 … 1, and 10 (the cone nearly a half-plane);
//   alert_distance    every pair within d · R̄ is a contact, 1e-3 … 1: from the touching pairs
//                     (1.3 unknowns per dof) to 363 contacts (2 unknowns per dof), W of rank
//                     ≤ 360 on up to 726 unknowns;
//   duplicated        every contact k times (1, 2, 4): rank(W) unchanged, unknowns × k, W exactly
//                     singular for k > 1;
//   time_step         h = 1e-2 … 1e-6 s: q = H v_free + g⁺/h changes scale and balance;
//   cohesive_contact  cohesive_contact_2d on every contact, pull-off force γ = k · m̄ g (m̄ g the
//                     mean disc weight), k = 0.1 … 1000, with the packing pulled apart (q → −q):
//                     small k lets contacts open, large k holds them all in tension;
//   cohesive_zone     cohesive_zone_2d bond on every contact (β = 1, S = t R̄, a predicted
//                     opening of 1e-3 R̄), C_n = C_t = 1e6 … 1e14 Pa/m, pulled apart as above:
//                     the springs' h² θ S C against the discs' masses, ≈ 1e-2 … 1e6;
//   column            n discs of R = 1 mm stacked in a channel exactly one diameter wide under
//                     a top load of 10 disc weights: each disc touches both walls and the disc
//                     below (or the floor), 3n contacts (6n unknowns) on 3n dofs — W has rank
//                     ≤ 3n, and the wall reactions are not unique.
// A point's problem is built only when it is solved (BenchmarkProblemSource::build).

#include "solvers/contact_problem.hpp"

#include <functional>
#include <string>
#include <vector>

namespace delassus::benchmark {

struct BenchmarkProblem {
  ContactProblem problem;
  int dofs = 0;  // velocity dofs of the bodies (0: unknown, e.g. an fclib file)
};

// One problem of a benchmark problem set: a file or a point of a generated family.
struct BenchmarkProblemSource {
  std::string name;       // unique, e.g. "mass_ratio=1e+03" or the file's name
  std::string family;     // "mass_ratio", …, or "fclib", "dump-packing", "dump-wear"
  std::string parameter;  // the swept parameter's name ("" for files)
  double value = 0.0;     // its value at this point
  std::function<BenchmarkProblem()> build;
};

// Names of the families above, in the order of the header comment.
std::vector<std::string> generated_family_names();

// Every point of the named families (all of them if `families` is empty). Throws Error naming
// an unknown family and the known ones.
std::vector<BenchmarkProblemSource> generated_families(const std::vector<std::string>& families);

// The column of `discs` discs described above (also used by the tests: its sizes are stated).
BenchmarkProblem disc_column_problem(int discs);

}  // namespace delassus::benchmark
