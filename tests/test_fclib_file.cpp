// fclib files: write + read round trips, the storage conventions against hand-written files,
// the data files of ../shared/data/fclib, and one clear error for each defect a file can have.

#include "hdf5_dataset.hpp"
#include "laws/cohesive_contact_law.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "laws/law_record.hpp"
#include "problems/files/fclib_file.hpp"
#include "problems/files/hdf5_file.hpp"
#include "scratch_directory.hpp"
#include "shared_data.hpp"
#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace delassus;
using delassus::testing::TemporaryDirectory;
namespace fs = std::filesystem;

// The call throws a delassus::Error, on one line, whose message contains `part`.
#define REQUIRE_FCLIB_ERROR(expression, part)                \
  do {                                                       \
    REQUIRE_THROWS_AS(expression, delassus::Error);          \
    REQUIRE_THROWS_WITH(expression, Catch::Contains(part));  \
    REQUIRE_THROWS_WITH(expression, !Catch::Contains("\n")); \
  } while (false)

namespace {

struct Entry {
  PetscInt row, column;
  double value;
  bool operator==(const Entry&) const = default;
};

std::ostream& operator<<(std::ostream& stream, const Entry& entry) {
  return stream << "(" << entry.row << ", " << entry.column << ") = " << entry.value;
}

// Stored entries of a matrix in row order, explicit zeros included.
std::vector<Entry> entries_of(Mat matrix) {
  PetscInt rows = 0, columns = 0;
  DELASSUS_PETSC(MatGetSize(matrix, &rows, &columns));
  std::vector<Entry> entries;
  for (PetscInt row = 0; row < rows; ++row) {
    PetscInt count = 0;
    const PetscInt* indices = nullptr;
    const PetscScalar* values = nullptr;
    DELASSUS_PETSC(MatGetRow(matrix, row, &count, &indices, &values));
    for (PetscInt k = 0; k < count; ++k) entries.push_back({row, indices[k], values[k]});
    DELASSUS_PETSC(MatRestoreRow(matrix, row, &count, &indices, &values));
  }
  return entries;
}

// A problem whose W holds exactly `entries` (zeros kept), of block size `dimension`.
ContactProblem problem_of(int dimension, const std::vector<Entry>& entries,
                          const std::vector<double>& q, std::vector<double> mu) {
  const auto m = static_cast<PetscInt>(q.size());
  OwnedMat matrix;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix.receive()));
  DELASSUS_PETSC(MatSetSizes(matrix, m, m, m, m));
  DELASSUS_PETSC(MatSetType(matrix, MATSEQAIJ));
  DELASSUS_PETSC(MatSetBlockSize(matrix, dimension));
  DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix, m, nullptr));
  for (const Entry& entry : entries)
    DELASSUS_PETSC(MatSetValue(matrix, entry.row, entry.column, entry.value, INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  return ContactProblem(dimension, std::move(matrix), vector_from_values(q, dimension),
                        std::move(mu));
}

// A non-symmetric block-sparse W with random full-precision values (and one explicit zero),
// random q and μ: everything a round trip could get wrong.
ContactProblem random_problem(int dimension, PetscInt contacts, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> value(-2.0, 2.0), friction(0.0, 1.0);
  std::bernoulli_distribution coupled(0.3);
  std::vector<Entry> entries;
  for (PetscInt alpha = 0; alpha < contacts; ++alpha)
    for (PetscInt beta = 0; beta < contacts; ++beta) {
      if (alpha != beta && !coupled(generator)) continue;
      for (int a = 0; a < dimension; ++a)
        for (int b = 0; b < dimension; ++b)
          entries.push_back({alpha * dimension + a, beta * dimension + b, value(generator)});
    }
  entries[1].value = 0.0;  // an explicit zero, which the file must keep
  std::vector<double> q(static_cast<std::size_t>(contacts * dimension)), mu(contacts);
  for (double& entry : q) entry = value(generator);
  for (double& entry : mu) entry = friction(generator);
  return problem_of(dimension, entries, q, mu);
}

// Writes datasets into a new HDF5 file through the plain C API, so that tests can build files
// with any defect.
class RawFile {
 public:
  explicit RawFile(const std::string& path)
      : file_(hdf5_file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT))) {
    REQUIRE(file_);
  }
  void group(const std::string& name) {
    const Hdf5Handle group = hdf5_group_handle(
        H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    REQUIRE(group);
  }
  void ints(const std::string& name, const std::vector<int>& values) {
    array(name, H5T_NATIVE_INT, values.size(), values.data());
  }
  void reals(const std::string& name, const std::vector<double>& values) {
    array(name, H5T_NATIVE_DOUBLE, values.size(), values.data());
  }
  // A one-element int array, as fclib writes its sizes.
  void int_one(const std::string& name, int value) { ints(name, {value}); }
  // A scalar 64-bit integer, as h5py writes a Python int.
  void int64_scalar(const std::string& name, std::int64_t value) {
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
    write(name, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &value);
  }
  void fixed_string(const std::string& name, const std::string& text) {
    const Hdf5Handle type = hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
    REQUIRE(H5Tset_size(type.get(), text.size() + 1) >= 0);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
    write(name, type.get(), type.get(), space.get(), text.c_str());
  }
  void variable_string(const std::string& name, const std::string& text) {
    const Hdf5Handle type = hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
    REQUIRE(H5Tset_size(type.get(), H5T_VARIABLE) >= 0);
    REQUIRE(H5Tset_cset(type.get(), H5T_CSET_UTF8) >= 0);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
    const char* pointer = text.c_str();
    write(name, type.get(), type.get(), space.get(), &pointer);
  }
  // A dataset that declares `extent` doubles and holds none of them (contiguous, never
  // written) or only its first chunk of 1024 (chunked and deflated): HDF5 reads what was never
  // written as the fill value, so the extent is a claim the file's bytes do not back.
  void declared_reals(const std::string& name, hsize_t extent, bool chunked) {
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate_simple(1, &extent, nullptr));
    const Hdf5Handle creation(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    REQUIRE(creation);
    const hsize_t chunk = 1024;
    if (chunked) {
      REQUIRE(H5Pset_chunk(creation.get(), 1, &chunk) >= 0);
      REQUIRE(H5Pset_deflate(creation.get(), 6) >= 0);
    }
    const Hdf5Handle dataset =
        hdf5_dataset_handle(H5Dcreate2(file_.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(),
                                       H5P_DEFAULT, creation.get(), H5P_DEFAULT));
    REQUIRE(dataset);
    if (!chunked) return;
    const std::vector<double> first(chunk, 1.0);
    const hsize_t start = 0;
    const Hdf5Handle memory = hdf5_dataspace_handle(H5Screate_simple(1, &chunk, nullptr));
    REQUIRE(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &chunk, nullptr) >=
            0);
    REQUIRE(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT,
                     first.data()) >= 0);
  }

 private:
  void array(const std::string& name, hid_t type, std::size_t length, const void* values) {
    const hsize_t extent = length;
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate_simple(1, &extent, nullptr));
    write(name, type, type, space.get(), length > 0 ? values : nullptr);
  }
  void write(const std::string& name, hid_t file_type, hid_t memory_type, hid_t space,
             const void* values) {
    const Hdf5Handle dataset = hdf5_dataset_handle(H5Dcreate2(
        file_.get(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    REQUIRE(dataset);
    if (values != nullptr)
      REQUIRE(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) >= 0);
  }

  Hdf5Handle file_;
};

// A valid 2D local problem with two contacts, written field by field; tests break one field.
//   W = [ 4  1  0  2 ]    stored as CSR: p = {0, 3, 4, 6, 7}, i = {0, 1, 3, 1, 0, 2, 3}
//       [ 0  3  0  0 ]
//       [-1  0  5  0 ]
//       [ 0  0  0  6 ]
struct RawProblem {
  int spacedim = 2, m = 4, n = 4, nz = -2, nzmax = 7;
  std::vector<int> p = {0, 3, 4, 6, 7}, i = {0, 1, 3, 1, 0, 2, 3};
  std::vector<double> x = {4, 1, 2, 3, -1, 5, 6};
  std::vector<double> q = {-1, 0.5, -2, 0.25}, mu = {0.3, 0.7};
  bool scalar_sizes = false;      // sizes as scalar int64 datasets instead of int[1]
  bool variable_strings = false;  // info strings of variable length
  // When > 0, q and mu declare m and m / spacedim entries that the file does not hold (see
  // RawFile::declared_reals), instead of holding the vectors above.
  hsize_t declared_q = 0;
  bool declared_chunked = false;
  std::string title = "raw problem", description = "written by test_fclib_file", math_info;
  std::vector<double> guess_r, guess_u, solution_r, solution_u;
  // With `laws`, a /delassus_laws group (problems/files/fclib_file.hpp): contact 0
  // Signorini–Coulomb, contact 1 the cohesive contact law γ = 0.5, d_w = 0.1, μ = 0.7, h = 0.01.
  bool laws = false;
  int laws_version = 1;
  std::string law_names =
      "signorini_coulomb_2d signorini_coulomb_3d cohesive_contact_2d cohesive_zone_2d";
  int law_count = 2;
  std::vector<int> law_kind = {0, 2};
  std::vector<double> law_values = {0.5, 0.1, 0.7, 0.01};
  std::vector<int> law_index = {0, 1};

  void write(const std::string& path) const {
    RawFile file(path);
    const auto size = [&](const std::string& name, int value) {
      if (scalar_sizes)
        file.int64_scalar(name, value);
      else
        file.int_one(name, value);
    };
    file.group("/fclib_local");
    size("/fclib_local/spacedim", spacedim);
    file.group("/fclib_local/W");
    size("/fclib_local/W/m", m);
    size("/fclib_local/W/n", n);
    size("/fclib_local/W/nz", nz);
    size("/fclib_local/W/nzmax", nzmax);
    file.ints("/fclib_local/W/p", p);
    file.ints("/fclib_local/W/i", i);
    file.reals("/fclib_local/W/x", x);
    file.group("/fclib_local/vectors");
    if (declared_q > 0) {
      file.declared_reals("/fclib_local/vectors/q", declared_q, declared_chunked);
      file.declared_reals("/fclib_local/vectors/mu", declared_q / spacedim, declared_chunked);
    } else {
      file.reals("/fclib_local/vectors/q", q);
      file.reals("/fclib_local/vectors/mu", mu);
    }
    file.group("/fclib_local/info");
    for (const auto& [name, text] :
         {std::pair{"title", &title}, std::pair{"description", &description},
          std::pair{"math_info", &math_info}}) {
      const std::string path_in_file = std::string("/fclib_local/info/") + name;
      if (variable_strings)
        file.variable_string(path_in_file, *text);
      else
        file.fixed_string(path_in_file, *text);
    }
    if (!guess_r.empty()) {
      file.group("/guesses");
      file.int_one("/guesses/number_of_guesses", 1);
      file.group("/guesses/1");
      file.reals("/guesses/1/r", guess_r);
      file.reals("/guesses/1/u", guess_u);
    }
    if (!solution_r.empty()) {
      file.group("/solution");
      file.reals("/solution/r", solution_r);
      file.reals("/solution/u", solution_u);
    }
    if (laws) {
      file.group("/delassus_laws");
      file.int_one("/delassus_laws/format_version", laws_version);
      file.fixed_string("/delassus_laws/law_names", law_names);
      file.int_one("/delassus_laws/count", law_count);
      file.ints("/delassus_laws/kind", law_kind);
      file.reals("/delassus_laws/values", law_values);
      file.ints("/delassus_laws/law_index", law_index);
    }
  }
};

// The W of RawProblem, entry by entry in row order.
const std::vector<Entry> raw_entries = {{0, 0, 4},  {0, 1, 1}, {0, 3, 2}, {1, 1, 3},
                                        {2, 0, -1}, {2, 2, 5}, {3, 3, 6}};

std::vector<int> raw_ints(const std::string& path, const std::string& name) {
  return delassus::testing::read_dataset<int>(path, name);
}

// HDF5 files, groups, datasets, … still open anywhere in the process: 0 when every handle of the
// reader and the writer was closed, on success and on error alike.
ssize_t open_hdf5_objects() {
  return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
}

// Writes `raw` at `path` and requires the reader's one-line Error naming the file and `culprit`,
// with every HDF5 handle closed afterwards.
void require_refused(const RawProblem& raw, const std::string& path, const std::string& culprit) {
  raw.write(path);
  REQUIRE_FCLIB_ERROR(read_fclib_problem(path), culprit);
  REQUIRE_FCLIB_ERROR(read_fclib_problem(path), "problem file '" + path + "': ");
  CHECK(open_hdf5_objects() == 0);
}

}  // namespace

