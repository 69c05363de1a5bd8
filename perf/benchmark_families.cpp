#include "perf/benchmark_families.hpp"

#include "assembly/delassus_assembly.hpp"
#include "laws/cohesive_contact_law.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/error.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace delassus::benchmark {

namespace {

DiscPackingParameters base_packing() {
  DiscPackingParameters parameters;
  parameters.discs = 120;
  parameters.box_width = 10.0;
  return parameters;
}

double mean_disc_weight(const DiscPackingParameters& parameters) {
  const double radius = parameters.mean_radius;
  return parameters.density * M_PI * radius * radius * parameters.depth * parameters.gravity;
}

// What a point changes in the base packing beyond its DiscPackingParameters.
struct PackingVariant {
  double mass_ratio = 1.0;  // of the odd-numbered discs
  int copies = 1;           // of every contact
};

BenchmarkProblem packing_problem(const DiscPackingParameters& parameters,
                                 const PackingVariant& variant) {
  DiscPacking packing = generate_disc_packing(parameters);
  for (std::size_t k = 1; k < packing.discs.size(); k += 2) {
    packing.discs[k].mass *= variant.mass_ratio;
    packing.discs[k].moment_of_inertia *= variant.mass_ratio;
  }
  const std::vector<ContactKinematics> kinematics = packing_contact_kinematics(packing);
  const std::vector<ContactJacobian> touching = packing_contact_jacobians(packing, kinematics);
  std::vector<ContactJacobian> jacobians;
  std::vector<double> gaps;
  for (std::size_t alpha = 0; alpha < touching.size(); ++alpha)
    for (int copy = 0; copy < variant.copies; ++copy) {
      jacobians.push_back(touching[alpha]);
      gaps.push_back(kinematics[alpha].gap);
    }
  std::vector<DiscVector> inverse_masses;
  for (const Disc& disc : packing.discs) inverse_masses.push_back(disc.inverse_mass());
  OwnedMat delassus = assemble_delassus(inverse_masses, jacobians);
  OwnedVec free_velocity = assemble_contact_free_velocity(
      jacobians, gaps, packing_free_velocities(packing, parameters), parameters.time_step);
  ContactProblem problem(2, std::move(delassus), std::move(free_velocity),
                         std::vector<double>(jacobians.size(), parameters.friction));
  return {std::move(problem), static_cast<int>(kDiscDofs * packing.discs.size())};
}

// The packing pulled apart: every contact's free velocity reversed, so cohesion is what holds.
void pull_apart(ContactProblem& problem) {
  DELASSUS_PETSC(VecScale(problem.free_velocity(), -1.0));
}

void use_one_law(ContactProblem& problem, std::shared_ptr<const InteractionLaw> law) {
  problem.set_laws({std::move(law)}, std::vector<int>(problem.contacts(), 0));
}

std::string point_name(const std::string& family, double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%s=%g", family.c_str(), value);
  return text;
}

using PointBuilder = std::function<BenchmarkProblem(double)>;

struct Family {
  std::string name;
  std::string parameter;
  std::vector<double> values;
  PointBuilder build;
};

std::vector<Family> families() {
  std::vector<Family> all;
  all.push_back({"mass_ratio", "mass ratio", {1.0, 1e1, 1e3, 1e5, 1e7}, [](double ratio) {
                   return packing_problem(base_packing(), {.mass_ratio = ratio});
                 }});
  all.push_back({"friction", "mu", {0.0, 0.1, 0.3, 0.5, 1.0, 10.0}, [](double mu) {
                   DiscPackingParameters parameters = base_packing();
                   parameters.friction = mu;
                   return packing_problem(parameters, {});
                 }});
  all.push_back({"alert_distance",
                 "alert distance / mean radius",
                 {1e-3, 0.1, 0.3, 1.0},
                 [](double distance) {
                   DiscPackingParameters parameters = base_packing();
                   parameters.alert_distance = distance;
                   return packing_problem(parameters, {});
                 }});
  all.push_back({"duplicated", "copies of each contact", {1.0, 2.0, 4.0}, [](double copies) {
                   return packing_problem(base_packing(), {.copies = static_cast<int>(copies)});
                 }});
  all.push_back({"time_step", "h (s)", {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}, [](double step) {
                   DiscPackingParameters parameters = base_packing();
                   parameters.time_step = step;
                   return packing_problem(parameters, {});
                 }});
  all.push_back({"cohesive_contact",
                 "pull-off force / mean disc weight",
                 {0.1, 1.0, 10.0, 100.0, 1000.0},
                 [](double multiple) {
                   const DiscPackingParameters parameters = base_packing();
                   BenchmarkProblem point = packing_problem(parameters, {});
                   pull_apart(point.problem);
                   CohesiveContactParameters law;
                   law.force = multiple * mean_disc_weight(parameters);
                   law.distance = parameters.alert_distance * parameters.mean_radius;
                   law.friction = parameters.friction;
                   use_one_law(point.problem,
                               std::make_shared<CohesiveContactLaw2D>(law, parameters.time_step));
                   return point;
                 }});
  all.push_back(
      {"cohesive_zone", "C_n = C_t (Pa/m)", {1e6, 1e8, 1e10, 1e12, 1e14}, [](double stiffness) {
         const DiscPackingParameters parameters = base_packing();
         BenchmarkProblem point = packing_problem(parameters, {});
         pull_apart(point.problem);
         CohesiveZoneParameters law;
         law.normal_stiffness = stiffness;
         law.tangential_stiffness = stiffness;
         law.decohesion_energy = 1.0;
         law.friction = parameters.friction;
         CohesiveBondStep bond;
         bond.area = parameters.depth * parameters.mean_radius;
         bond.predicted_jump = {1e-3 * parameters.mean_radius, 0.0};
         bond.jump_rate = 0.5 * parameters.time_step;  // θ h with θ = 1/2
         bond.time_step = parameters.time_step;
         use_one_law(point.problem, std::make_shared<CohesiveZoneLaw2D>(law, bond));
         return point;
       }});
  all.push_back({"column", "discs", {1.0, 2.0, 5.0, 20.0, 80.0}, [](double discs) {
                   return disc_column_problem(static_cast<int>(discs));
                 }});
  return all;
}

}  // namespace

