#include "problems/run_output.hpp"

#include "solvers/atomic_write.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

namespace delassus {

namespace {

// The columns of /steps: name and how a record gives its value.
struct RealColumn {
  const char* name;
  double (*value)(const StepRecord&);
};
struct IntegerColumn {
  const char* name;
  long long (*value)(const StepRecord&);
};

constexpr RealColumn kRealColumns[] = {
    {"time", [](const StepRecord& r) { return r.time; }},
    {"error", [](const StepRecord& r) { return r.error; }},
    {"seconds_detect", [](const StepRecord& r) { return r.seconds_detect; }},
    {"seconds_assemble", [](const StepRecord& r) { return r.seconds_assemble; }},
    {"seconds_solve", [](const StepRecord& r) { return r.seconds_solve; }},
    {"seconds_update", [](const StepRecord& r) { return r.seconds_update; }},
};
constexpr IntegerColumn kIntegerColumns[] = {
    {"step", [](const StepRecord& r) { return static_cast<long long>(r.step); }},
    {"contacts", [](const StepRecord& r) { return static_cast<long long>(r.contacts); }},
    {"added", [](const StepRecord& r) { return static_cast<long long>(r.added); }},
    {"removed", [](const StepRecord& r) { return static_cast<long long>(r.removed); }},
    {"pattern_reused", [](const StepRecord& r) { return r.pattern_reused ? 1LL : 0LL; }},
    {"solved", [](const StepRecord& r) { return r.solved ? 1LL : 0LL; }},
    {"iterations", [](const StepRecord& r) { return static_cast<long long>(r.iterations); }},
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error("cannot write run output '" + path + "': " + what);
}

Hdf5Handle fixed_string_type(std::size_t bytes) {
  Hdf5Handle type = hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
  if (!type || H5Tset_size(type.get(), bytes) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0)
    return {};
  return type;
}

void string_attribute(const std::string& path, hid_t object, const char* name,
                      const std::string& text) {
  const Hdf5Handle type = fixed_string_type(text.size() + 1);
  const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
  const Hdf5Handle attribute(
      type && space ? H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT)
                    : H5I_INVALID_HID,
      H5Aclose);
  if (!attribute || H5Awrite(attribute.get(), type.get(), text.c_str()) < 0)
    fail(path, std::string("attribute ") + name);
}

template <typename Value>
void scalar_attribute(const std::string& path, hid_t object, const char* name, hid_t file_type,
                      hid_t memory_type, Value value) {
  const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
  const Hdf5Handle attribute(
      space ? H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT)
            : H5I_INVALID_HID,
      H5Aclose);
  if (!attribute || H5Awrite(attribute.get(), memory_type, &value) < 0)
    fail(path, std::string("attribute ") + name);
}

// An empty 1D dataset of unlimited length, chunked by `chunk` rows.
void create_series(const std::string& path, hid_t group, const char* name, hid_t type,
                   std::size_t chunk) {
  const hsize_t initial = 0, unlimited = H5S_UNLIMITED, rows = chunk;
  const Hdf5Handle space = hdf5_dataspace_handle(H5Screate_simple(1, &initial, &unlimited));
  const Hdf5Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space || !properties || H5Pset_chunk(properties.get(), 1, &rows) < 0)
    fail(path, std::string("dataset /steps/") + name);
  const Hdf5Handle dataset = hdf5_dataset_handle(
      H5Dcreate2(group, name, type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT));
  if (!dataset) fail(path, std::string("dataset /steps/") + name);
}

