#include "problems/output/run_output.hpp"

#include "problems/output/xdmf_sidecar.hpp"

#include "problems/files/atomic_write.hpp"
#include "problems/files/hdf5_reading.hpp"
#include "problems/files/hdf5_writing.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>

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

void string_attribute(const std::string& path, hid_t object, const char* name,
                      const std::string& text) {
  if (!write_hdf5_string_attribute(object, name, text))
    fail(path, std::string("attribute ") + name);
}

template <typename Value>
void scalar_attribute(const std::string& path, hid_t object, const char* name, hid_t file_type,
                      hid_t memory_type, Value value) {
  if (!write_hdf5_scalar_attribute(object, name, file_type, memory_type, &value))
    fail(path, std::string("attribute ") + name);
}

// An empty 1D dataset of unlimited length, chunked by `chunk` rows.
void create_series(const std::string& path, hid_t group, const char* name, hid_t type,
                   std::size_t chunk) {
  const hsize_t initial = 0, unlimited = H5S_UNLIMITED, rows = chunk;
  const Hdf5Handle space = hdf5_dataspace_handle(H5Screate_simple(1, &initial, &unlimited));
  const Hdf5Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space || !properties || H5Pset_chunk(properties.get(), 1, &rows) < 0)
    fail(path, std::string("dataset ") + name);
  const Hdf5Handle dataset = hdf5_dataset_handle(
      H5Dcreate2(group, name, type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT));
  if (!dataset) fail(path, std::string("dataset ") + name);
}

// Appends `count` rows at `offset` to the 1D dataset `name` of `group`.
void append_series(const std::string& path, hid_t group, const char* name, hid_t memory_type,
                   std::size_t offset, std::size_t count, const void* values) {
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name, H5P_DEFAULT));
  const hsize_t extent = offset + count, start = offset, rows = count;
  if (!dataset || H5Dset_extent(dataset.get(), &extent) < 0)
    fail(path, std::string("extending ") + name);
  const Hdf5Handle file_space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
  const Hdf5Handle memory_space = hdf5_dataspace_handle(H5Screate_simple(1, &rows, nullptr));
  if (!file_space || !memory_space ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &rows, nullptr) < 0 ||
      H5Dwrite(dataset.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT,
               values) < 0)
    fail(path, std::string("writing ") + name);
}

// A dataset rows × columns (columns = 0: 1D) of doubles or ints.
void write_array(const std::string& path, hid_t group, const char* name, hid_t file_type,
                 hid_t memory_type, std::size_t rows, std::size_t columns, const void* values) {
  if (!write_hdf5_array(group, name, file_type, memory_type, rows, columns, values))
    fail(path, std::string("dataset ") + name);
}

// The length of the 1D dataset `name` of `group`, or nothing when it is not there or not 1D.
std::optional<std::size_t> series_length(hid_t group, const char* name) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return std::nullopt;
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name, H5P_DEFAULT));
  const Hdf5Handle space =
      dataset ? hdf5_dataspace_handle(H5Dget_space(dataset.get())) : Hdf5Handle{};
  if (!space || H5Sget_simple_extent_ndims(space.get()) != 1) return std::nullopt;
  hsize_t length = 0;
  H5Sget_simple_extent_dims(space.get(), &length, nullptr);
  return static_cast<std::size_t>(length);
}

// Whether `name` in `group` is a 1D dataset of unlimited length (an appended series).
bool is_appended_series(hid_t group, const char* name) {
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name, H5P_DEFAULT));
  const Hdf5Handle space =
      dataset ? hdf5_dataspace_handle(H5Dget_space(dataset.get())) : Hdf5Handle{};
  if (!space || H5Sget_simple_extent_ndims(space.get()) != 1) return false;
  hsize_t length = 0, maximum = 0;
  H5Sget_simple_extent_dims(space.get(), &length, &maximum);
  return maximum == H5S_UNLIMITED;
}

// The groups of a run file, in the order they are copied.
constexpr const char* kGroups[] = {"run", "steps", "snapshots", "scene"};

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
    if (!description.phase_names.empty())
      string_attribute(path_, run.get(), "phase_names", description.phase_names);
    string_attribute(path_, run.get(), "time_unit", description.time_unit);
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
    const Hdf5Handle reason = hdf5_string_type(kReasonBytes);
    if (!reason) fail(path_, "the reason string type");
    create_series(path_, steps.get(), "reason", reason.get(), kRowBlock);
  } catch (...) {
    remove_temporary_on_failure();
    throw;
  }
  pending_.reserve(kRowBlock);
}

