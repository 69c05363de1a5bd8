// Siconos LCP text files (problems/files/lcp_file.hpp) and the LCP solution file
// (problems/files/lcp_solution_file.hpp): the shared data loads with the sizes of its README, each
// text line of the matrix block is a column of M, and bad input is one Error naming the file.

#include "problems/files/lcp_file.hpp"
#include "problems/files/lcp_solution_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/error.hpp"
#include "solvers/forms/dense_lcp.hpp"

#include <hdf5.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

using namespace delassus;
namespace fs = std::filesystem;

namespace {

fs::path scratch_directory() {
  const fs::path directory = testing::scratch_directory("lcp-file");
  fs::create_directories(directory);
  return directory;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path path = scratch_directory() / name;
  std::ofstream(path) << text;
  return path;
}

PetscInt stored_entries(Mat matrix) {
  MatInfo info;
  DELASSUS_PETSC(MatGetInfo(matrix, MAT_LOCAL, &info));
  return static_cast<PetscInt>(info.nz_used);
}

std::vector<double> read_dataset(const fs::path& file, const char* name) {
  const hid_t handle = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(handle >= 0);
  const hid_t dataset = H5Dopen2(handle, name, H5P_DEFAULT);
  REQUIRE(dataset >= 0);
  const hid_t space = H5Dget_space(dataset);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  REQUIRE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(handle);
  return values;
}

}  // namespace

TEST_CASE("every shared LCP file loads with the sizes of the data README", "[pivoting]") {
  struct Expected {
    const char* file;
    PetscInt n, nnz;
    bool symmetric;
    double q_norm;
  };
  // The table of ../shared/data/README.md (‖q‖ to its printed digits); nnz counts nonzeros,
  // so the explicit zeros of the dense files are dropped.
  const Expected table[] = {
      {"lcp_CPS_1.dat", 2, 4, true, 1.41},       {"lcp_CPS_2.dat", 3, 6, false, 6.78},
      {"lcp_CPS_3.dat", 4, 8, false, 2.00},      {"lcp_CPS_4.dat", 4, 13, false, 71.7},
      {"lcp_CPS_4bis.dat", 4, 13, false, 74.6},  {"lcp_CPS_5.dat", 2, 4, true, 1.41},
      {"lcp_deudeu.dat", 2, 4, true, 7.81},      {"lcp_enum_fails.dat", 9, 37, false, 2.4e-4},
      {"lcp_exp_murty.dat", 6, 21, false, 2.45}, {"lcp_ortiz.dat", 4, 12, false, 2.65},
      {"lcp_trivial.dat", 9, 9, true, 3.00}};
  for (const Expected& expected : table) {
    CAPTURE(expected.file);
    const auto path = testing::shared_data_file(std::string("lcp/") + expected.file);
    if (!path) continue;
    const LcpProblem problem = read_lcp_file(*path);
    CHECK(problem.size() == expected.n);
    CHECK(stored_entries(problem.matrix()) == expected.nnz);
    const DenseLcp dense = dense_lcp(problem);
    CHECK(((dense.matrix - dense.matrix.transpose()).norm() == 0.0) == expected.symmetric);
    CHECK(dense.constant.norm() == Approx(expected.q_norm).epsilon(0.02));
    CHECK(problem.title == expected.file);
    CHECK_NOTHROW(problem.validate());
  }
}

TEST_CASE("each text line of the matrix block is one column of M", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_CPS_2.dat");
  if (!path) return;
  // The file's lines are "0 2 -1", "-1 0 1", "2 -2 0": the columns of M.
  const DenseLcp lcp = dense_lcp(read_lcp_file(*path));
  Eigen::Matrix3d expected;
  expected << 0, -1, 2, 2, 0, -2, -1, 1, 0;
  CHECK(lcp.matrix == Eigen::MatrixXd(expected));
  CHECK(lcp.constant == Eigen::Vector3d(-3, 6, -1));
  CHECK(read_lcp_file(*path).description == "Example 4.4.7 CPS 2009");
}

TEST_CASE("lcp_trivial is diagonal (1..9, not the identity) and keeps its comment", "[pivoting]") {
  const auto path = testing::shared_data_file("lcp/lcp_trivial.dat");
  if (path) {
    const DenseLcp lcp = dense_lcp(read_lcp_file(*path));
    Eigen::VectorXd diagonal(9);
    for (int i = 0; i < 9; ++i) diagonal[i] = i + 1.0;
    CHECK(lcp.matrix == Eigen::MatrixXd(diagonal.asDiagonal()));
    CHECK(lcp.constant == -Eigen::VectorXd::Ones(9));
  }
  const auto murty = testing::shared_data_file("lcp/lcp_exp_murty.dat");
  if (murty) CHECK(read_lcp_file(*murty).description == "# from Murty (1988) chapter 6");
}