TEST_CASE("fclib round trip keeps W, q, mu, strings and solution exactly", "[fclib]") {
  const int dimension = GENERATE(2, 3);
  const auto format =
      GENERATE(FclibMatrixFormat::csr, FclibMatrixFormat::csc, FclibMatrixFormat::triplet);
  CAPTURE(dimension, static_cast<int>(format));
  TemporaryDirectory directory;
  const std::string path = directory.file("round_trip.hdf5");

  ContactProblem original = random_problem(dimension, 7, 1234u + static_cast<unsigned>(dimension));
  original.title = "round trip";
  original.description = "a random non-symmetric problem\nover two lines";
  original.math_info = "";  // empty: not written, read back empty
  FclibSolution solution;
  std::mt19937 generator(99);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (PetscInt k = 0; k < original.size(); ++k) {
    solution.impulse.push_back(value(generator));
    solution.velocity.push_back(value(generator));
  }
  write_fclib_problem(path, original, &solution, format);
  CHECK(directory.entry_count() == 1);  // no temporary left beside the file

  const ContactProblem read = read_fclib_problem(path);
  CHECK(read.dimension() == dimension);
  CHECK(read.contacts() == original.contacts());
  CHECK(entries_of(read.delassus()) == entries_of(original.delassus()));
  CHECK(read.stored_nonzeros() == original.stored_nonzeros());  // the explicit zero is kept
  PetscInt block = 0;
  DELASSUS_PETSC(MatGetBlockSize(read.delassus(), &block));
  CHECK(block == dimension);
  DELASSUS_PETSC(VecGetBlockSize(read.free_velocity(), &block));
  CHECK(block == dimension);
  MatType type = nullptr;
  DELASSUS_PETSC(MatGetType(read.delassus(), &type));
  CHECK(std::string(type) == MATSEQAIJ);
  CHECK(vector_values(read.free_velocity()) == vector_values(original.free_velocity()));
  CHECK(std::vector<double>(read.friction().begin(), read.friction().end()) ==
        std::vector<double>(original.friction().begin(), original.friction().end()));
  CHECK(read.title == original.title);
  CHECK(read.description == original.description);
  CHECK(read.math_info.empty());
  CHECK_FALSE(read.has_initial_guess());

  const std::optional<FclibSolution> read_solution = read_fclib_solution(path);
  REQUIRE(read_solution.has_value());
  CHECK(read_solution->impulse == solution.impulse);
  CHECK(read_solution->velocity == solution.velocity);
  CHECK(read_fclib_guesses(path).empty());

  // Written the way fclib writes: sizes as int[1], nz naming the storage.
  const int stored = static_cast<int>(original.stored_nonzeros());
  const int m = static_cast<int>(original.size());
  CHECK(raw_ints(path, "/fclib_local/spacedim") == std::vector<int>{dimension});
  CHECK(raw_ints(path, "/fclib_local/W/m") == std::vector<int>{m});
  CHECK(raw_ints(path, "/fclib_local/W/nzmax") == std::vector<int>{stored});
  const int expected_nz = format == FclibMatrixFormat::csr   ? -2
                          : format == FclibMatrixFormat::csc ? -1
                                                             : stored;
  CHECK(raw_ints(path, "/fclib_local/W/nz") == std::vector<int>{expected_nz});
  CHECK(raw_ints(path, "/fclib_local/W/p").size() ==
        static_cast<std::size_t>(format == FclibMatrixFormat::triplet ? stored : m + 1));
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("fclib writes a problem without a solution and overwrites an existing file", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("plain.hdf5");
  write_fclib_problem(path, random_problem(3, 2, 5u));
  ContactProblem second = random_problem(3, 4, 6u);
  write_fclib_problem(path, second);  // replaces the first file
  CHECK(directory.entry_count() == 1);
  const ContactProblem read = read_fclib_problem(path);
  CHECK(read.contacts() == 4);
  CHECK(entries_of(read.delassus()) == entries_of(second.delassus()));
  CHECK(read.title.empty());
  CHECK_FALSE(read_fclib_solution(path).has_value());
}

TEST_CASE("fclib storage conventions of hand-written files: CSR, CSC, triplet", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("conventions.hdf5");
  RawProblem raw;

  SECTION("CSR: p holds row pointers, i column indices") {
    raw.write(path);
    CHECK(entries_of(read_fclib_problem(path).delassus()) == raw_entries);
  }
  SECTION("CSC: p holds column pointers, i row indices") {
    raw.nz = -1;
    raw.p = {0, 2, 4, 5, 7};
    raw.i = {0, 2, 0, 1, 2, 0, 3};
    raw.x = {4, -1, 1, 3, 5, 2, 6};
    raw.write(path);
    CHECK(entries_of(read_fclib_problem(path).delassus()) == raw_entries);
  }
  SECTION("triplet: i holds rows, p columns; entries in any order, duplicates summed") {
    raw.nz = raw.nzmax = 8;
    raw.i = {3, 2, 2, 1, 0, 0, 0, 0};  // rows
    raw.p = {3, 2, 0, 1, 3, 1, 0, 3};  // columns
    raw.x = {6, 5, -1, 3, 1.5, 1, 4, 0.5};
    raw.write(path);
    CHECK(entries_of(read_fclib_problem(path).delassus()) == raw_entries);  // 1.5 + 0.5 = 2
  }
  SECTION("the writer's triplet puts rows in i and columns in p") {
    raw.write(path);
    const std::string triplet = directory.file("triplet.hdf5");
    write_fclib_problem(triplet, read_fclib_problem(path), nullptr, FclibMatrixFormat::triplet);
    CHECK(raw_ints(triplet, "/fclib_local/W/i") == std::vector<int>{0, 0, 0, 1, 2, 2, 3});
    CHECK(raw_ints(triplet, "/fclib_local/W/p") == std::vector<int>{0, 1, 3, 1, 0, 2, 3});
    const std::string csc = directory.file("csc.hdf5");
    write_fclib_problem(csc, read_fclib_problem(path), nullptr, FclibMatrixFormat::csc);
    CHECK(raw_ints(csc, "/fclib_local/W/p") == std::vector<int>{0, 2, 4, 5, 7});
    CHECK(raw_ints(csc, "/fclib_local/W/i") == std::vector<int>{0, 2, 0, 1, 2, 0, 3});
  }
}

TEST_CASE("fclib reads sizes as scalars of any integer type and strings of both kinds", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("variants.hdf5");
  RawProblem raw;
  raw.scalar_sizes = GENERATE(false, true);
  raw.variable_strings = GENERATE(false, true);
  raw.math_info = "μ ≥ 0, UTF-8";
  raw.guess_r = {1, 2, 3, 4};
  raw.guess_u = {5, 6, 7, 8};
  raw.solution_r = {0.5, 0, 0.25, 0};
  raw.solution_u = {0, 1, 0, 2};
  raw.write(path);

  const ContactProblem problem = read_fclib_problem(path);
  CHECK(problem.dimension() == 2);
  CHECK(problem.contacts() == 2);
  CHECK(entries_of(problem.delassus()) == raw_entries);
  CHECK(vector_values(problem.free_velocity()) == raw.q);
  CHECK(problem.title == raw.title);
  CHECK(problem.description == raw.description);
  CHECK(problem.math_info == raw.math_info);
  REQUIRE(problem.has_initial_guess());
  CHECK(vector_values(problem.initial_guess()) == raw.guess_r);
  const auto guesses = read_fclib_guesses(path);
  REQUIRE(guesses.size() == 1);
  CHECK(guesses[0].impulse == raw.guess_r);
  CHECK(guesses[0].velocity == raw.guess_u);
  const auto solution = read_fclib_solution(path);
  REQUIRE(solution.has_value());
  CHECK(solution->impulse == raw.solution_r);
  CHECK(solution->velocity == raw.solution_u);
}

TEST_CASE("fclib data files of ../shared/data load with the README's sizes", "[fclib]") {
  struct Expected {
    const char* file;
    int spacedim;
    PetscInt contacts, stored, negative_normal_q;
    double q_norm;
  };
  // The table of ../shared/data/README.md (nnz(W) counts stored entries, zeros included).
  const Expected expected = GENERATE(values<Expected>({
      {"Capsules-i125-1213.hdf5", 3, 286, 11772, 221, 7.08},
      {"LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", 3, 60, 9576, 35, 0.845},
      {"local_problem_test.hdf5", 3, 48, 4896, 17, 0.0098},
      {"fc2d_granularflowonwall_00667_00000.hdf5", 2, 667, 3822, 200, 4.3e-18},
      {"FC2D_SliderCrankLagrangian00000.hdf5", 2, 2, 16, 2, 12.0},
  }));
  CAPTURE(expected.file);
  const auto path = delassus::testing::shared_data_file(std::string("fclib/") + expected.file);
  if (!path) return;
  const ContactProblem problem = read_fclib_problem(*path);
  CHECK(problem.dimension() == expected.spacedim);
  CHECK(problem.contacts() == expected.contacts);
  CHECK(problem.stored_nonzeros() == expected.stored);
  const std::vector<double> q = vector_values(problem.free_velocity());
  double norm = 0.0;
  PetscInt negative = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    norm += q[k] * q[k];
    if (k % static_cast<std::size_t>(expected.spacedim) == 0 && q[k] < 0.0) ++negative;
  }
  CHECK(negative == expected.negative_normal_q);
  CHECK(std::sqrt(norm) == Approx(expected.q_norm).epsilon(0.02));  // README: 2–3 digits
  for (const double mu : problem.friction()) CHECK(mu >= 0.0);
}

