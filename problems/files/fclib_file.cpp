#include "problems/files/fclib_file.hpp"
#include "laws/law_record.hpp"
#include "problems/files/atomic_write.hpp"
#include "solvers/vector_values.hpp"

#include "problems/files/hdf5_file.hpp"
#include "problems/files/hdf5_probe.hpp"
#include "problems/files/hdf5_writing.hpp"
#include "solvers/error.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace delassus {

namespace {

// Largest m or stored-entry count accepted: PETSc's index type and fclib's int must hold it,
// and m + 1 as well.
constexpr std::int64_t max_size =
    std::min<std::int64_t>(std::numeric_limits<PetscInt>::max(), std::numeric_limits<int>::max()) -
    1;

// Fixed-length strings longer than this are refused rather than allocated: a title or a
// description is a few lines, and the size is a field of the file, not data it holds.
constexpr std::size_t max_string_bytes = std::size_t{1} << 24;

std::string format_real(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string str(std::int64_t value) {
  return std::to_string(value);
}

// Entries of W as compressed rows: columns ascending within each row, no repeated column.
struct CompressedRows {
  std::vector<PetscInt> row_start;  // m + 1
  std::vector<PetscInt> columns;
  std::vector<PetscScalar> values;
};

// Groups (row, column, value) entries by row, orders each row by column and sums the entries
// that share a (row, column) in the order given, so duplicates of a triplet file add up.
CompressedRows compress_entries(PetscInt rows, std::span<const PetscInt> entry_rows,
                                std::span<const PetscInt> entry_columns,
                                std::span<const PetscScalar> entry_values) {
  const std::size_t count = entry_rows.size();
  std::vector<std::size_t> start(static_cast<std::size_t>(rows) + 1, 0);
  for (const PetscInt row : entry_rows) ++start[static_cast<std::size_t>(row) + 1];
  for (std::size_t row = 0; row < static_cast<std::size_t>(rows); ++row)
    start[row + 1] += start[row];
  std::vector<std::size_t> order(count);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < count; ++k)
    order[next[static_cast<std::size_t>(entry_rows[k])]++] = k;

  CompressedRows result;
  result.row_start.assign(static_cast<std::size_t>(rows) + 1, 0);
  result.columns.reserve(count);
  result.values.reserve(count);
  for (std::size_t row = 0; row < static_cast<std::size_t>(rows); ++row) {
    const auto first = order.begin() + static_cast<std::ptrdiff_t>(start[row]);
    const auto last = order.begin() + static_cast<std::ptrdiff_t>(start[row + 1]);
    std::stable_sort(first, last, [&](std::size_t a, std::size_t b) {
      return entry_columns[a] < entry_columns[b];
    });
    const std::size_t row_begin = result.columns.size();
    for (auto k = first; k != last; ++k) {
      if (result.columns.size() > row_begin && result.columns.back() == entry_columns[*k]) {
        result.values.back() += entry_values[*k];
      } else {
        result.columns.push_back(entry_columns[*k]);
        result.values.push_back(entry_values[*k]);
      }
    }
    result.row_start[row + 1] = static_cast<PetscInt>(result.columns.size());
  }
  return result;
}

OwnedMat make_delassus_matrix(const CompressedRows& entries, PetscInt rows, int block_size) {
  OwnedMat matrix;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix.receive()));
  DELASSUS_PETSC(MatSetSizes(matrix, rows, rows, rows, rows));
  DELASSUS_PETSC(MatSetType(matrix, MATSEQAIJ));
  DELASSUS_PETSC(MatSetBlockSize(matrix, block_size));
  std::vector<PetscInt> per_row(static_cast<std::size_t>(rows));
  for (PetscInt row = 0; row < rows; ++row)
    per_row[row] = entries.row_start[row + 1] - entries.row_start[row];
  DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix, 0, per_row.data()));
  for (PetscInt row = 0; row < rows; ++row) {
    if (per_row[row] == 0) continue;
    const PetscInt first = entries.row_start[row];
    DELASSUS_PETSC(MatSetValues(matrix, 1, &row, per_row[row], &entries.columns[first],
                                &entries.values[first], INSERT_VALUES));
  }
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  return matrix;
}

OwnedVec make_vector(const std::vector<double>& values, int block_size) {
  const auto length = static_cast<PetscInt>(values.size());
  OwnedVec vector;
  DELASSUS_PETSC(VecCreate(PETSC_COMM_SELF, vector.receive()));
  DELASSUS_PETSC(VecSetSizes(vector, length, length));
  DELASSUS_PETSC(VecSetBlockSize(vector, block_size));
  DELASSUS_PETSC(VecSetType(vector, VECSEQ));
  PetscScalar* array = nullptr;
  DELASSUS_PETSC(VecGetArray(vector, &array));
  std::copy(values.begin(), values.end(), array);
  DELASSUS_PETSC(VecRestoreArray(vector, &array));
  return vector;
}

// The datasets of fclib's /fclib_local group and of the /delassus_laws extension, each spelt
// once for the reader, the writer and the probe's list of looked-up names.
struct LocalDatasets {
  std::string group = "/fclib_local";
  std::string spacedim = group + "/spacedim";
  std::string w = group + "/W";
  std::string m = w + "/m", n = w + "/n", nz = w + "/nz", nzmax = w + "/nzmax";
  std::string p = w + "/p", i = w + "/i", x = w + "/x";
  std::string vectors = group + "/vectors";
  std::string q = vectors + "/q", mu = vectors + "/mu";
  std::string info = group + "/info";
  std::string title = info + "/title", description = info + "/description",
              math_info = info + "/math_info";
};
const LocalDatasets local_datasets;