// Appends `count` rows at `offset` to the 1D dataset `name` of `group`.
void append_series(const std::string& path, hid_t group, const char* name, hid_t memory_type,
                   std::size_t offset, std::size_t count, const void* values) {
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name, H5P_DEFAULT));
  const hsize_t extent = offset + count, start = offset, rows = count;
  if (!dataset || H5Dset_extent(dataset.get(), &extent) < 0)
    fail(path, std::string("extending /steps/") + name);
  const Hdf5Handle file_space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
  const Hdf5Handle memory_space = hdf5_dataspace_handle(H5Screate_simple(1, &rows, nullptr));
  if (!file_space || !memory_space ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &rows, nullptr) < 0 ||
      H5Dwrite(dataset.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT,
               values) < 0)
    fail(path, std::string("writing /steps/") + name);
}

// A dataset rows × columns (columns = 0: 1D) of doubles or ints.
void write_array(const std::string& path, hid_t group, const char* name, hid_t file_type,
                 hid_t memory_type, std::size_t rows, std::size_t columns, const void* values) {
  const hsize_t extent[2] = {rows, columns};
  const Hdf5Handle space =
      hdf5_dataspace_handle(H5Screate_simple(columns == 0 ? 1 : 2, extent, nullptr));
  const Hdf5Handle dataset = hdf5_dataset_handle(
      space ? H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
            : H5I_INVALID_HID);
  if (!dataset ||
      (rows > 0 && H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0))
    fail(path, std::string("dataset ") + name);
}

}  // namespace

