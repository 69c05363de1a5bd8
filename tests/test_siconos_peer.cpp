// The Siconos peer adapter (perf/siconos_peer.hpp): Siconos and we agree on the sign and the
// ordering of r and u, every solver's answer is scored by our error, and what Siconos cannot
// solve is refused with a clear error.

#include "perf/siconos_peer.hpp"
#include "problem_builders.hpp"

#include "laws/cohesive_contact_law.hpp"
#include "solvers/common_error.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace delassus;
using namespace delassus::testing;

namespace {

double our_error(const ContactProblem& problem, const std::vector<double>& impulse) {
  OwnedVec r = vector_from_values(impulse, problem.dimension());
  OwnedVec u = create_impulse_vector(problem);
  return common_error(problem, r, u).error;
}

}  // namespace

TEST_CASE("Siconos and we agree on signs: one disc resting on a floor", "[siconos_peer]") {
  // A disc of mass m at rest on a floor for one step h under gravity g: the floor's normal
  // impulse must cancel the gravity impulse, r_n = m g h, with no friction impulse.
  const double mass = 2.0, gravity = 9.81, step = 1e-3, radius = 0.1;
  const double inertia = 0.5 * mass * radius * radius;
  for (int dimension : {2, 3}) {
    Eigen::MatrixXd delassus = Eigen::MatrixXd::Zero(dimension, dimension);
    delassus(0, 0) = 1.0 / mass;
    for (int k = 1; k < dimension; ++k) delassus(k, k) = 1.0 / mass + radius * radius / inertia;
    Eigen::VectorXd free_velocity = Eigen::VectorXd::Zero(dimension);
    free_velocity[0] = -gravity * step;
    const ContactProblem problem = dense_problem(dimension, delassus, free_velocity, {0.5});
    for (const std::string& solver : peer::siconos_solvers_for(problem)) {
      INFO("dimension " << dimension << ", solver " << solver);
      const peer::PeerRun run = peer::solve_with_siconos(problem, solver, 1e-12, 1000);
      REQUIRE(run.impulse.size() == static_cast<std::size_t>(dimension));
      CHECK(run.solver == solver);
      CHECK(run.impulse[0] == Approx(mass * gravity * step).epsilon(1e-10));
      for (int k = 1; k < dimension; ++k) CHECK(std::abs(run.impulse[k]) < 1e-14);
      CHECK(our_error(problem, run.impulse) <= 1e-10);
      CHECK(run.seconds >= 0.0);
    }
  }
}

TEST_CASE("Every Siconos solver finds the known solution, scored by our error", "[siconos_peer]") {
  for (int dimension : {2, 3}) {
    const KnownProblem known = known_problem(dimension, 7);
    for (const std::string& solver : peer::siconos_solvers_for(known.problem)) {
      if (solver == "fc2d_lemke") continue;  // wrong on this problem: the next test case
      INFO("dimension " << dimension << ", solver " << solver);
      const peer::PeerRun run = peer::solve_with_siconos(known.problem, solver, 1e-12, 10000);
      const Eigen::Map<const Eigen::VectorXd> impulse(run.impulse.data(), run.impulse.size());
      CHECK(our_error(known.problem, run.impulse) <= 1e-8);
      CHECK((impulse - known.solution).norm() <= 1e-6 * known.solution.norm());
    }
  }
}

TEST_CASE("Siconos 4.4 fc2d Lemke says it converged where only our error says it did not",
          "[siconos_peer]") {
  // fc2d_lexicolemke.c compares its error with iparam[0] (the pivot budget) instead of the
  // tolerance, so info = 0 at any error below 10000. On this problem its answer is 0.4 % off
  // (error 4e-3 in its measure and ours) — why the table scores every answer itself.
  const KnownProblem known = known_problem(2, 7);
  const peer::PeerRun run = peer::solve_with_siconos(known.problem, "fc2d_lemke", 1e-12, 10000);
  CHECK(run.siconos_info == 0);
  CHECK(run.siconos_error > 1e-6);
  CHECK(our_error(known.problem, run.impulse) > 1e-6);
}

TEST_CASE("The Siconos peer lists its solvers by dimension and refuses the others",
          "[siconos_peer]") {
  const KnownProblem planar = known_problem(2, 3);
  CHECK(peer::siconos_solvers_for(planar.problem) ==
        std::vector<std::string>{"fc2d_nsgs", "fc2d_lemke"});
  const KnownProblem spatial = known_problem(3, 3);
  CHECK(peer::siconos_solvers_for(spatial.problem) ==
        std::vector<std::string>{"fc3d_nsgs", "fc3d_nsn_ac", "fc3d_prox"});
  CHECK_THROWS_WITH(peer::solve_with_siconos(planar.problem, "fc3d_prox", 1e-8, 100),
                    Catch::Contains("does not exist for a 2D problem") &&
                        Catch::Contains("fc2d_nsgs, fc2d_lemke"));
  CHECK_THROWS_WITH(peer::solve_with_siconos(planar.problem, "fc2d_nsgs", 0.0, 100),
                    Catch::Contains("tolerance"));
}

TEST_CASE("The Siconos peer refuses laws other than Signorini-Coulomb", "[siconos_peer]") {
  KnownProblem known = known_problem(2, 5, {0.3, 0.4});
  CohesiveContactParameters parameters;
  parameters.force = 1.0;
  parameters.distance = 1e-3;
  parameters.friction = 0.4;
  LawTable laws = {ContactProblem::signorini_coulomb(2),
                   std::make_shared<CohesiveContactLaw2D>(parameters, 1e-3)};
  known.problem.set_laws(laws, {0, 1});
  CHECK_THROWS_WITH(peer::solve_with_siconos(known.problem, "fc2d_nsgs", 1e-8, 100),
                    Catch::Contains("contact 1 has law cohesive_contact_2d") &&
                        Catch::Contains("Signorini-Coulomb"));
}
