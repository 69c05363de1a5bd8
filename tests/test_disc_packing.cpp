// The disc packing problem and the assembly under it: disc inertia, contact kinematics, W and q
// checked against hand formulas and against a dense H M⁻¹ Hᵀ, and the generated packing's
// geometry (no overlap, contact set, support, determinism).

#include "assembly/contact_kinematics.hpp"
#include "assembly/delassus_assembly.hpp"
#include "assembly/disc.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/error.hpp"

#include "problem_builders.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

using namespace delassus;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

using delassus::testing::dense;

namespace {

Eigen::VectorXd dense(Vec vector) {
  PetscInt length = 0;
  VecGetSize(vector, &length);
  const PetscScalar* values = nullptr;
  VecGetArrayRead(vector, &values);
  Eigen::VectorXd result = Eigen::Map<const Eigen::VectorXd>(values, length);
  VecRestoreArrayRead(vector, &values);
  return result;
}

// H as a dense (2 · contacts) × (3 · bodies) matrix: u = H v.
Eigen::MatrixXd dense_jacobian(const std::vector<ContactJacobian>& contacts, int bodies) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2 * contacts.size(), kDiscDofs * bodies);
  for (std::size_t alpha = 0; alpha < contacts.size(); ++alpha) {
    const ContactJacobian& contact = contacts[alpha];
    h.block<2, kDiscDofs>(2 * alpha, kDiscDofs * contact.body_a) = contact.block_a;
    if (contact.body_b != kFixedBody)
      h.block<2, kDiscDofs>(2 * alpha, kDiscDofs * contact.body_b) = -contact.block_b;
  }
  return h;
}

ContactJacobian between(PetscInt a, PetscInt b,
                        const ContactJacobianBlock& block_a = ContactJacobianBlock::Zero(),
                        const ContactJacobianBlock& block_b = ContactJacobianBlock::Zero()) {
  ContactJacobian contact;
  contact.body_a = a;
  contact.body_b = b;
  contact.block_a = block_a;
  contact.block_b = block_b;
  return contact;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Velocity of the material point x of a body at `centre` moving with (v_x, v_y, ω).
Eigen::Vector2d point_velocity(const DiscVector& v, const Eigen::Vector2d& centre,
                               const Eigen::Vector2d& x) {
  const Eigen::Vector2d r = x - centre;
  return Eigen::Vector2d(v.x(), v.y()) + v.z() * Eigen::Vector2d(-r.y(), r.x());
}

DiscPackingParameters small_packing_parameters() {
  DiscPackingParameters parameters;
  parameters.discs = 50;
  parameters.box_width = 8.0;
  parameters.seed = 7;
  return parameters;
}

struct AssembledPacking {
  DiscPacking packing;
  std::vector<ContactKinematics> kinematics;
  std::vector<ContactJacobian> jacobians;
  std::vector<DiscVector> inverse_masses;
};

AssembledPacking assemble(const DiscPackingParameters& parameters) {
  AssembledPacking result;
  result.packing = generate_disc_packing(parameters);
  result.kinematics = packing_contact_kinematics(result.packing);
  result.jacobians = packing_contact_jacobians(result.packing, result.kinematics);
  for (const Disc& disc : result.packing.discs)
    result.inverse_masses.push_back(disc.inverse_mass());
  return result;
}

// Every pair (body a, wall?, body b) with a gap below the alert distance, by brute force.
std::vector<PackingContact> brute_force_contacts(const DiscPacking& packing) {
  std::vector<PackingContact> contacts;
  const auto count = static_cast<int>(packing.discs.size());
  for (int i = 0; i < count; ++i) {
    for (int w = 0; w < static_cast<int>(packing.walls.size()); ++w)
      if (disc_wall_kinematics(packing.centres[i], packing.discs[i].radius, packing.walls[w]).gap <
          packing.alert_distance)
        contacts.push_back({i, w, true});
    for (int j = 0; j < i; ++j)
      if (disc_disc_kinematics(packing.centres[i], packing.discs[i].radius, packing.centres[j],
                               packing.discs[j].radius)
              .gap < packing.alert_distance)
        contacts.push_back({i, j, false});
  }
  return contacts;
}

}  // namespace