RunOutput::RunOutput(std::string path, hid_t saved, const std::string& checkpoint)
    : path_(std::move(path)), temporary_(temporary_path(path_)) {
  file_ = hdf5_file_handle(H5Fcreate(temporary_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file_)
    throw Error("option -output: cannot create '" + path_ + "' (temporary '" + temporary_ +
                "'): check that its folder exists and is writable");
  const auto refuse = [&](const std::string& what) {
    throw Error("checkpoint '" + checkpoint + "': its copy of the run output " + what);
  };
  try {
    for (const char* group : kGroups) {
      if (H5Lexists(saved, group, H5P_DEFAULT) <= 0) {
        if (std::strcmp(group, "scene") == 0) continue;  // a scene without measures
        refuse(std::string("has no group ") + group);
      }
      if (H5Ocopy(saved, group, file_.get(), group, H5P_DEFAULT, H5P_DEFAULT) < 0)
        fail(path_,
             std::string("copying group /") + group + " from checkpoint '" + checkpoint + "'");
    }
    const Hdf5Handle steps = hdf5_group_handle(H5Gopen2(file_.get(), "/steps", H5P_DEFAULT));
    const auto length = series_length(steps.get(), "step");
    if (!length) refuse("has no 1D /steps/step");
    rows_written_ = *length;
    std::vector<const char*> columns = {"reason"};
    for (const RealColumn& column : kRealColumns) columns.push_back(column.name);
    for (const IntegerColumn& column : kIntegerColumns) columns.push_back(column.name);
    for (const char* column : columns)
      if (series_length(steps.get(), column) != length)
        refuse(std::string("has /steps/") + column + " missing or not of " +
               std::to_string(*length) + " rows like /steps/step");
    if (H5Lexists(file_.get(), "/scene", H5P_DEFAULT) > 0) {
      const Hdf5Handle scene = hdf5_group_handle(H5Gopen2(file_.get(), "/scene", H5P_DEFAULT));
      H5G_info_t info;
      if (!scene || H5Gget_info(scene.get(), &info) < 0) refuse("has an unreadable /scene");
      std::optional<std::size_t> measured;
      for (hsize_t k = 0; k < info.nlinks; ++k) {
        char name[256] = "";
        if (H5Lget_name_by_idx(scene.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name,
                               H5P_DEFAULT) < 0 ||
            !is_appended_series(scene.get(), name))
          continue;
        const auto rows = series_length(scene.get(), name);
        if (measured && rows != measured)
          refuse(std::string("has /scene/") + name + " of another length than the others");
        measured = rows;
      }
      measure_rows_written_ = measured.value_or(0);
    }
  } catch (...) {
    remove_temporary_on_failure();
    throw;
  }
  pending_.reserve(kRowBlock);
}

void RunOutput::remove_temporary_on_failure() {
  file_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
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
  const Hdf5Handle reason = hdf5_string_type(kReasonBytes);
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
  std::vector<double> positions(2 * bodies), velocities(kDiscDofs * bodies);
  for (std::size_t k = 0; k < bodies; ++k) {
    positions[2 * k] = state.positions[k].x();
    positions[2 * k + 1] = state.positions[k].y();
    for (int dof = 0; dof < kDiscDofs; ++dof)
      velocities[kDiscDofs * k + dof] = state.velocities[k][dof];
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
  write_array(path_, g, "velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, bodies, kDiscDofs,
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

void RunOutput::note_solver_change(int step, const std::string& changes) {
  constexpr const char* kName = "solver_changes";
  // One line a restart, each a few hundred bytes: a size beyond this is a corrupt checkpoint.
  constexpr std::size_t kLongestSolverChanges = std::size_t{1} << 20;
  const Hdf5Handle run = hdf5_group_handle(H5Gopen2(file_.get(), "/run", H5P_DEFAULT));
  if (!run) fail(path_, "group /run");
  std::string lines;
  if (H5Aexists(run.get(), kName) > 0) {  // an earlier restart's, copied from the checkpoint
    const Hdf5Handle attribute(H5Aopen(run.get(), kName, H5P_DEFAULT), H5Aclose);
    const Hdf5StringRead outcome =
        attribute ? read_hdf5_string_attribute(attribute.get(), kLongestSolverChanges, lines)
                  : Hdf5StringRead::unreadable;
    if (outcome != Hdf5StringRead::read)
      fail(path_,
           std::string("attribute /run ") + kName + " (from the checkpoint) " + describe(outcome));
    lines += "\n";
    if (H5Adelete(run.get(), kName) < 0) fail(path_, std::string("attribute /run ") + kName);
  }
  lines += "from step " + std::to_string(step) + ": " + changes;
  string_attribute(path_, run.get(), kName, lines);
}

void RunOutput::snapshot_field(int step, const std::string& name, std::span<const double> values) {
  char group_name[32];
  std::snprintf(group_name, sizeof group_name, "/snapshots/%06d", step);
  if (H5Lexists(file_.get(), group_name, H5P_DEFAULT) <= 0) return;
  const Hdf5Handle group = hdf5_group_handle(H5Gopen2(file_.get(), group_name, H5P_DEFAULT));
  if (!group) fail(path_, std::string("group ") + group_name);
  if (H5Lexists(group.get(), name.c_str(), H5P_DEFAULT) > 0) return;
  write_array(path_, group.get(), name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), 0,
              values.data());
}

void RunOutput::append_measures(std::span<const SceneMeasure> measures) {
  if (measure_names_.empty()) {
    for (const SceneMeasure& measure : measures) measure_names_.emplace_back(measure.name);
    pending_measures_.assign(measure_names_.size(), {});
  }
  if (measures.size() != measure_names_.size())
    fail(path_, "a step gave " + std::to_string(measures.size()) + " scene measures, not " +
                    std::to_string(measure_names_.size()) + " like the first");
  for (std::size_t k = 0; k < measures.size(); ++k) {
    if (measure_names_[k] != measures[k].name)
      fail(path_, std::string("scene measure ") + measures[k].name + " in the place of " +
                      measure_names_[k]);
    pending_measures_[k].push_back(measures[k].value);
  }
  if (pending_measures_.front().size() == kRowBlock) flush_measures();
}

void RunOutput::flush_measures() {
  if (pending_measures_.empty() || pending_measures_.front().empty()) return;
  const Hdf5Handle group = scene_group();
  for (std::size_t k = 0; k < measure_names_.size(); ++k) {
    const char* name = measure_names_[k].c_str();
    if (H5Lexists(group.get(), name, H5P_DEFAULT) <= 0) {
      if (measure_rows_written_ > 0) fail(path_, std::string("/scene/") + name + " is missing");
      create_series(path_, group.get(), name, H5T_IEEE_F64LE, kRowBlock);
    }
    append_series(path_, group.get(), name, H5T_NATIVE_DOUBLE, measure_rows_written_,
                  pending_measures_[k].size(), pending_measures_[k].data());
  }
  measure_rows_written_ += pending_measures_.front().size();
  for (std::vector<double>& values : pending_measures_) values.clear();
}

Hdf5Handle RunOutput::scene_group() {
  if (H5Lexists(file_.get(), "/scene", H5P_DEFAULT) <= 0) {
    const Hdf5Handle created =
        hdf5_group_handle(H5Gcreate2(file_.get(), "/scene", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!created) fail(path_, "group /scene");
  }
  Hdf5Handle group = hdf5_group_handle(H5Gopen2(file_.get(), "/scene", H5P_DEFAULT));
  if (!group) fail(path_, "group /scene");
  return group;
}

void RunOutput::save_into(hid_t group) {
  flush_rows();
  flush_measures();
  for (const char* name : kGroups) {
    if (H5Lexists(file_.get(), name, H5P_DEFAULT) <= 0) continue;
    if (H5Ocopy(file_.get(), name, group, name, H5P_DEFAULT, H5P_DEFAULT) < 0)
      fail(path_, std::string("copying /") + name + " into a checkpoint");
  }
}

void RunOutput::scene_series(const std::string& name, const std::vector<double>& values) {
  const Hdf5Handle group = scene_group();
  if (H5Lexists(group.get(), name.c_str(), H5P_DEFAULT) > 0 &&
      H5Ldelete(group.get(), name.c_str(), H5P_DEFAULT) < 0)
    fail(path_, "replacing /scene/" + name);
  write_array(path_, group.get(), name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), 0,
              values.data());
}

void RunOutput::finish() {
  flush_rows();
  flush_measures();
  const std::string sidecar = xdmf_sidecar_path(path_);
  const std::string xdmf = xdmf_of_run(file_.get(), std::filesystem::path(path_).filename());
  if (file_.close() < 0) fail(path_, "closing the temporary file failed");
  finished_ = true;  // from here the temporary is gone either way
  rename_into_place(temporary_, path_, "run output");
  write_text_atomically(sidecar, xdmf);
}

}  // namespace delassus