struct LawsDatasets {
  std::string group = "/delassus_laws";
  std::string format_version = group + "/format_version";
  std::string law_names = group + "/law_names";
  std::string count = group + "/count";
  std::string kind = group + "/kind";
  std::string values = group + "/values";
  std::string law_index = group + "/law_index";
};
const LawsDatasets laws_datasets;

// fclib's solution and guesses (pairs r, u) and the global problem's group, which this reader
// recognises to refuse.
struct SolutionDatasets {
  std::string solution = "/solution";
  std::string guesses = "/guesses";
  std::string number_of_guesses = guesses + "/number_of_guesses";
  std::string global_group = "/fclib_global";
  std::string guess(std::int64_t k) const { return guesses + "/" + std::to_string(k); }
  static std::string r(const std::string& pair) { return pair + "/r"; }
  static std::string u(const std::string& pair) { return pair + "/u"; }
};
const SolutionDatasets solution_datasets;

// ---------------------------------------------------------------------------------------------
// Reading

// An fclib file opened for reading, known to hold /fclib_local. Opening it fails with one Error
// that says why the file is not one; every later failure is one Error that starts with
// "problem file '<path>': " and names the dataset.
// The names the readers below look up, for the child that reads a file first
// (problems/files/hdf5_probe.hpp): the fixed ones and the first guesses.
const std::vector<std::string>& looked_up_names() {
  static const std::vector<std::string> names = [] {
    const LocalDatasets& local = local_datasets;
    const SolutionDatasets& pairs = solution_datasets;
    std::vector<std::string> list = {local.spacedim,
                                     local.m,
                                     local.n,
                                     local.nz,
                                     local.nzmax,
                                     local.p,
                                     local.i,
                                     local.x,
                                     local.q,
                                     local.mu,
                                     local.title,
                                     local.description,
                                     local.math_info,
                                     pairs.global_group,
                                     pairs.r(pairs.solution),
                                     pairs.u(pairs.solution),
                                     pairs.number_of_guesses,
                                     laws_datasets.format_version,
                                     laws_datasets.law_names,
                                     laws_datasets.count,
                                     laws_datasets.kind,
                                     laws_datasets.values,
                                     laws_datasets.law_index};
    for (int k = 1; k <= 3; ++k)
      for (const std::string& name : {pairs.r(pairs.guess(k)), pairs.u(pairs.guess(k))})
        list.push_back(name);
    return list;
  }();
  return names;
}

class FclibReader {
 public:
  explicit FclibReader(const std::string& path) : path_(path) {
    namespace fs = std::filesystem;
    std::error_code error;
    const auto status = fs::status(path, error);
    if (!fs::exists(status)) {
      if (error && error != std::errc::no_such_file_or_directory)
        throw Error("cannot open problem file '" + path + "': " + error.message());
      throw Error("cannot open problem file '" + path + "': no such file");
    }
    if (fs::is_directory(status))
      throw Error("cannot open problem file '" + path + "': it is a directory");
    if (std::FILE* stream = std::fopen(path.c_str(), "rb")) {
      std::fclose(stream);
    } else {
      throw Error("cannot open problem file '" + path + "': " + std::strerror(errno));
    }
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw Error("problem file '" + path + "' is not an HDF5 file");
    probe_hdf5_file_in_child(path, "problem file", looked_up_names());
    file_ = hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file_)
      throw Error("cannot open problem file '" + path +
                  "': HDF5 cannot open it (is another program writing it?)");
    if (!has(local_datasets.group)) {
      if (has(solution_datasets.global_group))
        throw Error("problem file '" + path + "' holds a global problem (" +
                    solution_datasets.global_group + "); global problems are not supported yet");
      throw Error("problem file '" + path + "' is not an fclib file (no " + local_datasets.group +
                  " group)");
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("problem file '" + path_ + "': " + what);
  }

  // Whether the absolute `name` exists, every group on the way included.
  bool has(const std::string& name) const {
    for (std::size_t slash = name.find('/', 1);; slash = name.find('/', slash + 1)) {
      const std::string prefix = name.substr(0, slash);
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (slash == std::string::npos) return true;
    }
  }