TEST_CASE("a disc's mass and moment of inertia come from radius, density and depth", "[assembly]") {
  const double radius = 1e-3, density = 2600.0, depth = 1e-3;
  const Disc disc = make_disc(radius, density, depth);
  const double mass = density * std::numbers::pi * radius * radius * depth;
  CHECK_THAT(disc.mass, WithinRel(mass, 1e-15));
  CHECK_THAT(disc.moment_of_inertia, WithinRel(0.5 * mass * radius * radius, 1e-15));
  CHECK(disc.radius == radius);
  const DiscVector inverse = disc.inverse_mass();
  CHECK_THAT(inverse(0), WithinRel(1.0 / mass, 1e-15));
  CHECK_THAT(inverse(1), WithinRel(1.0 / mass, 1e-15));
  CHECK_THAT(inverse(2), WithinRel(2.0 / (mass * radius * radius), 1e-15));
  CHECK_THROWS_AS(make_disc(0.0, density, depth), Error);
  CHECK_THROWS_AS(make_disc(radius, -1.0, depth), Error);
  CHECK_THROWS_AS(make_disc(radius, density, std::nan("")), Error);
}

TEST_CASE("two discs along x: normal from b to a, gap, midpoint and H blocks", "[assembly]") {
  const double ra = 1.0, rb = 0.5, gap = 0.1;
  const Eigen::Vector2d xb(2.0, 3.0), xa = xb + Eigen::Vector2d(ra + rb + gap, 0.0);
  const ContactKinematics contact = disc_disc_kinematics(xa, ra, xb, rb);
  CHECK(contact.normal.isApprox(Eigen::Vector2d(1.0, 0.0)));
  CHECK(contact.tangent.isApprox(Eigen::Vector2d(0.0, 1.0)));
  CHECK_THAT(contact.gap, WithinAbs(gap, 1e-15));
  CHECK(contact.point.isApprox(xb + Eigen::Vector2d(rb + 0.5 * gap, 0.0)));
  ContactJacobianBlock expected_a, expected_b;
  expected_a << 1, 0, 0, 0, 1, -(ra + 0.5 * gap);
  expected_b << 1, 0, 0, 0, 1, rb + 0.5 * gap;
  CHECK((contact.block_a - expected_a).norm() < 1e-15);
  CHECK((contact.block_b - expected_b).norm() < 1e-15);
  CHECK_THROWS_AS(disc_disc_kinematics(xa, ra, xa, rb), Error);
}

TEST_CASE("H maps the bodies' velocities to the relative velocity at the contact point",
          "[assembly]") {
  const Eigen::Vector2d xa(0.3, -0.2), xb(-0.4, 0.5);
  const double ra = 0.6, rb = 0.35;
  const ContactKinematics contact = disc_disc_kinematics(xa, ra, xb, rb);
  CHECK_THAT(contact.normal.norm(), WithinAbs(1.0, 1e-15));
  CHECK(contact.normal.isApprox((xa - xb).normalized()));
  CHECK(contact.tangent.isApprox(Eigen::Vector2d(-contact.normal.y(), contact.normal.x())));
  CHECK_THAT(contact.gap, WithinAbs((xa - xb).norm() - ra - rb, 1e-15));
  const DiscVector va(0.7, -1.1, 2.3), vb(-0.2, 0.4, -1.7);
  const Eigen::Vector2d relative =
      point_velocity(va, xa, contact.point) - point_velocity(vb, xb, contact.point);
  const Eigen::Vector2d u = contact.block_a * va - contact.block_b * vb;
  CHECK_THAT(u(0), WithinAbs(relative.dot(contact.normal), 1e-14));
  CHECK_THAT(u(1), WithinAbs(relative.dot(contact.tangent), 1e-14));
}

