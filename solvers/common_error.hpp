#pragma once
// The common error of DESIGN.md, the accuracy axis of every chart and the one stopping test
// the framework trusts, whatever the strategy says:
//   F_α = r_α − P_{K_α}(r_α − (u_α + μ_α ‖u_t,α‖ e_n))   (natural map, De Saxcé shift, ρ = 1),
//   error = ‖F‖₂ / max(‖q‖, ‖r‖, ‖u‖),   u = W r + q,
// the formula of Siconos numerics 4.4 (fc3d_compute_error). Each law supplies its own F_α.
// One difference: Siconos skips the division when the normaliser is below DBL_EPSILON; we
// divide whenever it is positive, so the error stays relative (scale-free) on problems whose q
// is tiny (fc2d_granularflowonwall has ‖q‖ ≈ 4e-18).

#include "solvers/contact_problem.hpp"

namespace delassus {

struct ErrorBreakdown {
  double error = 0.0;          // the common error
  double residual_norm = 0.0;  // ‖F‖₂
  double normaliser = 0.0;     // max(‖q‖, ‖r‖, ‖u‖)
  bool finite = true;          // false if r or u holds NaN/Inf (then error is +inf)
};

// Common error of `impulse` for `problem`; computes u = W r + q into `velocity` (same layout).
ErrorBreakdown common_error(const ContactProblem& problem, Vec impulse, Vec velocity);

// The same when u = W r + q is already known (no matrix product).
ErrorBreakdown common_error_given_velocity(const ContactProblem& problem, Vec impulse,
                                           Vec velocity);

}  // namespace delassus