TEST_CASE("fclib /solution and /guesses of the data files load with m entries", "[fclib]") {
  struct Expected {
    const char* file;
    std::size_t m;
    const char* title;
  };
  const Expected expected = GENERATE(values<Expected>({
      {"Capsules-i125-1213.hdf5", 858, "Capsules"},
      {"local_problem_test.hdf5", 144, "Boxes Stack"},
  }));
  CAPTURE(expected.file);
  const auto path = delassus::testing::shared_data_file(std::string("fclib/") + expected.file);
  if (!path) return;
  const auto solution = read_fclib_solution(*path);
  REQUIRE(solution.has_value());
  CHECK(solution->impulse.size() == expected.m);
  CHECK(solution->velocity.size() == expected.m);
  const auto guesses = read_fclib_guesses(*path);
  REQUIRE(guesses.size() == 1);
  CHECK(guesses[0].impulse.size() == expected.m);
  CHECK(guesses[0].velocity.size() == expected.m);
  const ContactProblem problem = read_fclib_problem(*path);
  CHECK(problem.title == expected.title);
  REQUIRE(problem.has_initial_guess());
  CHECK(vector_values(problem.initial_guess()) == guesses[0].impulse);
}

TEST_CASE("fclib refuses the global problem Box_Stacks", "[fclib]") {
  const auto path = delassus::testing::shared_data_file("fclib/Box_Stacks-i0122-82-5.hdf5");
  if (!path) return;
  REQUIRE_FCLIB_ERROR(read_fclib_problem(*path), "global problems are not supported yet");
  REQUIRE_FCLIB_ERROR(read_fclib_problem(*path), "Box_Stacks-i0122-82-5.hdf5");
  REQUIRE_FCLIB_ERROR(read_fclib_solution(*path), "/fclib_global");
  REQUIRE_FCLIB_ERROR(read_fclib_guesses(*path), "/fclib_global");
}