TEST_CASE("a disc against a wall: the wall's normal, the gap to the plane, no H_b", "[assembly]") {
  const double radius = 0.5, gap = 0.01;
  const Wall floor{Eigen::Vector2d(0.0, -1.0), Eigen::Vector2d::UnitY()};
  const Eigen::Vector2d centre(2.0, -1.0 + radius + gap);
  const ContactKinematics contact = disc_wall_kinematics(centre, radius, floor);
  CHECK(contact.normal == Eigen::Vector2d::UnitY());
  CHECK(contact.tangent == Eigen::Vector2d(-1.0, 0.0));
  CHECK_THAT(contact.gap, WithinAbs(gap, 1e-15));
  CHECK(contact.point.isApprox(Eigen::Vector2d(2.0, -1.0 + 0.5 * gap)));
  const DiscVector v(0.3, -0.8, 1.9);
  const Eigen::Vector2d velocity = point_velocity(v, centre, contact.point);
  const Eigen::Vector2d u = contact.block_a * v;
  CHECK_THAT(u(0), WithinAbs(velocity.y(), 1e-15));
  CHECK_THAT(u(1), WithinAbs(-velocity.x(), 1e-15));
  CHECK(contact.block_b.isZero());
  CHECK_THROWS_AS(disc_wall_kinematics(centre, radius, Wall{floor.point, 2.0 * floor.normal}),
                  Error);
}

TEST_CASE("W of two touching discs by hand: W_nn = 1/m_a + 1/m_b, W_tt adds R²/I, W_nt = 0",
          "[assembly]") {
  const Disc a = make_disc(1.2e-3, 2600.0, 1e-3), b = make_disc(0.8e-3, 2600.0, 1e-3);
  // Along x, then along an arbitrary direction: W's block does not depend on the frame.
  for (const Eigen::Vector2d& direction :
       {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.6, -0.8), Eigen::Vector2d(-0.28, 0.96)}) {
    const Eigen::Vector2d xb(0.01, 0.02), xa = xb + (a.radius + b.radius) * direction;
    const ContactKinematics kinematics = disc_disc_kinematics(xa, a.radius, xb, b.radius);
    const std::vector<ContactJacobian> contacts = {
        between(0, 1, kinematics.block_a, kinematics.block_b)};
    const std::vector<DiscVector> inverse_masses = {a.inverse_mass(), b.inverse_mass()};
    const OwnedMat w = assemble_delassus(inverse_masses, contacts);
    const Eigen::MatrixXd block = dense(w);
    const double nn = 1.0 / a.mass + 1.0 / b.mass;
    const double tt =
        nn + a.radius * a.radius / a.moment_of_inertia + b.radius * b.radius / b.moment_of_inertia;
    CHECK_THAT(block(0, 0), WithinRel(nn, 1e-14));
    CHECK_THAT(block(1, 1), WithinRel(tt, 1e-14));
    CHECK_THAT(block(0, 1), WithinAbs(0.0, 1e-14 * tt));
    CHECK(block(1, 0) == block(0, 1));
    PetscInt block_size = 0;
    MatGetBlockSize(w, &block_size);
    CHECK(block_size == 2);
  }
}

TEST_CASE("W of a disc on the floor is that one body's: diag(1/m, 1/m + R²/I) = diag(1, 3)/m",
          "[assembly]") {
  const Disc disc = make_disc(1e-3, 2600.0, 1e-3);
  const Eigen::Vector2d centre(0.5e-2, disc.radius);
  const ContactKinematics kinematics = disc_wall_kinematics(centre, disc.radius, Wall{});
  const std::vector<ContactJacobian> contacts = {between(0, kFixedBody, kinematics.block_a)};
  const std::vector<DiscVector> inverse_masses = {disc.inverse_mass()};
  const Eigen::MatrixXd w = dense(assemble_delassus(inverse_masses, contacts));
  CHECK_THAT(w(0, 0), WithinRel(1.0 / disc.mass, 1e-14));
  CHECK_THAT(w(1, 1), WithinRel(3.0 / disc.mass, 1e-14));
  CHECK(w(0, 1) == 0.0);
  CHECK(w(1, 0) == 0.0);
}