std::vector<std::string> generated_family_names() {
  std::vector<std::string> names;
  for (const Family& family : families()) names.push_back(family.name);
  return names;
}

std::vector<BenchmarkProblemSource> generated_families(const std::vector<std::string>& wanted) {
  const std::vector<Family> all = families();
  for (const std::string& name : wanted) {
    bool known = false;
    std::string list;
    for (const Family& family : all) {
      known = known || family.name == name;
      list += (list.empty() ? "" : ", ") + family.name;
    }
    if (!known)
      throw Error("option -bench_families: value '" + name +
                  "' is not a generated family; known: " + list);
  }
  std::vector<BenchmarkProblemSource> sources;
  for (const Family& family : all) {
    bool chosen = wanted.empty();
    for (const std::string& name : wanted) chosen = chosen || name == family.name;
    if (!chosen) continue;
    for (const double value : family.values)
      sources.push_back({point_name(family.name, value), family.name, family.parameter, value,
                         [build = family.build, value] { return build(value); }});
  }
  return sources;
}

BenchmarkProblem disc_column_problem(int discs) {
  if (discs < 1)
    throw Error("disc column: " + std::to_string(discs) + " discs; must be at least 1");
  constexpr double radius = 1e-3, density = 2600.0, depth = 1e-3, gravity = 9.81;
  constexpr double time_step = 1e-3, top_load = 10.0;  // in disc weights, on the top disc
  const Disc disc = make_disc(radius, density, depth);
  const Wall floor{{0.0, 0.0}, {0.0, 1.0}};
  const Wall left{{0.0, 0.0}, {1.0, 0.0}};
  const Wall right{{2.0 * radius, 0.0}, {-1.0, 0.0}};

  std::vector<ContactJacobian> jacobians;
  std::vector<double> gaps;
  const auto add = [&](PetscInt a, PetscInt b, const ContactKinematics& contact) {
    jacobians.push_back({a, b, contact.block_a, contact.block_b});
    gaps.push_back(contact.gap);
  };
  std::vector<DiscVector> inverse_masses(discs, disc.inverse_mass());
  std::vector<DiscVector> free_velocities(discs, DiscVector(0.0, -time_step * gravity, 0.0));
  free_velocities.back().y() *= 1.0 + top_load;
  for (int k = 0; k < discs; ++k) {
    const Eigen::Vector2d centre(radius, radius * (1.0 + 2.0 * k));
    if (k == 0)
      add(k, kFixedBody, disc_wall_kinematics(centre, radius, floor));
    else
      add(k, k - 1,
          disc_disc_kinematics(centre, radius, centre - Eigen::Vector2d(0.0, 2 * radius), radius));
    add(k, kFixedBody, disc_wall_kinematics(centre, radius, left));
    add(k, kFixedBody, disc_wall_kinematics(centre, radius, right));
  }
  OwnedMat delassus = assemble_delassus(inverse_masses, jacobians);
  OwnedVec free_velocity =
      assemble_contact_free_velocity(jacobians, gaps, free_velocities, time_step);
  ContactProblem problem(2, std::move(delassus), std::move(free_velocity),
                         std::vector<double>(jacobians.size(), 0.3));
  return {std::move(problem), kDiscDofs * discs};
}

}  // namespace delassus::benchmark