TEST_CASE("fclib refuses files that are missing, not HDF5 or not fclib", "[fclib]") {
  TemporaryDirectory directory;
  SECTION("missing file") {
    const std::string path = directory.file("absent.hdf5");
    REQUIRE_FCLIB_ERROR(read_fclib_problem(path),
                        "cannot open problem file '" + path + "': no such file");
    REQUIRE_FCLIB_ERROR(read_fclib_solution(path), "no such file");
  }
  SECTION("a directory") {
    REQUIRE_FCLIB_ERROR(read_fclib_problem(directory.file("")), "is a directory");
  }
  SECTION("a text file") {
    const std::string path = directory.file("text.hdf5");
    std::ofstream(path) << "not an HDF5 file at all\n";
    REQUIRE_FCLIB_ERROR(read_fclib_problem(path), "'" + path + "' is not an HDF5 file");
  }
  SECTION("an HDF5 file without /fclib_local") {
    const std::string path = directory.file("other.hdf5");
    {
      RawFile file(path);
      file.group("/results");
      file.reals("/results/x", {1.0, 2.0});
    }
    REQUIRE_FCLIB_ERROR(read_fclib_problem(path),
                        "'" + path + "' is not an fclib file (no /fclib_local group)");
    REQUIRE_FCLIB_ERROR(read_fclib_guesses(path), "is not an fclib file");
  }
}