TEST_CASE("W couples a floor contact and the contact above it through the shared disc",
          "[assembly]") {
  // Disc 0 on the floor (contact 0, a = 0), disc 1 on top of it (contact 1, a = 1, b = 0).
  const Disc lower = make_disc(1e-3, 2600.0, 1e-3), upper = make_disc(0.7e-3, 2600.0, 1e-3);
  const Eigen::Vector2d x0(0.0, lower.radius), x1(0.0, 2.0 * lower.radius + upper.radius);
  const ContactKinematics floor = disc_wall_kinematics(x0, lower.radius, Wall{});
  const ContactKinematics stack = disc_disc_kinematics(x1, upper.radius, x0, lower.radius);
  const std::vector<ContactJacobian> contacts = {between(0, kFixedBody, floor.block_a),
                                                 between(1, 0, stack.block_a, stack.block_b)};
  const std::vector<DiscVector> inverse_masses = {lower.inverse_mass(), upper.inverse_mass()};
  const Eigen::MatrixXd w = dense(assemble_delassus(inverse_masses, contacts));
  // A push r_n on contact 1 drives disc 0 down: u_n of the floor contact −r_n/m_0; a tangential
  // push at disc 0's top spins it so that its bottom moves the other way: (−1/m + R²/I) = 1/m.
  CHECK_THAT(w(0, 2), WithinRel(-1.0 / lower.mass, 1e-14));
  CHECK_THAT(w(1, 3), WithinRel(1.0 / lower.mass, 1e-14));
  CHECK_THAT(w(0, 3), WithinAbs(0.0, 1e-14 / lower.mass));
  CHECK_THAT(w(1, 2), WithinAbs(0.0, 1e-14 / lower.mass));
  CHECK(w == w.transpose());
  CHECK_THAT(w(2, 2), WithinRel(1.0 / lower.mass + 1.0 / upper.mass, 1e-14));
}

TEST_CASE("W of a small packing equals a dense H M⁻¹ Hᵀ and is symmetric positive semidefinite",
          "[assembly]") {
  const AssembledPacking setup = assemble(small_packing_parameters());
  const auto bodies = static_cast<int>(setup.packing.discs.size());
  REQUIRE(bodies == 50);
  REQUIRE(setup.jacobians.size() > 50);
  const Eigen::MatrixXd h = dense_jacobian(setup.jacobians, bodies);
  Eigen::VectorXd inverse_mass(kDiscDofs * bodies);
  for (int k = 0; k < bodies; ++k)
    inverse_mass.segment<kDiscDofs>(kDiscDofs * k) = setup.inverse_masses[k];
  const Eigen::MatrixXd expected = h * inverse_mass.asDiagonal() * h.transpose();

  DelassusAssembly assembly(bodies, setup.jacobians);
  OwnedMat matrix = assembly.create_matrix();
  assembly.fill(matrix, setup.inverse_masses, setup.jacobians);
  const Eigen::MatrixXd w = dense(matrix);

  const double scale = expected.cwiseAbs().maxCoeff();
  CHECK((w - expected).cwiseAbs().maxCoeff() <= 1e-14 * scale);
  CHECK(w == w.transpose());

  // Exact preallocation: every stored entry is a structural one of H M⁻¹ Hᵀ's block pattern.
  MatInfo info;
  MatGetInfo(matrix, MAT_LOCAL, &info);
  CHECK(info.nz_used == info.nz_allocated);
  CHECK(info.mallocs == 0.0);
  CHECK(static_cast<PetscInt>(info.nz_used) == assembly.nonzeros());
  PetscInt blocks = 0;
  const auto m = static_cast<Eigen::Index>(setup.jacobians.size());
  for (Eigen::Index alpha = 0; alpha < m; ++alpha)
    for (Eigen::Index beta = 0; beta < m; ++beta) {
      const auto& x = setup.jacobians[alpha];
      const auto& y = setup.jacobians[beta];
      const bool shared =
          x.body_a == y.body_a || x.body_a == y.body_b ||
          (x.body_b != kFixedBody && (x.body_b == y.body_a || x.body_b == y.body_b));
      blocks += shared;
    }
  CHECK(assembly.block_nonzeros() == blocks);

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(w, Eigen::EigenvaluesOnly);
  const double largest = eigen.eigenvalues().maxCoeff();
  CHECK(largest > 0.0);
  CHECK(eigen.eigenvalues().minCoeff() >= -1e-12 * largest);
}