  // A dataset that holds one integer, as a scalar or a one-element array, of any integer type.
  std::int64_t read_integer(const std::string& name) const {
    const Hdf5Handle dataset = open_dataset(name);
    if (type_class(dataset, name) != H5T_INTEGER) fail(name + " must hold an integer");
    const std::int64_t points = point_count(dataset, name);
    if (points != 1)
      fail(name + " holds " + str(points) + " values; it must hold a single integer");
    std::int64_t value = 0;
    if (H5Dread(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0)
      fail("cannot read " + name);
    return value;
  }

  // The first `count` entries of the one-dimensional integer dataset `name`, which must hold
  // exactly (`exact`) or at least `count` entries; `requirement` says where the count comes from.
  std::vector<std::int64_t> read_integers(const std::string& name, std::int64_t count,
                                          const std::string& requirement, bool exact) const {
    const Hdf5Handle dataset = open_array(name, count, requirement, exact);
    if (type_class(dataset, name) != H5T_INTEGER) fail(name + " must hold integers");
    std::vector<std::int64_t> values(static_cast<std::size_t>(count));
    read_prefix(dataset, name, H5T_NATIVE_INT64, count, values.data());
    return values;
  }

  // Like read_integers for a dataset of numbers (floating point or integer) that must be finite.
  std::vector<double> read_reals(const std::string& name, std::int64_t count,
                                 const std::string& requirement, bool exact) const {
    const Hdf5Handle dataset = open_array(name, count, requirement, exact);
    const H5T_class_t kind = type_class(dataset, name);
    if (kind != H5T_FLOAT && kind != H5T_INTEGER) fail(name + " must hold numbers");
    std::vector<double> values(static_cast<std::size_t>(count));
    read_prefix(dataset, name, H5T_NATIVE_DOUBLE, count, values.data());
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]))
        fail(name + "[" + str(static_cast<std::int64_t>(k)) + "] = " + format_real(values[k]) +
             " is not finite; entries must be finite numbers");
    return values;
  }

  // A vector of exactly `length` finite numbers.
  std::vector<double> read_vector(const std::string& name, std::int64_t length,
                                  const std::string& requirement) const {
    return read_reals(name, length, requirement, true);
  }

  // A string dataset, fixed or variable length; "" when `name` is absent.
  std::string read_string(const std::string& name) const {
    if (!has(name)) return {};
    const Hdf5Handle dataset = open_dataset(name);
    const Hdf5Handle type = hdf5_datatype_handle(H5Dget_type(dataset.get()));
    if (!type) fail("cannot read the type of " + name);
    if (H5Tget_class(type.get()) != H5T_STRING) fail(name + " must hold a string");
    const std::int64_t points = point_count(dataset, name);
    if (points != 1) fail(name + " holds " + str(points) + " values; it must hold one string");
    const htri_t variable = H5Tis_variable_str(type.get());
    const Hdf5Handle memory = hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
    if (variable < 0 || !memory || H5Tset_cset(memory.get(), H5Tget_cset(type.get())) < 0)
      fail("cannot read " + name);
    if (variable > 0) {
      const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
      char* text = nullptr;
      if (!space || H5Tset_size(memory.get(), H5T_VARIABLE) < 0 ||
          H5Dread(dataset.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0)
        fail("cannot read " + name);
      std::string result = text != nullptr ? text : "";
      H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, &text);
      return result;
    }
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0 || size > max_string_bytes)
      fail(name + " is a string of " + std::to_string(size) + " bytes; at most " +
           std::to_string(max_string_bytes) + " are allowed");
    // One byte more than the file's size, null terminated: whatever the file's padding, no
    // character is lost.
    std::vector<char> text(size + 1, '\0');
    if (H5Tset_size(memory.get(), size + 1) < 0 ||
        H5Tset_strpad(memory.get(), H5T_STR_NULLTERM) < 0 ||
        H5Dread(dataset.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0)
      fail("cannot read " + name);
    text.back() = '\0';
    return std::string(text.data());
  }

 private:
  Hdf5Handle open_dataset(const std::string& name) const {
    if (!has(name)) fail(name + " is missing");
    Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT));
    if (!dataset) fail(name + " is not a dataset");
    return dataset;
  }

  H5T_class_t type_class(const Hdf5Handle& dataset, const std::string& name) const {
    const Hdf5Handle type = hdf5_datatype_handle(H5Dget_type(dataset.get()));
    if (!type) fail("cannot read the type of " + name);
    // A number is at most 16 bytes wide; a (corrupt) type of 4 GB per element would make
    // H5Dread allocate that much for its conversion buffer (found by fclib_fuzzer).
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0 || size > 16)
      fail(name + " has elements of " + str(static_cast<std::int64_t>(size)) +
           " bytes; numbers must be 1 to 16 bytes wide");
    return H5Tget_class(type.get());
  }

  std::int64_t point_count(const Hdf5Handle& dataset, const std::string& name) const {
    const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    const hssize_t points = space ? H5Sget_simple_extent_npoints(space.get()) : -1;
    if (points < 0) fail("cannot read the extent of " + name);
    return static_cast<std::int64_t>(points);
  }

  // Opens a one-dimensional dataset (a scalar counts as one entry) and checks its extent
  // against `count` before anything is allocated for it.
  Hdf5Handle open_array(const std::string& name, std::int64_t count, const std::string& requirement,
                        bool exact) const {
    Hdf5Handle dataset = open_dataset(name);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    const int rank = space ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0) fail("cannot read the extent of " + name);
    if (rank > 1)
      fail(name + " has " + std::to_string(rank) + " dimensions; it must be one-dimensional");
    const std::int64_t length = point_count(dataset, name);
    if (exact && length != count)
      fail(name + " has " + str(length) + " entries; it must have " + requirement);
    if (length < count)
      fail(name + " has " + str(length) + " entries; it needs at least " + requirement);
    check_stored(dataset, name, count);
    return dataset;
  }

  // Refuses a dataset whose first `count` entries the file does not hold. HDF5 lets a dataset
  // declare any extent and reads unwritten parts as the fill value, so a 2 kB file can declare
  // 10⁹ entries of q: reading them would allocate gigabytes on the word of one field. Only the
  // layouts that keep the data inside this file are read (not external files, not virtual
  // datasets, which point elsewhere), and the bytes the entries need must be either stored
  // for the dataset (H5Dget_storage_size, times deflate's bound of 1032:1 from zlib's
  // technical details when the dataset is filtered) or at most the file's size; checked
  // before anything is allocated for them.
  void check_stored(const Hdf5Handle& dataset, const std::string& name, std::int64_t count) const {
    if (count == 0) return;
    const Hdf5Handle type = hdf5_datatype_handle(H5Dget_type(dataset.get()));
    const std::size_t element_bytes = type ? H5Tget_size(type.get()) : 0;
    const Hdf5Handle creation(H5Dget_create_plist(dataset.get()), H5Pclose);
    if (element_bytes == 0 || !creation) fail("cannot read the storage of " + name);
    const H5D_layout_t layout = H5Pget_layout(creation.get());
    if (layout != H5D_COMPACT && layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED)
      fail(name +
           " is not stored in this file (a virtual dataset); only data the file holds "
           "is read");
    if (H5Pget_external_count(creation.get()) != 0)
      fail(name + " is stored in external files; only data the file holds is read");
    const double compression = H5Pget_nfilters(creation.get()) > 0 ? 1032.0 : 1.0;
    const double needed = static_cast<double>(count) * static_cast<double>(element_bytes);
    const hsize_t stored = H5Dget_storage_size(dataset.get());
    hsize_t file_bytes = 0;
    if (H5Fget_filesize(file_.get(), &file_bytes) < 0) file_bytes = 0;
    // Siconos leaves /solution and /guesses declared but unwritten (storage 0, read as zeros):
    // a dataset no larger than the whole file is accepted even when its storage is not there.
    if (needed <= static_cast<double>(stored) * compression ||
        needed <= static_cast<double>(file_bytes))
      return;
    char needed_text[32];
    std::snprintf(needed_text, sizeof needed_text, "%.0f", needed);
    fail(name + " declares " + str(count) + " entries of " + std::to_string(element_bytes) +
         " bytes (" + needed_text + " bytes) but the file stores " + std::to_string(stored) +
         " bytes of it, in a file of " + std::to_string(file_bytes) +
         " bytes; refused before allocating");
  }

  // Reads entries [0, count) of `dataset`, converted to `memory_type`.
  void read_prefix(const Hdf5Handle& dataset, const std::string& name, hid_t memory_type,
                   std::int64_t count, void* values) const {
    if (count == 0) return;
    if (point_count(dataset, name) == count) {
      if (H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
        fail("cannot read " + name);
      return;
    }
    const hsize_t start = 0, extent = static_cast<hsize_t>(count);
    const Hdf5Handle file_space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    const Hdf5Handle memory_space = hdf5_dataspace_handle(H5Screate_simple(1, &extent, nullptr));
    if (!file_space || !memory_space ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &extent, nullptr) <
            0 ||
        H5Dread(dataset.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT,
                values) < 0)
      fail("cannot read " + name);
  }

  std::string path_;
  Hdf5ErrorSilence silence_;  // before file_: HDF5 stays quiet until file_ is closed
  Hdf5Handle file_;
};

