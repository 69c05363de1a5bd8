#pragma once
// The peer library, side by side (issue 7, part 3): Siconos numerics 4.4 run on the same
// in-memory ContactProblem as our strategies. Its answer is only an impulse here; whether it
// solves the problem is for our common error (solvers/common_error.hpp) to say, never for
// Siconos' return code: its 4.4 fc2d Lemke compares the error with iparam[0] instead of the
// tolerance (fc2d_lexicolemke.c) and so reports success at any error below its pivot budget.
//
// Conventions agree with ours and with fclib: u = W r + q, per contact normal first, then
// tangential (2D: r_n, r_t; 3D: r_n, r_t1, r_t2), μ per contact (checked on one disc on a
// floor in tests/test_siconos_peer.cpp: W = 1/m, q = −g h gives r_n = m g h).
//
// Storage handed to Siconos, the one each solver is written for: sparse-block (SBM, what
// Siconos' own fclib reader builds, blocks of dimension × dimension) for fc2d_nsgs and every
// fc3d solver; dense (column major) for fc2d_lemke, whose fc2d_tolcp reads only dense storage
// (the driver would otherwise densify inside the timed call).
//
// Linked only from perf/ and tests/, never from the core libraries.

#include "solvers/contact_problem.hpp"

#include <string>
#include <vector>

namespace delassus::peer {

struct PeerRun {
  std::string solver;          // "fc2d_nsgs", "fc2d_lemke", "fc3d_nsgs", "fc3d_nsn_ac", "fc3d_prox"
  int siconos_info = -1;       // what Siconos returned (0 = it says converged) — not trusted
  double siconos_error = 0.0;  // its own error measure (dparam[SICONOS_DPARAM_RESIDU])
  int iterations = 0;          // iparam[SICONOS_IPARAM_ITER_DONE] (Lemke: pivots)
  double seconds = 0.0;        // wall time of the Siconos driver call only
  double conversion_seconds = 0.0;  // W, q, μ into Siconos' structures (not in `seconds`)
  std::vector<double> impulse;      // r, in our layout (per contact: normal first, then tangential)
};

// The Siconos solvers that take a problem of this dimension: 2D fc2d_nsgs, fc2d_lemke;
// 3D fc3d_nsgs, fc3d_nsn_ac, fc3d_prox.
std::vector<std::string> siconos_solvers_for(const ContactProblem& problem);

// Runs Siconos' `solver` on `problem` from r = 0, with its tolerance and iteration budget set
// to `tolerance` and `max_iterations` (sweeps, pivots or Newton steps, as the solver counts).
// Throws Error for a solver that does not exist for the problem's dimension, and for a
// problem whose laws are not all Signorini–Coulomb (the only law Siconos' fc2d/fc3d solve).
PeerRun solve_with_siconos(const ContactProblem& problem, const std::string& solver,
                           double tolerance, int max_iterations);

}  // namespace delassus::peer