TEST_CASE("q = H v_free + max(g, 0)/h e_n, with v_free = h M⁻¹ F_ext from rest", "[assembly]") {
  const DiscPackingParameters parameters = small_packing_parameters();
  const AssembledPacking setup = assemble(parameters);
  const auto bodies = static_cast<int>(setup.packing.discs.size());
  const std::vector<DiscVector> free = packing_free_velocities(setup.packing, parameters);
  const std::vector<DiscVector> forces = packing_external_forces(setup.packing, parameters);
  Eigen::VectorXd v_free(kDiscDofs * bodies);
  for (int k = 0; k < bodies; ++k) {
    v_free.segment<kDiscDofs>(kDiscDofs * k) = free[k];
    CHECK(free[k].isApprox(parameters.time_step * setup.inverse_masses[k].cwiseProduct(forces[k])));
  }
  Eigen::VectorXd expected = dense_jacobian(setup.jacobians, bodies) * v_free;
  for (std::size_t alpha = 0; alpha < setup.kinematics.size(); ++alpha)
    expected(2 * alpha) += std::max(setup.kinematics[alpha].gap, 0.0) / parameters.time_step;

  const ContactProblem problem = assemble_packing_problem(setup.packing, parameters);
  const Eigen::VectorXd q = dense(problem.free_velocity());
  CHECK((q - expected).cwiseAbs().maxCoeff() <= 1e-14 * expected.cwiseAbs().maxCoeff());
  CHECK(
      (dense(problem.delassus()) - dense(assemble_delassus(setup.inverse_masses, setup.jacobians)))
          .cwiseAbs()
          .maxCoeff() == 0.0);
}

TEST_CASE("under gravity alone the floor contacts are compressed, the others not", "[assembly]") {
  DiscPackingParameters parameters = small_packing_parameters();
  parameters.top_load = 0.0;
  const AssembledPacking setup = assemble(parameters);
  const Eigen::VectorXd q =
      dense(assemble_packing_problem(setup.packing, parameters).free_velocity());
  const double hg = parameters.time_step * parameters.gravity;
  int floor_contacts = 0;
  for (std::size_t alpha = 0; alpha < setup.packing.contacts.size(); ++alpha) {
    const PackingContact& contact = setup.packing.contacts[alpha];
    const double gap_term = std::max(setup.kinematics[alpha].gap, 0.0) / parameters.time_step;
    if (contact.against_wall && contact.other == kFloorWall) {
      ++floor_contacts;
      CHECK(q(2 * alpha) < 0.0);
      CHECK_THAT(q(2 * alpha), WithinAbs(-hg + gap_term, 1e-15));
    } else {
      // All discs fall alike, so a disc–disc or side-wall contact closes at no speed.
      CHECK_THAT(q(2 * alpha), WithinAbs(gap_term, 1e-15));
    }
  }
  CHECK(floor_contacts >= 3);
}

TEST_CASE("the top load compresses the contacts that carry the top layer", "[assembly]") {
  const DiscPackingParameters parameters = small_packing_parameters();
  const AssembledPacking setup = assemble(parameters);
  const std::vector<int> layer = packing_top_layer(setup.packing, parameters);
  REQUIRE(!layer.empty());
  const std::set<int> loaded(layer.begin(), layer.end());
  const Eigen::VectorXd q =
      dense(assemble_packing_problem(setup.packing, parameters).free_velocity());
  int supporting = 0;
  for (std::size_t alpha = 0; alpha < setup.packing.contacts.size(); ++alpha) {
    const PackingContact& contact = setup.packing.contacts[alpha];
    const bool below_a_loaded_disc = loaded.count(contact.disc) &&
                                     setup.kinematics[alpha].normal.y() > 0.0 &&
                                     (contact.against_wall || !loaded.count(contact.other));
    if (!below_a_loaded_disc) continue;
    ++supporting;
    CHECK(q(2 * alpha) < 0.0);
  }
  CHECK(supporting > 0);

  // The extra load is top_load × the packing's weight, equally shared.
  const std::vector<DiscVector> forces = packing_external_forces(setup.packing, parameters);
  double weight = 0.0, total = 0.0;
  for (std::size_t k = 0; k < forces.size(); ++k) {
    weight += setup.packing.discs[k].mass * parameters.gravity;
    total -= forces[k].y();
    CHECK(forces[k].x() == 0.0);
    CHECK(forces[k].z() == 0.0);
  }
  CHECK_THAT(total, WithinRel((1.0 + parameters.top_load) * weight, 1e-12));
}