constexpr int laws_format_version = 1;

struct LocalSizes {
  int spacedim = 0;
  std::int64_t m = 0;  // rows = columns of W
};

LocalSizes read_local_sizes(const FclibReader& file) {
  const LocalDatasets& local = local_datasets;
  LocalSizes sizes;
  const std::int64_t spacedim = file.read_integer(local.spacedim);
  if (spacedim != 2 && spacedim != 3)
    file.fail(local.spacedim + " = " + str(spacedim) + " is not allowed; must be 2 or 3");
  sizes.spacedim = static_cast<int>(spacedim);
  sizes.m = file.read_integer(local.m);
  if (sizes.m < 0 || sizes.m > max_size)
    file.fail(local.m + " = " + str(sizes.m) + " is not allowed; must be in [0, " + str(max_size) +
              "]");
  const std::int64_t n = file.read_integer(local.n);
  if (n != sizes.m)
    file.fail(local.n + " = " + str(n) + " but " + local.m + " = " + str(sizes.m) +
              "; W must be square");
  if (sizes.m % sizes.spacedim != 0)
    file.fail(local.m + " = " + str(sizes.m) +
              " is not a multiple of spacedim = " + str(sizes.spacedim));
  return sizes;
}

// Checks that `indices` lie in [0, bound) and returns them as PETSc indices.
std::vector<PetscInt> checked_indices(const FclibReader& file, const std::string& name,
                                      const std::vector<std::int64_t>& indices, std::int64_t bound,
                                      const std::string& what) {
  std::vector<PetscInt> result(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] < 0 || indices[k] >= bound)
      file.fail(name + "[" + str(static_cast<std::int64_t>(k)) + "] = " + str(indices[k]) +
                " is out of range; " + what + " must be in [0, " + str(bound) + ")");
    result[k] = static_cast<PetscInt>(indices[k]);
  }
  return result;
}

