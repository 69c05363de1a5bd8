// Contact problems with polyhedral laws as one LCP (solvers/forms/contact_lcp.hpp).

#include "problem_builders.hpp"
#include "solvers/forms/contact_lcp.hpp"
#include "solvers/vector_values.hpp"

#include <catch2/catch.hpp>

using namespace delassus;

TEST_CASE("the LCP form of a 2D contact problem is solved by its known solution", "[lcp]") {
  auto [problem, solution] = testing::known_problem(2, 13);
  const ContactLcp form = contact_problem_as_lcp(problem);
  REQUIRE(form.lcp.size() == 3 * problem.contacts());
  // z_α = (r_n, μ r_n + r_t, max(−u_t, 0)) from the known r and u = W r + q.
  OwnedVec impulse = testing::vector_from(solution, 2), velocity = create_impulse_vector(problem);
  DELASSUS_PETSC(MatMultAdd(problem.delassus(), impulse, problem.free_velocity(), velocity));
  const std::vector<double> u = vector_values(velocity);
  std::vector<double> z(form.lcp.size());
  for (PetscInt alpha = 0; alpha < problem.contacts(); ++alpha) {
    const double mu = problem.friction()[alpha];
    z[3 * alpha] = solution[2 * alpha];
    z[3 * alpha + 1] = mu * solution[2 * alpha] + solution[2 * alpha + 1];
    z[3 * alpha + 2] = std::max(-u[2 * alpha + 1], 0.0);
  }
  OwnedVec unknowns = vector_from_values(z, 1), slack = create_lcp_vector(form.lcp);
  CHECK(lcp_error(form.lcp, unknowns, slack).error <= 1e-14);
  for (double value : vector_values(slack)) CHECK(value >= -1e-12);

  // And back: r = P z is the solution.
  OwnedVec back = create_impulse_vector(problem);
  impulse_from_lcp_unknowns(form, unknowns, back);
  CHECK((testing::values_of(back) - solution).norm() <= 1e-15 * solution.norm());
  // The warm-start map recovers r's share of z.
  OwnedVec start = create_lcp_vector(form.lcp);
  lcp_unknowns_from_impulse(form, impulse, start);
  impulse_from_lcp_unknowns(form, start, back);
  CHECK((testing::values_of(back) - solution).norm() <= 1e-12 * solution.norm());
}

TEST_CASE("frictionless 3D contact has an LCP form, 3D friction does not", "[lcp]") {
  auto [frictionless, solution] = testing::known_problem(3, 17, {0.0, 0.0, 0.0, 0.0});
  const ContactLcp form = contact_problem_as_lcp(frictionless);
  CHECK(form.lcp.size() == frictionless.contacts());
  std::vector<double> z(frictionless.contacts());
  for (PetscInt alpha = 0; alpha < frictionless.contacts(); ++alpha) z[alpha] = solution[3 * alpha];
  OwnedVec unknowns = vector_from_values(z, 1), slack = create_lcp_vector(form.lcp);
  CHECK(lcp_error(form.lcp, unknowns, slack).error <= 1e-14);

  auto [frictional, unused] = testing::known_problem(3, 17, {0.0, 0.5});
  REQUIRE_THROWS_WITH(contact_problem_as_lcp(frictional),
                      Catch::Contains("contact 1") && Catch::Contains("no LCP form"));
}