TEST_CASE("a refill on the kept pattern rewrites W in place", "[assembly]") {
  const AssembledPacking setup = assemble(small_packing_parameters());
  const auto bodies = static_cast<PetscInt>(setup.packing.discs.size());
  DelassusAssembly assembly(bodies, setup.jacobians);
  OwnedMat matrix = assembly.create_matrix();
  assembly.fill(matrix, setup.inverse_masses, setup.jacobians);
  const Eigen::MatrixXd before = dense(matrix);

  std::vector<DiscVector> lighter = setup.inverse_masses;
  for (DiscVector& inverse : lighter) inverse *= 2.0;
  assembly.fill(matrix, lighter, setup.jacobians);
  CHECK((dense(matrix) - 2.0 * before).cwiseAbs().maxCoeff() == 0.0);
  MatInfo info;
  MatGetInfo(matrix, MAT_LOCAL, &info);
  CHECK(static_cast<PetscInt>(info.nz_used) == assembly.nonzeros());
  CHECK(info.mallocs == 0.0);

  std::vector<ContactJacobian> other = setup.jacobians;
  std::swap(other.front().body_a, other.back().body_a);
  if (other.front().body_a != setup.jacobians.front().body_a)
    CHECK_THROWS_AS(assembly.fill(matrix, setup.inverse_masses, other), Error);
  other.pop_back();
  CHECK_THROWS_AS(assembly.fill(matrix, setup.inverse_masses, other), Error);
  CHECK_THROWS_AS(assembly.fill(matrix, std::vector<DiscVector>(3), setup.jacobians), Error);
}

TEST_CASE("the Delassus assembly refuses contacts between impossible bodies", "[assembly]") {
  const std::vector<ContactJacobian> self = {between(1, 1)};
  const std::vector<ContactJacobian> out_of_range = {between(0, 5)};
  const std::vector<ContactJacobian> fixed_a = {between(kFixedBody, 0)};
  CHECK_THROWS_AS(DelassusAssembly(3, self), Error);
  CHECK_THROWS_AS(DelassusAssembly(3, out_of_range), Error);
  CHECK_THROWS_AS(DelassusAssembly(3, fixed_a), Error);
  const std::vector<ContactJacobian> none;
  const DelassusAssembly empty(3, none);
  CHECK(empty.block_nonzeros() == 0);
}