// W in any of fclib's three storages, as compressed rows; every index and value checked.
CompressedRows read_delassus(const FclibReader& file, const LocalSizes& sizes) {
  const LocalDatasets& local = local_datasets;
  const std::string &p_name = local.p, &i_name = local.i, &x_name = local.x;
  const std::int64_t m = sizes.m;
  const std::int64_t nz = file.read_integer(local.nz);
  const std::int64_t nzmax = file.read_integer(local.nzmax);
  if (nz < -2 || nz > max_size)
    file.fail(local.nz + " = " + str(nz) +
              " is not allowed; must be -2 (CSR), -1 (CSC) or a triplet entry count >= 0");
  if (nzmax < 0 || nzmax > max_size)
    file.fail(local.nzmax + " = " + str(nzmax) + " is not allowed; must be in [0, " +
              str(max_size) + "]");

  std::vector<PetscInt> rows, columns;
  std::vector<double> values;
  if (nz >= 0) {  // triplet: i = rows, p = columns
    if (nz > nzmax)
      file.fail(local.nz + " = " + str(nz) + " exceeds " + local.nzmax + " = " + str(nzmax));
    const std::string requirement = "nz = " + str(nz) + " (triplet entries)";
    rows = checked_indices(file, i_name, file.read_integers(i_name, nz, requirement, false), m,
                           "row indices (triplet i)");
    columns = checked_indices(file, p_name, file.read_integers(p_name, nz, requirement, false), m,
                              "column indices (triplet p)");
    values = file.read_reals(x_name, nz, requirement, false);
  } else {  // compressed: p = pointers, i = the other index
    const bool csr = nz == -2;
    const std::string pointers = csr ? "row pointers" : "column pointers";
    const std::vector<std::int64_t> p =
        file.read_integers(p_name, m + 1,
                           std::string(csr ? "m" : "n") + " + 1 = " + str(m + 1) + " (" + pointers +
                               ", nz = " + str(nz) + (csr ? " is CSR)" : " is CSC)"),
                           true);
    if (p[0] != 0)
      file.fail(p_name + "[0] = " + str(p[0]) + " is not allowed; the first of the " + pointers +
                " must be 0");
    for (std::int64_t k = 1; k <= m; ++k)
      if (p[k] < p[k - 1])
        file.fail(p_name + "[" + str(k) + "] = " + str(p[k]) + " is less than p[" + str(k - 1) +
                  "] = " + str(p[k - 1]) + "; " + pointers + " must not decrease");
    const std::int64_t stored = p[m];
    if (stored > nzmax)
      file.fail(p_name + "[" + str(m) + "] = " + str(stored) + " exceeds " + local.nzmax + " = " +
                str(nzmax) + "; the " + pointers + " must end within the stored entries");
    const std::string requirement =
        "p[" + str(m) + "] = " + str(stored) + " (the entries the " + pointers + " cover)";
    std::vector<PetscInt> other =
        checked_indices(file, i_name, file.read_integers(i_name, stored, requirement, false), m,
                        csr ? "column indices" : "row indices");
    values = file.read_reals(x_name, stored, requirement, false);
    std::vector<PetscInt> expanded(static_cast<std::size_t>(stored));
    for (std::int64_t line = 0; line < m; ++line)
      std::fill(expanded.begin() + p[line], expanded.begin() + p[line + 1],
                static_cast<PetscInt>(line));
    rows = csr ? std::move(expanded) : std::move(other);
    columns = csr ? std::move(other) : std::move(expanded);
  }
  return compress_entries(static_cast<PetscInt>(m), rows, columns, values);
}

// Number of guesses: /guesses/number_of_guesses, or the groups 1, 2, … when it is absent.
std::int64_t guess_count(const FclibReader& file) {
  const SolutionDatasets& pairs = solution_datasets;
  if (!file.has(pairs.guesses)) return 0;
  if (file.has(pairs.number_of_guesses)) {
    const std::int64_t count = file.read_integer(pairs.number_of_guesses);
    if (count < 0)
      file.fail(pairs.number_of_guesses + " = " + str(count) + " is not allowed; must be >= 0");
    return count;
  }
  std::int64_t count = 0;
  while (file.has(pairs.guess(count + 1))) ++count;
  return count;
}

std::string unknowns_requirement(std::int64_t m) {
  return "m = " + str(m) + " (the unknowns of the problem in this file)";
}

FclibSolution read_pair(const FclibReader& file, const std::string& group, std::int64_t m) {
  FclibSolution pair;
  pair.impulse = file.read_vector(SolutionDatasets::r(group), m, unknowns_requirement(m));
  pair.velocity = file.read_vector(SolutionDatasets::u(group), m, unknowns_requirement(m));
  return pair;
}

// The /delassus_laws extension (header): the law table and each contact's index into it, or
// nothing when the file has no such group (every contact Signorini–Coulomb).
struct RecordedLaws {
  LawTable laws;
  std::vector<int> law_index;
};