TEST_CASE("a malformed LCP file is one error naming the file and the defect", "[pivoting]") {
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"not-a-number.dat", "2\n0\n2\n2\n2 2\n1 0\nx 1\n-1 -1\n", "'x' is not a number"},
      {"n-zero.dat", "0\n0\n0\n0\n0 0\n", "n = 0 must be >= 1"},
      {"n-negative.dat", "-3\n0\n", "n = -3 must be >= 1"},
      {"n-not-integer.dat", "2.5\n0\n2\n2\n2 2\n1 0 0 1\n-1 -1\n", "'2.5' is not an integer"},
      {"n-huge.dat", "100000\n0\n100000\n100000\n100000 100000\n1 2 3\n", "more than a file of"},
      {"storage.dat", "2\n1\n2\n2\n2 2\n1 0\n0 1\n-1 -1\n", "storage type 1 is not supported"},
      {"rows.dat", "2\n0\n3\n2\n2 2\n1 0\n0 1\n-1 -1\n", "row count 3 disagrees with n = 2"},
      {"repeat.dat", "2\n0\n2\n2\n2 3\n1 0\n0 1\n-1 -1\n", "repeated column count 3"},
      {"nan.dat", "2\n0\n2\n2\n2 2\n1 nan\n0 1\n-1 -1\n", "M(2, 1) on line 6: 'nan' is not finite"},
      {"inf.dat", "2\n0\n2\n2\n2 2\n1 0\n0 1\n-1 inf\n", "q(2)"},
      {"short.dat", "2\n0\n2\n2\n2 2\n1 0\n0 1\n-1\n", "the file ends before q(2)"},
      {"text-in-q.dat", "2\n0\n2\n2\n2 2\n1 0\n0 1\n-1 Remark\n", "'Remark' is not a number"},
      {"empty.dat", "", "the file ends before the size n"}};
  for (const Case& test : cases) {
    CAPTURE(test.name);
    const fs::path path = write_text(test.name, test.text);
    REQUIRE_THROWS_WITH(read_lcp_file(path.string()),
                        Catch::StartsWith("cannot read LCP file '" + path.string() + "': ") &&
                            Catch::Contains(test.expected));
  }
  REQUIRE_THROWS_WITH(read_lcp_file((scratch_directory() / "absent.dat").string()),
                      Catch::Contains("absent.dat") && Catch::Contains("no such file"));
  // Text after q is a comment, even when it starts with numbers.
  const fs::path commented =
      write_text("commented.dat", "2\n0\n2\n2\n2 2\n1 0\n0 1\n-1 -2\n3 4 five\n");
  const LcpProblem problem = read_lcp_file(commented.string());
  CHECK(problem.description == "3 4 five");
  CHECK(dense_lcp(problem).constant == Eigen::Vector2d(-1, -2));
}

TEST_CASE("an LCP file declaring n = 10^9 in a few bytes is refused quickly", "[pivoting]") {
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"n-billion.dat", "1000000000\n0\n1000000000\n1000000000\n1 2\n3\n",
       "n = 1000000000 needs n² + n = 1.000e+18 numbers, more than a file of 41 bytes"},
      // n² overflows 64-bit integers: counted in double, never in int64 (UBSan checks this).
      {"n-int64-max.dat", "9223372036854775807\n0\n",
       "n = 9223372036854775807 needs n² + n = 8.507e+37 numbers"}};
  for (const Case& test : cases) {
    CAPTURE(test.name);
    const fs::path path = write_text(test.name, test.text);
    const auto start = std::chrono::steady_clock::now();
    REQUIRE_THROWS_WITH(read_lcp_file(path.string()), Catch::Contains(test.expected));
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    CHECK(elapsed.count() < 1.0);
  }
}

TEST_CASE("the LCP solution file holds /solution/z and /solution/w", "[pivoting]") {
  const fs::path path = scratch_directory() / "solution.hdf5";
  fs::remove(path);
  const std::vector<double> z = {1.0, 0.0, 0.5}, w = {0.0, 2.0, 0.0};
  write_lcp_solution(path.string(), z, w);
  CHECK(read_dataset(path, "/solution/z") == z);
  CHECK(read_dataset(path, "/solution/w") == w);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(scratch_directory()))
    if (entry.path().filename().string().rfind("solution.hdf5", 0) == 0) ++files;
  CHECK(files == 1);

  const fs::path unwritable = scratch_directory() / "no-such-directory" / "s.hdf5";
  REQUIRE_THROWS_WITH(write_lcp_solution(unwritable.string(), z, w),
                      Catch::StartsWith("cannot write LCP solution file '" + unwritable.string()));
  REQUIRE_THROWS_WITH(write_lcp_solution(path.string(), z, std::vector<double>{1.0}),
                      Catch::Contains("z has 3 entries but w has 1"));
}