TEST_CASE("the default disc packing: geometry, contact set, support and determinism",
          "[assembly]") {
  const DiscPackingParameters parameters;
  const DiscPacking packing = generate_disc_packing(parameters);
  const auto count = static_cast<int>(packing.discs.size());
  const double radius = parameters.mean_radius;
  REQUIRE(count == 1500);
  REQUIRE(packing.walls.size() == 3);
  CHECK_THAT(packing.box_width, WithinRel(parameters.box_width * 2.0 * radius, 1e-15));

  SECTION("radii in range, no overlap beyond 1e-9 R") {
    double smallest_gap = 1.0;
    for (int i = 0; i < count; ++i) {
      const double r = packing.discs[i].radius;
      CHECK(r >= radius * (1.0 - parameters.polydispersity));
      CHECK(r <= radius * (1.0 + parameters.polydispersity));
      for (const Wall& wall : packing.walls)
        smallest_gap =
            std::min(smallest_gap, disc_wall_kinematics(packing.centres[i], r, wall).gap);
      for (int j = 0; j < i; ++j)
        smallest_gap = std::min(
            smallest_gap,
            disc_disc_kinematics(packing.centres[i], r, packing.centres[j], packing.discs[j].radius)
                .gap);
    }
    CHECK(smallest_gap >= -1e-9 * radius);
  }

  SECTION("the contacts are exactly the pairs within the alert distance, two per disc") {
    std::vector<PackingContact> expected = brute_force_contacts(packing);
    const auto key = [](const PackingContact& c) {
      return std::make_tuple(c.disc, !c.against_wall, c.other);
    };
    std::sort(expected.begin(), expected.end(),
              [&](const auto& x, const auto& y) { return key(x) < key(y); });
    CHECK(packing.contacts == expected);
    CHECK_THAT(packing.alert_distance, WithinRel(parameters.alert_distance * radius, 1e-15));
    // Every disc came to rest on two supports placed before it, or on the floor alone.
    int on_floor = 0;
    for (const PackingContact& contact : packing.contacts)
      on_floor += contact.against_wall && contact.other == kFloorWall;
    CHECK(static_cast<int>(packing.contacts.size()) >= 2 * count - on_floor);
    CHECK(packing.contacts.size() >= 2500);
    CHECK(packing.contacts.size() <= 3500);
    for (const PackingContact& contact : packing.contacts)
      if (!contact.against_wall) CHECK(contact.other < contact.disc);
  }

  SECTION("every disc rests: gravity is carried by the cone of its contact normals") {
    std::vector<std::vector<Eigen::Vector2d>> normals(count);  // pointing into each disc
    const std::vector<ContactKinematics> kinematics = packing_contact_kinematics(packing);
    for (std::size_t alpha = 0; alpha < packing.contacts.size(); ++alpha) {
      const PackingContact& contact = packing.contacts[alpha];
      normals[contact.disc].push_back(kinematics[alpha].normal);
      if (!contact.against_wall) normals[contact.other].push_back(-kinematics[alpha].normal);
    }
    int unsupported = 0, nothing_below = 0;
    for (int i = 0; i < count; ++i) {
      bool below = false, carried = false;
      for (const Eigen::Vector2d& n : normals[i]) {
        below = below || n.y() > 0.0;
        carried = carried || (n.x() == 0.0 && n.y() > 0.0);
        for (const Eigen::Vector2d& m : normals[i])
          carried = carried || (n.x() > 0.0 && m.x() < 0.0 && cross(n, m) > 0.0);
      }
      nothing_below += !below;
      unsupported += !carried;
    }
    CHECK(nothing_below == 0);
    CHECK(unsupported == 0);
  }

  SECTION("the same seed gives the same packing, another seed another one") {
    const DiscPacking again = generate_disc_packing(parameters);
    CHECK(again.centres == packing.centres);
    CHECK(again.contacts == packing.contacts);
    bool same_radii = true;
    for (int i = 0; i < count; ++i)
      same_radii = same_radii && again.discs[i].radius == packing.discs[i].radius;
    CHECK(same_radii);
    DiscPackingParameters other = parameters;
    other.seed = parameters.seed + 1;
    const DiscPacking different = generate_disc_packing(other);
    CHECK(different.centres != packing.centres);
  }

  SECTION("the contact problem: sizes, μ, exact pattern, valid, described") {
    const ContactProblem problem = assemble_packing_problem(packing, parameters);
    CHECK(problem.dimension() == 2);
    CHECK(problem.contacts() == static_cast<PetscInt>(packing.contacts.size()));
    CHECK(std::all_of(problem.friction().begin(), problem.friction().end(),
                      [&](double mu) { return mu == parameters.friction; }));
    const std::vector<ContactJacobian> jacobians =
        packing_contact_jacobians(packing, packing_contact_kinematics(packing));
    const DelassusAssembly assembly(count, jacobians);
    CHECK(problem.stored_nonzeros() == assembly.nonzeros());
    CHECK_NOTHROW(problem.validate());
    CHECK(problem.title.find("1500 discs") != std::string::npos);
    CHECK(!problem.description.empty());
    PetscBool known = PETSC_FALSE, symmetric = PETSC_FALSE;
    MatIsSymmetricKnown(problem.delassus(), &known, &symmetric);
    CHECK(known == PETSC_TRUE);
    CHECK(symmetric == PETSC_TRUE);
  }
}

TEST_CASE("disc packing parameters out of range are refused", "[assembly]") {
  const auto refused = [](auto change) {
    DiscPackingParameters parameters;
    parameters.discs = 10;
    change(parameters);
    CHECK_THROWS_AS(generate_disc_packing(parameters), Error);
  };
  refused([](DiscPackingParameters& p) { p.discs = 0; });
  refused([](DiscPackingParameters& p) { p.mean_radius = -1.0; });
  refused([](DiscPackingParameters& p) { p.polydispersity = 1.0; });
  refused([](DiscPackingParameters& p) { p.box_width = 1.0; });
  refused([](DiscPackingParameters& p) { p.time_step = 0.0; });
  refused([](DiscPackingParameters& p) { p.friction = -0.1; });
  refused([](DiscPackingParameters& p) { p.gravity = std::nan(""); });
}