std::optional<RecordedLaws> read_laws(const FclibReader& file, std::int64_t contacts) {
  if (!file.has(laws_datasets.group)) return std::nullopt;
  const std::int64_t version = file.read_integer(laws_datasets.format_version);
  if (version != laws_format_version)
    file.fail(laws_datasets.format_version + " = " + str(version) + " is not allowed; must be " +
              str(laws_format_version));
  std::vector<std::string> names;
  std::istringstream words(file.read_string(laws_datasets.law_names));
  for (std::string word; words >> word;) names.push_back(word);
  if (names.empty()) file.fail(laws_datasets.law_names + " is missing or empty");
  const std::int64_t count = file.read_integer(laws_datasets.count);
  if (count < 1 || count > max_size)
    file.fail(laws_datasets.count + " = " + str(count) + " is not allowed; must be in [1, " +
              str(max_size) + "]");
  const std::vector<std::int64_t> kinds = file.read_integers(
      laws_datasets.kind, count, "count = " + str(count) + " (one per law)", true);
  std::int64_t total = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const std::string at = laws_datasets.kind + "[" + str(static_cast<std::int64_t>(k)) + "] = ";
    if (kinds[k] < 0 || kinds[k] >= static_cast<std::int64_t>(names.size()))
      file.fail(at + str(kinds[k]) + " is not allowed; must index " + laws_datasets.law_names +
                " (0 to " + str(static_cast<std::int64_t>(names.size()) - 1) + ")");
    try {
      total += static_cast<std::int64_t>(recorded_value_count(names[kinds[k]]));
    } catch (const std::invalid_argument& unknown) {
      file.fail(at + str(kinds[k]) + ": " + unknown.what());
    }
  }
  const std::vector<double> values =
      file.read_vector(laws_datasets.values, total,
                       str(total) + " (the values of the laws of " + laws_datasets.kind + ")");
  const std::vector<std::int64_t> index =
      file.read_integers(laws_datasets.law_index, contacts,
                         "m / spacedim = " + str(contacts) + " (one per contact)", true);
  RecordedLaws recorded;
  recorded.laws.reserve(kinds.size());
  std::size_t offset = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const std::string& name = names[kinds[k]];
    const std::size_t length = recorded_value_count(name);
    try {
      recorded.laws.push_back(law_from_record(name, std::span(values).subspan(offset, length)));
    } catch (const std::invalid_argument& refused) {
      file.fail(laws_datasets.group + " law " + str(static_cast<std::int64_t>(k)) + ": " +
                refused.what());
    }
    offset += length;
  }
  recorded.law_index.reserve(index.size());
  for (std::size_t alpha = 0; alpha < index.size(); ++alpha) {
    if (index[alpha] < 0 || index[alpha] >= count)
      file.fail(laws_datasets.law_index + "[" + str(static_cast<std::int64_t>(alpha)) + "] = " +
                str(index[alpha]) + " is not allowed; must be in [0, " + str(count - 1) + "]");
    recorded.law_index.push_back(static_cast<int>(index[alpha]));
  }
  return recorded;
}

// ---------------------------------------------------------------------------------------------
// Writing

// A new HDF5 file at a temporary name, written dataset by dataset. Every failure is one Error
// that starts with "cannot write fclib file '<target>': ".
class FclibWriter {
 public:
  FclibWriter(const std::string& target, const std::string& temporary) : target_(target) {
    file_ = hdf5_file_handle(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!file_) fail("cannot create the temporary file '" + temporary + "'");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("cannot write fclib file '" + target_ + "': " + what);
  }

  void group(const std::string& name) {
    const Hdf5Handle group = hdf5_group_handle(
        H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!group) fail("cannot create group " + name);
  }

  void integers(const std::string& name, std::span<const int> values) {
    array(name, H5T_STD_I32LE, H5T_NATIVE_INT, values.size(), values.data());
  }
  void integer(const std::string& name, int value) { integers(name, std::span(&value, 1)); }
  void reals(const std::string& name, std::span<const double> values) {
    array(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), values.data());
  }

  // A scalar, null-terminated fixed-length string, as H5LTmake_dataset_string writes it.
  void string(const std::string& name, const std::string& text) {
    const bool ascii = std::all_of(text.begin(), text.end(),
                                   [](char c) { return static_cast<unsigned char>(c) < 0x80; });
    const Hdf5Handle type = hdf5_string_type(text.size() + 1);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
    if (!type || !space || H5Tset_cset(type.get(), ascii ? H5T_CSET_ASCII : H5T_CSET_UTF8) < 0)
      fail("cannot create the string type of " + name);
    if (!write_hdf5_dataset(file_.get(), name.c_str(), type.get(), type.get(), space.get(),
                            text.c_str()))
      fail("cannot write dataset " + name);
  }

  // Closes the file; closing flushes, so its status is the last write's.
  void finish() {
    if (file_.close() < 0) fail("closing the temporary file failed");
  }

 private:
  void array(const std::string& name, hid_t file_type, hid_t memory_type, std::size_t length,
             const void* values) {
    if (!write_hdf5_array(file_.get(), name.c_str(), file_type, memory_type, length, 0, values))
      fail("cannot write dataset " + name);
  }

  std::string target_;
  Hdf5ErrorSilence silence_;  // before file_: HDF5 stays quiet until file_ is closed
  Hdf5Handle file_;
};

// One row of a Mat, restored when it goes out of scope.
class MatrixRow {
 public:
  MatrixRow(Mat matrix, PetscInt row) : matrix_(matrix), row_(row) {
    DELASSUS_PETSC(MatGetRow(matrix_, row_, &count_, &columns_, &values_));
  }
  MatrixRow(const MatrixRow&) = delete;
  MatrixRow& operator=(const MatrixRow&) = delete;
  ~MatrixRow() { MatRestoreRow(matrix_, row_, &count_, &columns_, &values_); }
  std::span<const PetscInt> columns() const { return {columns_, static_cast<std::size_t>(count_)}; }
  std::span<const PetscScalar> values() const {
    return {values_, static_cast<std::size_t>(count_)};
  }

 private:
  Mat matrix_;
  PetscInt row_;
  PetscInt count_ = 0;
  const PetscInt* columns_ = nullptr;
  const PetscScalar* values_ = nullptr;
};