TEST_CASE("fclib silences HDF5's error printing only while it works", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("text.hdf5");
  std::ofstream(path) << "plain text\n";
  H5E_auto2_t before = nullptr;
  void* before_data = nullptr;
  REQUIRE(H5Eget_auto2(H5E_DEFAULT, &before, &before_data) >= 0);
  REQUIRE(before != nullptr);  // HDF5 prints its error stack by default
  REQUIRE_FCLIB_ERROR(read_fclib_problem(path), "is not an HDF5 file");
  H5E_auto2_t after = nullptr;
  void* after_data = nullptr;
  REQUIRE(H5Eget_auto2(H5E_DEFAULT, &after, &after_data) >= 0);
  CHECK(after == before);
  CHECK(after_data == before_data);
}

TEST_CASE("fclib refuses sizes that do not agree", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("broken.hdf5");
  RawProblem raw;
  std::string culprit;

  SECTION("spacedim 4") {
    raw.spacedim = 4;
    culprit = "/fclib_local/spacedim = 4 is not allowed; must be 2 or 3";
  }
  SECTION("W not square") {
    raw.n = 6;
    culprit = "/fclib_local/W/n = 6 but /fclib_local/W/m = 4";
  }
  SECTION("m not a multiple of spacedim") {
    raw.spacedim = 3;
    culprit = "/fclib_local/W/m = 4 is not a multiple of spacedim = 3";
  }
  SECTION("q too short") {
    raw.q = {1, 2, 3};
    culprit = "/fclib_local/vectors/q has 3 entries; it must have m = 4";
  }
  SECTION("mu of the wrong length") {
    raw.mu = {0.1, 0.2, 0.3};
    culprit = "/fclib_local/vectors/mu has 3 entries; it must have m / spacedim = 2";
  }
  SECTION("nz not a storage kind") {
    raw.nz = -3;
    culprit = "/fclib_local/W/nz = -3 is not allowed";
  }
  SECTION("CSR row pointers of the wrong count") {
    raw.p = {0, 3, 4, 7};
    culprit = "/fclib_local/W/p has 4 entries; it must have m + 1 = 5";
  }
  SECTION("row pointers not starting at 0") {
    raw.p = {1, 3, 4, 6, 7};
    culprit = "/fclib_local/W/p[0] = 1 is not allowed";
  }
  SECTION("row pointers decreasing") {
    raw.p = {0, 3, 2, 6, 7};
    culprit = "/fclib_local/W/p[2] = 2 is less than p[1] = 3";
  }
  SECTION("row pointer past nzmax") {
    raw.p = {0, 3, 4, 6, 9};
    culprit = "/fclib_local/W/p[4] = 9 exceeds /fclib_local/W/nzmax = 7";
  }
  SECTION("row pointer past the stored column indices") {
    raw.p = {0, 3, 4, 6, 9};
    raw.nzmax = 9;
    culprit = "/fclib_local/W/i has 7 entries; it needs at least p[4] = 9";
  }
  SECTION("values shorter than the row pointers") {
    raw.x.pop_back();
    culprit = "/fclib_local/W/x has 6 entries; it needs at least p[4] = 7";
  }
  SECTION("column index out of range") {
    raw.i[2] = 4;
    culprit = "/fclib_local/W/i[2] = 4 is out of range; column indices must be in [0, 4)";
  }
  SECTION("negative column index") {
    raw.i[5] = -1;
    culprit = "/fclib_local/W/i[5] = -1 is out of range";
  }
  SECTION("triplet column index out of range") {
    raw.nz = 7;
    raw.i = {0, 0, 0, 1, 2, 2, 3};
    raw.p = {0, 1, 3, 1, 0, 7, 3};
    culprit = "/fclib_local/W/p[5] = 7 is out of range; column indices (triplet p) must be in";
  }
  SECTION("triplet with fewer row indices than nz") {
    raw.nz = 7;
    raw.i = {0, 0, 0, 1, 2, 2};
    raw.p = {0, 1, 3, 1, 0, 2, 3};
    culprit = "/fclib_local/W/i has 6 entries; it needs at least nz = 7";
  }
  SECTION("triplet nz above nzmax") {
    raw.nz = 8;
    culprit = "/fclib_local/W/nz = 8 exceeds /fclib_local/W/nzmax = 7";
  }
  SECTION("a guess of the wrong length") {
    raw.guess_r = {1, 2, 3};
    raw.guess_u = {1, 2, 3};
    culprit = "/guesses/1/r has 3 entries; it must have m = 4";
  }
  require_refused(raw, path, culprit);
}