RunOutput::RunOutput(std::string path, const RunDescription& description, const BodyState& state)
    : path_(std::move(path)), temporary_(temporary_path(path_)) {
  file_ = hdf5_file_handle(H5Fcreate(temporary_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file_)
    throw Error("option -output: cannot create '" + path_ + "' (temporary '" + temporary_ +
                "'): check that its folder exists and is writable");
  try {
    const Hdf5Handle run =
        hdf5_group_handle(H5Gcreate2(file_.get(), "/run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const Hdf5Handle steps =
        hdf5_group_handle(H5Gcreate2(file_.get(), "/steps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const Hdf5Handle snapshots = hdf5_group_handle(
        H5Gcreate2(file_.get(), "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!run || !steps || !snapshots) fail(path_, "groups /run, /steps, /snapshots");
    string_attribute(path_, run.get(), "scene", description.scene);
    string_attribute(path_, run.get(), "command", description.command);
    scalar_attribute(path_, run.get(), "time_step", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                     description.time_step);
    scalar_attribute(path_, run.get(), "theta", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                     description.theta);
    scalar_attribute(path_, run.get(), "bodies", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                     static_cast<long long>(state.bodies()));
    scalar_attribute(path_, run.get(), "contactors", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                     static_cast<long long>(state.contactors.size()));
    for (const RealColumn& column : kRealColumns)
      create_series(path_, steps.get(), column.name, H5T_IEEE_F64LE, kRowBlock);
    for (const IntegerColumn& column : kIntegerColumns)
      create_series(path_, steps.get(), column.name, H5T_STD_I64LE, kRowBlock);
    const Hdf5Handle reason = fixed_string_type(kReasonBytes);
    if (!reason) fail(path_, "the reason string type");
    create_series(path_, steps.get(), "reason", reason.get(), kRowBlock);
  } catch (...) {
    file_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    throw;
  }
  pending_.reserve(kRowBlock);
}

RunOutput::~RunOutput() {
  if (finished_) return;
  file_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void RunOutput::append(const StepRecord& record) {
  pending_.push_back(record);
  if (pending_.size() == kRowBlock) flush_rows();
}

void RunOutput::flush_rows() {
  if (pending_.empty()) return;
  const Hdf5Handle steps = hdf5_group_handle(H5Gopen2(file_.get(), "/steps", H5P_DEFAULT));
  if (!steps) fail(path_, "group /steps");
  const std::size_t count = pending_.size();
  std::vector<double> reals(count);
  for (const RealColumn& column : kRealColumns) {
    std::transform(pending_.begin(), pending_.end(), reals.begin(), column.value);
    append_series(path_, steps.get(), column.name, H5T_NATIVE_DOUBLE, rows_written_, count,
                  reals.data());
  }
  std::vector<long long> integers(count);
  for (const IntegerColumn& column : kIntegerColumns) {
    std::transform(pending_.begin(), pending_.end(), integers.begin(), column.value);
    append_series(path_, steps.get(), column.name, H5T_NATIVE_LLONG, rows_written_, count,
                  integers.data());
  }
  std::vector<char> reasons(count * kReasonBytes, '\0');
  for (std::size_t k = 0; k < count; ++k)
    std::strncpy(&reasons[k * kReasonBytes], pending_[k].reason.c_str(), kReasonBytes - 1);
  const Hdf5Handle reason = fixed_string_type(kReasonBytes);
  if (!reason) fail(path_, "the reason string type");
  append_series(path_, steps.get(), "reason", reason.get(), rows_written_, count, reasons.data());
  rows_written_ += count;
  pending_.clear();
}

void RunOutput::snapshot(const BodyState& state, int step, double time) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshots/%06d", step);
  if (H5Lexists(file_.get(), name, H5P_DEFAULT) > 0) return;  // the last step on a period
  const Hdf5Handle group =
      hdf5_group_handle(H5Gcreate2(file_.get(), name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!group) fail(path_, std::string("group ") + name);
  scalar_attribute(path_, group.get(), "step", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                   static_cast<long long>(step));
  scalar_attribute(path_, group.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, time);
  const std::size_t bodies = state.bodies(), contactors = state.contactors.size();
  std::vector<double> positions(2 * bodies), velocities(3 * bodies);
  for (std::size_t k = 0; k < bodies; ++k) {
    positions[2 * k] = state.positions[k].x();
    positions[2 * k + 1] = state.positions[k].y();
    for (int dof = 0; dof < 3; ++dof) velocities[3 * k + dof] = state.velocities[k][dof];
  }
  std::vector<double> centres(2 * contactors), radii(contactors);
  std::vector<long long> owners(contactors), phases(contactors);
  for (std::size_t c = 0; c < contactors; ++c) {
    const Eigen::Vector2d centre = state.contactor_centre(static_cast<int>(c));
    centres[2 * c] = centre.x();
    centres[2 * c + 1] = centre.y();
    radii[c] = state.contactors[c].radius;
    owners[c] = state.contactors[c].body;
    phases[c] = state.contactors[c].phase;
  }
  const hid_t g = group.get();
  write_array(path_, g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, bodies, 2,
              positions.data());
  write_array(path_, g, "angles", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, bodies, 0,
              state.angles.data());
  write_array(path_, g, "velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, bodies, 3,
              velocities.data());
  write_array(path_, g, "contactor_centres", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, contactors, 2,
              centres.data());
  write_array(path_, g, "contactor_radii", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, contactors, 0,
              radii.data());
  write_array(path_, g, "contactor_bodies", H5T_STD_I64LE, H5T_NATIVE_LLONG, contactors, 0,
              owners.data());
  write_array(path_, g, "contactor_phases", H5T_STD_I64LE, H5T_NATIVE_LLONG, contactors, 0,
              phases.data());
}

void RunOutput::scene_series(const std::string& name, const std::vector<double>& values) {
  if (H5Lexists(file_.get(), "/scene", H5P_DEFAULT) <= 0) {
    const Hdf5Handle created =
        hdf5_group_handle(H5Gcreate2(file_.get(), "/scene", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!created) fail(path_, "group /scene");
  }
  const Hdf5Handle group = hdf5_group_handle(H5Gopen2(file_.get(), "/scene", H5P_DEFAULT));
  if (!group) fail(path_, "group /scene");
  write_array(path_, group.get(), name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), 0,
              values.data());
}

void RunOutput::finish() {
  flush_rows();
  if (file_.close() < 0) fail(path_, "closing the temporary file failed");
  finished_ = true;  // from here the temporary is gone either way
  rename_into_place(temporary_, path_, "run output");
}

}  // namespace delassus