// W as fclib stores it: the three arrays and the nz that names their kind.
struct FclibMatrix {
  int nz = -2;
  std::vector<int> p, i;
  std::vector<double> x;
};

FclibMatrix fclib_matrix(const ContactProblem& problem, FclibMatrixFormat format,
                         const std::string& path) {
  const Mat delassus = problem.delassus();
  const PetscInt m = problem.size();
  PetscInt first_row = 0, end_row = 0;
  DELASSUS_PETSC(MatGetOwnershipRange(delassus, &first_row, &end_row));
  if (first_row != 0 || end_row != m)
    throw Error("cannot write fclib file '" + path + "': W must be held by one process");
  std::vector<PetscInt> rows, columns;
  std::vector<PetscScalar> values;
  for (PetscInt row = 0; row < m; ++row) {
    const MatrixRow entries(delassus, row);
    rows.insert(rows.end(), entries.columns().size(), row);
    columns.insert(columns.end(), entries.columns().begin(), entries.columns().end());
    values.insert(values.end(), entries.values().begin(), entries.values().end());
  }
  const CompressedRows csr = compress_entries(m, rows, columns, values);
  const std::size_t stored = csr.columns.size();
  if (static_cast<std::int64_t>(stored) > max_size || m > max_size)
    throw Error("cannot write fclib file '" + path + "': W is too large for fclib's int indices");

  FclibMatrix result;
  result.x.resize(stored);
  result.i.resize(stored);
  switch (format) {
    case FclibMatrixFormat::csr:
      result.nz = -2;
      result.p.assign(csr.row_start.begin(), csr.row_start.end());
      result.i.assign(csr.columns.begin(), csr.columns.end());
      result.x.assign(csr.values.begin(), csr.values.end());
      break;
    case FclibMatrixFormat::csc: {
      result.nz = -1;
      result.p.assign(static_cast<std::size_t>(m) + 1, 0);
      for (const PetscInt column : csr.columns) ++result.p[static_cast<std::size_t>(column) + 1];
      for (PetscInt column = 0; column < m; ++column) result.p[column + 1] += result.p[column];
      std::vector<int> next(result.p.begin(), result.p.end() - 1);
      for (PetscInt row = 0; row < m; ++row)
        for (PetscInt k = csr.row_start[row]; k < csr.row_start[row + 1]; ++k) {
          const int slot = next[csr.columns[k]]++;
          result.i[slot] = static_cast<int>(row);
          result.x[slot] = PetscRealPart(csr.values[k]);
        }
      break;
    }
    case FclibMatrixFormat::triplet:
      result.nz = static_cast<int>(stored);
      result.p.assign(csr.columns.begin(), csr.columns.end());  // p = columns
      for (PetscInt row = 0; row < m; ++row)                    // i = rows
        std::fill(result.i.begin() + csr.row_start[row], result.i.begin() + csr.row_start[row + 1],
                  static_cast<int>(row));
      result.x.assign(csr.values.begin(), csr.values.end());
      break;
  }
  return result;
}

// The /delassus_laws extension, written only when some law is not Signorini–Coulomb (so plain
// friction problems stay plain fclib files). Recorded before the file is opened: a law that
// cannot be recorded leaves nothing behind.
struct LawsExtension {
  std::string names;
  std::vector<int> kinds;
  std::vector<double> values;
  std::vector<int> law_index;
};

std::optional<LawsExtension> laws_extension(const ContactProblem& problem,
                                            const std::string& path) {
  const LawTable& laws = problem.laws();
  const bool coulomb_only = std::all_of(laws.begin(), laws.end(), [](const auto& law) {
    return law->name() == "signorini_coulomb_2d" || law->name() == "signorini_coulomb_3d";
  });
  if (coulomb_only) return std::nullopt;
  LawsExtension extension;
  const std::span<const std::string_view> names = recorded_law_names();
  for (const std::string_view name : names) {
    if (!extension.names.empty()) extension.names += ' ';
    extension.names.append(name);
  }
  for (const auto& law : laws) {
    LawRecord record;
    try {
      record = law_record(*law);
    } catch (const std::invalid_argument& refused) {
      throw Error("cannot write fclib file '" + path + "': " + refused.what());
    }
    const auto kind = std::find(names.begin(), names.end(), record.name) - names.begin();
    extension.kinds.push_back(static_cast<int>(kind));
    extension.values.insert(extension.values.end(), record.values.begin(), record.values.end());
  }
  extension.law_index.assign(problem.law_index().begin(), problem.law_index().end());
  return extension;
}

void write_laws(FclibWriter& file, const LawsExtension& extension) {
  file.group(laws_datasets.group);
  file.integer(laws_datasets.format_version, laws_format_version);
  file.string(laws_datasets.law_names, extension.names);
  file.integer(laws_datasets.count, static_cast<int>(extension.kinds.size()));
  file.integers(laws_datasets.kind, extension.kinds);
  file.reals(laws_datasets.values, extension.values);
  file.integers(laws_datasets.law_index, extension.law_index);
}