TEST_CASE("fclib refuses a file declaring 10^9 rows it does not hold, quickly", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("huge.hdf5");
  RawProblem raw;
  raw.m = raw.n = 1'000'000'000;
  std::string culprit;
  SECTION("tiny arrays") {
    culprit = "/fclib_local/vectors/q has 4 entries; it must have m = 1000000000";
  }
  SECTION("q declares 10^9 entries and holds none") {
    raw.declared_q = 1'000'000'000;
    culprit =
        "/fclib_local/vectors/q declares 1000000000 entries of 8 bytes (8000000000 bytes) but "
        "the file stores 0 bytes of it, in a file of ";
  }
  SECTION("q declares 10^9 entries and holds one deflated chunk") {
    raw.declared_q = 1'000'000'000;
    raw.declared_chunked = true;
    culprit = "/fclib_local/vectors/q declares 1000000000 entries of 8 bytes (8000000000 bytes)";
  }
  raw.write(path);
  const auto start = std::chrono::steady_clock::now();
  REQUIRE_FCLIB_ERROR(read_fclib_problem(path), culprit);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  // Three reads inside the macro; each must refuse before allocating m entries.
  CHECK(elapsed.count() < 1.0);
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("fclib refuses a solution of the wrong length", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("bad_solution.hdf5");
  RawProblem raw;
  raw.solution_r = {1, 2, 3, 4};
  raw.solution_u = {1, 2, 3, 4, 5};
  raw.write(path);
  REQUIRE_FCLIB_ERROR(read_fclib_solution(path), "/solution/u has 5 entries; it must have m = 4");
}

TEST_CASE("fclib refuses non-finite values and negative friction", "[fclib]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("values.hdf5");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RawProblem raw;
  std::string culprit;

  SECTION("NaN in q") {
    raw.q[2] = nan;
    culprit = "/fclib_local/vectors/q[2] = nan is not finite";
  }
  SECTION("NaN in W") {
    raw.x[4] = nan;
    culprit = "/fclib_local/W/x[4] = nan is not finite";
  }
  SECTION("infinity in W") {
    raw.x[0] = std::numeric_limits<double>::infinity();
    culprit = "/fclib_local/W/x[0] = inf is not finite";
  }
  SECTION("mu < 0") {
    raw.mu[1] = -0.5;
    culprit =
        "/fclib_local/vectors/mu[1] = -0.5 is not allowed; friction coefficients must be >= 0";
  }
  SECTION("NaN in mu") {
    raw.mu[0] = nan;
    culprit = "/fclib_local/vectors/mu[0] = nan is not finite";
  }
  SECTION("NaN in the guess") {
    raw.guess_r = {0, nan, 0, 0};
    raw.guess_u = {0, 0, 0, 0};
    culprit = "/guesses/1/r[1] = nan is not finite";
  }
  raw.write(path);
  REQUIRE_FCLIB_ERROR(read_fclib_problem(path), culprit);
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("fclib writer leaves nothing behind when it fails", "[fclib]") {
  TemporaryDirectory directory;
  const ContactProblem problem = random_problem(2, 3, 7u);
  SECTION("a solution of the wrong length") {
    FclibSolution solution{std::vector<double>(6, 0.0), std::vector<double>(5, 0.0)};
    const std::string path = directory.file("wrong_solution.hdf5");
    REQUIRE_FCLIB_ERROR(write_fclib_problem(path, problem, &solution),
                        "solution u has 5 entries; the problem has 6 unknowns");
    CHECK(directory.entry_count() == 0);
  }
  SECTION("a folder that does not exist") {
    const std::string path = directory.file("no/such/folder/problem.hdf5");
    REQUIRE_FCLIB_ERROR(write_fclib_problem(path, problem), "cannot write fclib file '" + path);
    CHECK(directory.entry_count() == 0);
  }
  SECTION("a target that is a directory") {
    const std::string path = directory.file("taken");
    fs::create_directories(fs::path(path) / "inside");
    REQUIRE_FCLIB_ERROR(write_fclib_problem(path, problem), "renaming");
    CHECK(directory.entry_count() == 1);  // only the directory itself
  }
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("fclib round trip keeps each contact's law and its state exactly", "[fclib][laws]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("laws.hdf5");
  // Three contacts: Signorini–Coulomb (μ 0.3), a cohesive contact (μ 0), a bond (μ 0.2) whose
  // state has full-precision values.
  ContactProblem original = random_problem(2, 3, 77u);
  const std::vector<double> mu = {0.3, 0.0, 0.2};
  ContactProblem problem =
      problem_of(2, entries_of(original.delassus()), vector_values(original.free_velocity()), mu);
  CohesiveZoneParameters bond;
  bond.normal_stiffness = 1.0 / 3.0;
  bond.tangential_stiffness = 2.0 / 7.0;
  bond.decohesion_energy = 1e-2;
  bond.viscosity = 0.0;
  bond.friction = 0.2;
  bond.breaking_adhesion = 1e-3;
  CohesiveBondStep state;
  state.adhesion = 0.123456789012345;
  state.area = 187.5;
  state.predicted_jump = Eigen::Vector2d(1.0 / 11.0, -3.0 / 13.0);
  state.jump_rate = 1e-4;
  state.time_step = 1e-4;
  const LawTable table = {
      ContactProblem::signorini_coulomb(2),
      std::make_shared<const CohesiveContactLaw2D>(CohesiveContactParameters{1e4, 0.05, 0.0}, 1e-4),
      std::make_shared<const CohesiveZoneLaw2D>(bond, state)};
  problem.set_laws(table, {0, 1, 2});
  problem.validate();
  write_fclib_problem(path, problem);

  const ContactProblem read = read_fclib_problem(path);
  REQUIRE(read.contacts() == 3);
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (PetscInt alpha = 0; alpha < 3; ++alpha) {
    CAPTURE(alpha);
    CHECK(read.law(alpha).name() == problem.law(alpha).name());
    CHECK(law_record(read.law(alpha)).values == law_record(problem.law(alpha)).values);
    // The same law: residuals and Jacobians agree bit for bit at random points.
    for (int trial = 0; trial < 5; ++trial) {
      const double r[2] = {value(generator), value(generator)};
      const double u[2] = {value(generator), value(generator)};
      const double rho[2] = {0.7, 1.3};
      double phi_a[2], phi_b[2], a_a[4], a_b[4], b_a[4], b_b[4];
      problem.law(alpha).alart_curnier(r, u, mu[alpha], rho, phi_a, a_a, b_a);
      read.law(alpha).alart_curnier(r, u, mu[alpha], rho, phi_b, a_b, b_b);
      CHECK(std::vector<double>(phi_a, phi_a + 2) == std::vector<double>(phi_b, phi_b + 2));
      CHECK(std::vector<double>(a_a, a_a + 4) == std::vector<double>(a_b, a_b + 4));
      CHECK(std::vector<double>(b_a, b_a + 4) == std::vector<double>(b_b, b_b + 4));
    }
  }
  CHECK(raw_ints(path, "/delassus_laws/law_index") == std::vector<int>{0, 1, 2});
  CHECK(raw_ints(path, "/delassus_laws/kind") == std::vector<int>{0, 2, 3});
  CHECK(open_hdf5_objects() == 0);

  // A problem of Signorini–Coulomb contacts only stays a plain fclib file.
  const std::string plain = directory.file("plain.hdf5");
  write_fclib_problem(plain, original);
  Hdf5ErrorSilence silence;
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(plain.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  CHECK(H5Lexists(file.get(), "/delassus_laws", H5P_DEFAULT) == 0);
}

TEST_CASE("fclib reads a hand-written /delassus_laws group", "[fclib][laws]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("raw_laws.hdf5");
  RawProblem raw;
  raw.laws = true;
  raw.write(path);
  const ContactProblem read = read_fclib_problem(path);
  CHECK(read.law(0).name() == "signorini_coulomb_2d");
  REQUIRE(read.law(1).name() == "cohesive_contact_2d");
  const auto& cohesive = dynamic_cast<const CohesiveContactLaw2D&>(read.law(1));
  CHECK(cohesive.parameters().force == 0.5);
  CHECK(cohesive.parameters().distance == 0.1);
  CHECK(cohesive.impulse_shift() == 0.5 * 0.01);
}

TEST_CASE("fclib refuses /delassus_laws defects by name", "[fclib][laws]") {
  TemporaryDirectory directory;
  const std::string path = directory.file("broken_laws.hdf5");
  RawProblem raw;
  raw.laws = true;
  std::string culprit;
  SECTION("format version") {
    raw.laws_version = 2;
    culprit = "/delassus_laws/format_version = 2 is not allowed; must be 1";
  }
  SECTION("no names") {
    raw.law_names = " ";
    culprit = "/delassus_laws/law_names is missing or empty";
  }
  SECTION("count 0") {
    raw.law_count = 0;
    culprit = "/delassus_laws/count = 0 is not allowed";
  }
  SECTION("kind of the wrong length") {
    raw.law_kind = {0};
    culprit = "/delassus_laws/kind has 1 entries; it must have count = 2 (one per law)";
  }
  SECTION("kind out of range") {
    raw.law_kind = {0, 4};
    culprit = "/delassus_laws/kind[1] = 4 is not allowed; must index /delassus_laws/law_names";
  }
  SECTION("unknown law name") {
    raw.law_names = "signorini_coulomb_2d magic_glue";
    raw.law_kind = {0, 1};
    culprit =
        "/delassus_laws/kind[1] = 1: law 'magic_glue' is not known; known laws: "
        "signorini_coulomb_2d";
  }
  SECTION("values of the wrong count") {
    raw.law_values = {0.5, 0.1, 0.7};
    culprit = "/delassus_laws/values has 3 entries; it must have 4";
  }
  SECTION("a value the law refuses") {
    raw.law_values = {-0.5, 0.1, 0.7, 0.01};
    culprit = "/delassus_laws law 1: law 'cohesive_contact_2d': force = -0.5";
  }
  SECTION("law index out of range") {
    raw.law_index = {0, 2};
    culprit = "/delassus_laws/law_index[1] = 2 is not allowed; must be in [0, 1]";
  }
  SECTION("law index of the wrong length") {
    raw.law_index = {0, 1, 1};
    culprit = "/delassus_laws/law_index has 3 entries; it must have m / spacedim = 2";
  }
  SECTION("mu that is not the law's") {
    raw.mu = {0.3, 0.6};
    culprit = "must equal the law's parameter friction";
  }
  require_refused(raw, path, culprit);
}

TEST_CASE("law records rebuild every recordable law and refuse the rest", "[laws]") {
  CHECK(recorded_value_count("cohesive_zone_2d") == 12);
  CHECK(recorded_value_count("signorini_coulomb_3d") == 0);
  CHECK_THROWS_WITH(recorded_value_count("glue"), Catch::Contains("law 'glue' is not known"));
  CHECK_THROWS_WITH(law_from_record("cohesive_contact_2d", std::vector<double>{1.0}),
                    Catch::Contains("law 'cohesive_contact_2d' has 1 values; it must have 4"));
  CHECK(law_from_record("signorini_coulomb_3d", {})->dimension() == 3);
  CHECK(law_record(*ContactProblem::signorini_coulomb(2)).values.empty());
}
