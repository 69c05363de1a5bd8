// Writes the seed corpus of fclib_fuzzer into the folder given as its argument, with the
// project's own writer: small valid local problems in each of fclib's three storages, one with
// a solution and info strings, one with the /delassus_laws extension (a bond and a cohesive
// contact). The seeds in tests/fuzz/corpus/fclib were made by it:
//   build-fuzz/fuzz/fclib_seeds tests/fuzz/corpus/fclib

#include "laws/cohesive_contact_law.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "problem_builders.hpp"
#include "problems/files/fclib_file.hpp"
#include "solvers/error.hpp"

#include <petscsys.h>

#include <cstdio>
#include <string>

namespace {

using delassus::testing::dense_problem;

void write_seeds(const std::string& folder) {
  Eigen::MatrixXd w2(4, 4);
  w2 << 4, 1, 0, 2, 0, 3, 0, 0, -1, 0, 5, 0, 0, 0, 0, 6;
  delassus::ContactProblem two =
      dense_problem(2, w2, Eigen::Vector4d(-1, 0.5, -2, 0.25), {0.3, 0.7});
  delassus::write_fclib_problem(folder + "/csr-2d.hdf5", two);
  delassus::write_fclib_problem(folder + "/csc-2d.hdf5", two, nullptr,
                                delassus::FclibMatrixFormat::csc);

  delassus::ContactProblem bonded =
      dense_problem(2, w2, Eigen::Vector4d(-1, 0.5, -2, 0.25), {0.0, 0.0});
  delassus::CohesiveZoneParameters bond;
  bond.normal_stiffness = bond.tangential_stiffness = 1e5;
  bond.decohesion_energy = 1e-2;
  bond.breaking_adhesion = 1e-3;
  delassus::CohesiveBondStep state;
  state.adhesion = 0.5;
  state.area = 187.5;
  state.predicted_jump = Eigen::Vector2d(1e-4, -2e-4);
  state.jump_rate = state.time_step = 1e-4;
  bonded.set_laws({std::make_shared<const delassus::CohesiveZoneLaw2D>(bond, state),
                   std::make_shared<const delassus::CohesiveContactLaw2D>(
                       delassus::CohesiveContactParameters{1e4, 0.05, 0.0}, 1e-4)},
                  {0, 1});
  delassus::write_fclib_problem(folder + "/laws-2d.hdf5", bonded);

  Eigen::Matrix3d w3;
  w3 << 2, 0.5, 0, 0.5, 1, 0, 0, 0, 1;
  delassus::ContactProblem three = dense_problem(3, w3, Eigen::Vector3d(-1, 0.2, 0), {0.5});
  three.title = "seed";
  three.description = "one 3D contact";
  const delassus::FclibSolution solution{{0.5, 0.0, 0.0}, {0.0, 0.45, 0.0}};
  delassus::write_fclib_problem(folder + "/triplet-3d.hdf5", three, &solution,
                                delassus::FclibMatrixFormat::triplet);
}

}  // namespace

int main(int argc, char* argv[]) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 1;
  }
  if (PetscInitializeNoArguments() != 0) return 1;
  int status = 0;
  try {
    write_seeds(argv[1]);
  } catch (const delassus::Error& error) {
    std::fprintf(stderr, "fclib_seeds: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}