void write_local_file(FclibWriter& file, const ContactProblem& problem, const FclibMatrix& w,
                      const LawsExtension* laws, const FclibSolution* solution) {
  const int m = static_cast<int>(problem.size());
  const int stored = static_cast<int>(w.x.size());
  const LocalDatasets& local = local_datasets;
  file.group(local.group);
  file.integer(local.spacedim, problem.dimension());
  file.group(local.w);
  file.integer(local.m, m);
  file.integer(local.n, m);
  file.integer(local.nz, w.nz);
  file.integer(local.nzmax, stored);
  file.integers(local.p, w.p);
  file.integers(local.i, w.i);
  file.reals(local.x, w.x);
  file.group(local.vectors);
  file.reals(local.q, vector_values(problem.free_velocity()));
  file.reals(local.mu, problem.friction());
  if (!problem.title.empty() || !problem.description.empty() || !problem.math_info.empty()) {
    file.group(local.info);
    if (!problem.title.empty()) file.string(local.title, problem.title);
    if (!problem.description.empty()) file.string(local.description, problem.description);
    if (!problem.math_info.empty()) file.string(local.math_info, problem.math_info);
  }
  if (laws != nullptr) write_laws(file, *laws);
  if (solution != nullptr) {
    const SolutionDatasets& pairs = solution_datasets;
    file.group(pairs.solution);
    file.reals(pairs.r(pairs.solution), solution->impulse);
    file.reals(pairs.u(pairs.solution), solution->velocity);
  }
  file.finish();
}

}  // namespace

ContactProblem read_fclib_problem(const std::string& path) {
  const FclibReader file(path);
  const LocalSizes sizes = read_local_sizes(file);
  const std::int64_t contacts = sizes.m / sizes.spacedim;
  // The vectors first: their lengths are the cheapest check that the file holds what it says.
  const LocalDatasets& local = local_datasets;
  std::vector<double> q =
      file.read_vector(local.q, sizes.m, "m = " + str(sizes.m) + " (rows of W)");
  std::vector<double> mu = file.read_vector(
      local.mu, contacts, "m / spacedim = " + str(contacts) + " (one per contact)");
  for (std::size_t alpha = 0; alpha < mu.size(); ++alpha)
    if (mu[alpha] < 0.0)
      file.fail(local.mu + "[" + str(static_cast<std::int64_t>(alpha)) + "] = " +
                format_real(mu[alpha]) + " is not allowed; friction coefficients must be >= 0");
  const CompressedRows w = read_delassus(file, sizes);
  const bool has_guess = guess_count(file) > 0;
  std::vector<double> guess;
  if (has_guess)
    guess = file.read_vector(SolutionDatasets::r(solution_datasets.guess(1)), sizes.m,
                             unknowns_requirement(sizes.m));
  std::string title = file.read_string(local.title);
  std::string description = file.read_string(local.description);
  std::string math_info = file.read_string(local.math_info);
  std::optional<RecordedLaws> laws = read_laws(file, contacts);

  try {
    ContactProblem problem(sizes.spacedim,
                           make_delassus_matrix(w, static_cast<PetscInt>(sizes.m), sizes.spacedim),
                           make_vector(q, sizes.spacedim), std::move(mu));
    if (has_guess) problem.set_initial_guess(make_vector(guess, sizes.spacedim));
    if (laws) problem.set_laws(std::move(laws->laws), std::move(laws->law_index));
    problem.title = std::move(title);
    problem.description = std::move(description);
    problem.math_info = std::move(math_info);
    problem.validate();
    return problem;
  } catch (const Error& error) {
    file.fail(error.what());
  }
}

std::optional<FclibSolution> read_fclib_solution(const std::string& path) {
  const FclibReader file(path);
  const LocalSizes sizes = read_local_sizes(file);
  if (!file.has(solution_datasets.solution)) return std::nullopt;
  return read_pair(file, solution_datasets.solution, sizes.m);
}

std::vector<FclibSolution> read_fclib_guesses(const std::string& path) {
  const FclibReader file(path);
  const LocalSizes sizes = read_local_sizes(file);
  const std::int64_t count = guess_count(file);
  std::vector<FclibSolution> guesses;
  for (std::int64_t k = 1; k <= count; ++k) {
    const std::string group = solution_datasets.guess(k);
    if (!file.has(group))
      file.fail(solution_datasets.number_of_guesses + " = " + str(count) + " but " + group +
                " is missing");
    guesses.push_back(read_pair(file, group, sizes.m));
  }
  return guesses;
}

FclibSolution fclib_solution(const ContactProblem& problem, Vec impulse) {
  OwnedVec velocity = create_impulse_vector(problem);
  DELASSUS_PETSC(MatMultAdd(problem.delassus(), impulse, problem.free_velocity(), velocity));
  return {vector_values(impulse), vector_values(velocity)};
}

void write_fclib_problem(const std::string& path, const ContactProblem& problem,
                         const FclibSolution* solution, FclibMatrixFormat format) {
  const auto m = static_cast<std::size_t>(problem.size());
  if (solution != nullptr) {
    for (const auto& [name, values] :
         {std::pair{"r", &solution->impulse}, std::pair{"u", &solution->velocity}})
      if (values->size() != m)
        throw Error("cannot write fclib file '" + path + "': solution " + name + " has " +
                    std::to_string(values->size()) + " entries; the problem has " +
                    std::to_string(m) + " unknowns");
  }
  const FclibMatrix w = fclib_matrix(problem, format, path);
  const std::optional<LawsExtension> laws = laws_extension(problem, path);

  write_atomically(path, "fclib file", [&](const std::string& temporary) {
    FclibWriter file(path, temporary);
    write_local_file(file, problem, w, laws ? &*laws : nullptr, solution);
  });
}

}  // namespace delassus
