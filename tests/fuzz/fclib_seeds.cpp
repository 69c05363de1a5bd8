// Writes the seed corpus of fclib_fuzzer into the folder given as its argument, with the
// project's own writer: small valid local problems in each of fclib's three storages, one with
// a solution and info strings. The seeds in tests/fuzz/corpus/fclib were made by it:
//   build-fuzz/fuzz/fclib_seeds tests/fuzz/corpus/fclib

#include "problem_builders.hpp"
#include "solvers/error.hpp"
#include "solvers/fclib_file.hpp"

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
