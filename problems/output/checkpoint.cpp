#include "problems/output/checkpoint.hpp"

#include "problems/files/atomic_write.hpp"
#include "problems/files/hdf5_probe.hpp"
#include "problems/files/hdf5_reading.hpp"
#include "problems/files/hdf5_writing.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

namespace delassus {

namespace {

constexpr const char* kFormat = "delassus-checkpoint-2";
// The format before the contacts' internal variables were stored generically (it had a bond's
// five datasets instead); its checkpoints are refused, naming both formats.
constexpr const char* kPreviousFormat = "delassus-checkpoint-1";

// Bounds of what a checkpoint may claim, far above any scene: steps, and |key entries| and ages.
constexpr long long kMaxSteps = 1000000000;
constexpr long long kKeyBound = 1LL << 30;

// ---- writing -------------------------------------------------------------------------------

class Writer {
 public:
  Writer(std::string path, hid_t file) : path_(std::move(path)), file_(file) {}

  Hdf5Handle group(const char* name) const {
    Hdf5Handle group =
        hdf5_group_handle(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!group) fail(std::string("group ") + name);
    return group;
  }

  void string_attribute(hid_t object, const char* name, const std::string& text) const {
    if (!write_hdf5_string_attribute(object, name, text)) fail(std::string("attribute ") + name);
  }

  template <typename Value>
  void scalar_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                        Value value) const {
    if (!write_hdf5_scalar_attribute(object, name, file_type, memory_type, &value))
      fail(std::string("attribute ") + name);
  }

  // rows × columns (columns 0: 1D).
  void reals(hid_t group, const char* name, std::size_t rows, std::size_t columns,
             const std::vector<double>& values) const {
    array(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rows, columns, values.data());
  }
  void integers(hid_t group, const char* name, std::size_t rows, std::size_t columns,
                const std::vector<long long>& values) const {
    array(group, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, rows, columns, values.data());
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("cannot write checkpoint '" + path_ + "': " + what);
  }

 private:
  void array(hid_t group, const char* name, hid_t file_type, hid_t memory_type, std::size_t rows,
             std::size_t columns, const void* values) const {
    if (!write_hdf5_array(group, name, file_type, memory_type, rows, columns, values))
      fail(std::string("dataset ") + name);
  }

  std::string path_;
  hid_t file_;
};

template <typename Vector, typename Value = double>
std::vector<Value> flattened(const std::vector<Vector>& vectors, int size) {
  std::vector<Value> values;
  values.reserve(vectors.size() * size);
  for (const Vector& vector : vectors)
    for (int k = 0; k < size; ++k) values.push_back(static_cast<Value>(vector[k]));
  return values;
}

void write_header(const Writer& write, const std::string& scene, const std::string& command,
                  const StepperSnapshot& snapshot, std::size_t walls) {
  const Hdf5Handle top = write.group("/checkpoint");
  const hid_t g = top.get();
  write.string_attribute(g, "format", kFormat);
  write.string_attribute(g, "scene", scene);
  write.string_attribute(g, "command", command);
  write.scalar_attribute(g, "steps", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                         static_cast<long long>(snapshot.steps));
  write.scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, snapshot.time);
  write.scalar_attribute(g, "next_contact_id", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                         static_cast<long long>(snapshot.next_contact_id));
  write.scalar_attribute(g, "walls", H5T_STD_I64LE, H5T_NATIVE_LLONG,
                         static_cast<long long>(walls));
}

void write_bodies(const Writer& write, const StepperSnapshot& snapshot, const BodyState& state) {
  const std::size_t bodies = snapshot.positions.size();
  const Hdf5Handle group = write.group("/checkpoint/bodies");
  const hid_t g = group.get();
  write.reals(g, "positions", bodies, 2, flattened(snapshot.positions, 2));
  write.reals(g, "angles", bodies, 0, snapshot.angles);
  write.reals(g, "velocities", bodies, kDiscDofs, flattened(snapshot.velocities, kDiscDofs));
  write.reals(g, "imposed", bodies, kDiscDofs, flattened(snapshot.imposed, kDiscDofs));
  std::vector<long long> kinds;
  for (const DofKinds& dofs : snapshot.kinds)
    for (const DofKind kind : dofs) kinds.push_back(static_cast<long long>(kind));
  write.integers(g, "kinds", bodies, kDiscDofs, kinds);
  write.reals(g, "gravity", 2, 0, {snapshot.gravity.x(), snapshot.gravity.y()});
  std::vector<double> masses, inertias;
  for (const RigidBody& body : state.rigid_bodies) {
    masses.push_back(body.mass);
    inertias.push_back(body.moment_of_inertia);
  }
  write.reals(g, "masses", bodies, 0, masses);
  write.reals(g, "inertias", bodies, 0, inertias);
}

void write_contactors(const Writer& write, const BodyState& state) {
  const Hdf5Handle group = write.group("/checkpoint/contactors");
  std::vector<double> radii;
  std::vector<long long> owners;
  for (const Contactor& contactor : state.contactors) {
    radii.push_back(contactor.radius);
    owners.push_back(contactor.body);
  }
  write.reals(group.get(), "radii", state.contactors.size(), 0, radii);
  write.integers(group.get(), "bodies", state.contactors.size(), 0, owners);
}

void write_contacts(const Writer& write, const std::vector<PersistentContact>& contacts) {
  const Hdf5Handle group = write.group("/checkpoint/contacts");
  const hid_t g = group.get();
  std::vector<long long> wall, a, b, image, id, age;
  std::vector<double> impulses, internal;
  for (const PersistentContact& contact : contacts) {
    wall.push_back(contact.key.against_wall);
    a.push_back(contact.key.a);
    b.push_back(contact.key.b);
    image.push_back(contact.key.image);
    id.push_back(static_cast<long long>(contact.id));
    age.push_back(contact.age);
    impulses.push_back(contact.impulse.x());
    impulses.push_back(contact.impulse.y());
    internal.insert(internal.end(), contact.internal.begin(), contact.internal.end());
  }
  const std::size_t count = contacts.size();
  write.integers(g, "against_wall", count, 0, wall);
  write.integers(g, "a", count, 0, a);
  write.integers(g, "b", count, 0, b);
  write.integers(g, "image", count, 0, image);
  write.integers(g, "id", count, 0, id);
  write.integers(g, "age", count, 0, age);
  write.reals(g, "impulses", count, 2, impulses);
  write.reals(g, "internal", count, kMaxInternalVariables, internal);
}

void write_file(const std::string& path, const std::string& temporary, const std::string& scene,
                const std::string& command, const MoreauJeanStepper& stepper, RunOutput* output) {
  Hdf5ErrorSilence silence;
  Hdf5Handle file =
      hdf5_file_handle(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const Writer write(path, file.get());
  if (!file) write.fail("cannot create the temporary '" + temporary + "'");
  const StepperSnapshot snapshot = stepper.snapshot();
  write_header(write, scene, command, snapshot, stepper.walls().size());
  write_bodies(write, snapshot, stepper.state());
  write_contactors(write, stepper.state());
  write_contacts(write, snapshot.contacts);
  if (output) {
    const Hdf5Handle group = write.group("/output");
    output->save_into(group.get());
  }
  // Closing flushes: only a close that succeeded makes a checkpoint worth renaming into place.
  if (file.close() < 0) write.fail("closing the temporary '" + temporary + "' failed");
}

// ---- reading -------------------------------------------------------------------------------

}  // namespace

class CheckpointReader {
 public:
  [[noreturn]] static void refuse(const std::string& path, const std::string& what) {
    throw Error("checkpoint '" + path + "' cannot be used: " + what);
  }

  CheckpointReader(const std::string& path, hid_t file) : path_(path), file_(file) {
    hsize_t size = 0;
    if (H5Fget_filesize(file, &size) < 0) fail("its size is unknown");
    file_size_ = size;
  }

  [[noreturn]] void fail(const std::string& what) const { refuse(path_, what); }

  Hdf5Handle group(const char* name) const {
    if (H5Lexists(file_, name, H5P_DEFAULT) <= 0) fail(std::string("it has no group ") + name);
    Hdf5Handle group = hdf5_group_handle(H5Gopen2(file_, name, H5P_DEFAULT));
    if (!group) fail(std::string(name) + " is not a group");
    return group;
  }

  std::string string_attribute(hid_t object, const char* name) const {
    const Hdf5Handle attribute = open_attribute(object, name);
    std::string text;
    const Hdf5StringRead outcome = read_hdf5_string_attribute(attribute.get(), file_size_, text);
    if (outcome != Hdf5StringRead::read)
      fail(std::string("attribute ") + name + " " + describe(outcome));
    return text;
  }

  template <typename Value>
  Value scalar_attribute(hid_t object, const char* name, hid_t memory_type) const {
    const Hdf5Handle attribute = open_attribute(object, name);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Aget_space(attribute.get()));
    Value value{};
    if (!space || H5Sget_simple_extent_npoints(space.get()) != 1 ||
        H5Aread(attribute.get(), memory_type, &value) < 0)
      fail(std::string("attribute ") + name + " is not one number");
    return value;
  }

  // The dataset `name` of `group` (named `where` in messages), of exactly rows × columns
  // (columns 0: 1D), checked against the file's size before anything is allocated.
  std::vector<double> reals(hid_t group, const std::string& where, const char* name,
                            std::size_t rows, std::size_t columns) const {
    std::vector<double> values =
        read<double>(group, where, name, rows, columns, H5T_NATIVE_DOUBLE, H5T_FLOAT);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]))
        fail(where + "/" + name + " has a non-finite value (entry " + std::to_string(k) + ")");
    return values;
  }
  std::vector<long long> integers(hid_t group, const std::string& where, const char* name,
                                  std::size_t rows, std::size_t columns) const {
    return read<long long>(group, where, name, rows, columns, H5T_NATIVE_LLONG, H5T_INTEGER);
  }

  // The length of the 1D dataset `name` (how many contacts the file holds), bounded by the
  // file's size.
  std::size_t length(hid_t group, const std::string& where, const char* name) const {
    const Hdf5Handle dataset = open_dataset(group, where, name);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    hsize_t extent = 0;
    if (!space || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &extent, nullptr) < 0)
      fail(where + "/" + name + " is not 1D");
    if (extent > file_size_) fail(where + "/" + name + " claims more rows than the file holds");
    return static_cast<std::size_t>(extent);
  }

 private:
  Hdf5Handle open_attribute(hid_t object, const char* name) const {
    if (H5Aexists(object, name) <= 0) fail(std::string("it has no attribute ") + name);
    Hdf5Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    if (!attribute) fail(std::string("attribute ") + name + " cannot be opened");
    return attribute;
  }

  Hdf5Handle open_dataset(hid_t group, const std::string& where, const char* name) const {
    if (H5Lexists(group, name, H5P_DEFAULT) <= 0) fail("it has no dataset " + where + "/" + name);
    Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name, H5P_DEFAULT));
    if (!dataset) fail(where + "/" + name + " is not a dataset");
    return dataset;
  }

  template <typename Value>
  std::vector<Value> read(hid_t group, const std::string& where, const char* name, std::size_t rows,
                          std::size_t columns, hid_t memory_type, H5T_class_t type_class) const {
    const std::string full = where + "/" + name;
    const Hdf5Handle dataset = open_dataset(group, where, name);
    const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
    const Hdf5Handle type(H5Dget_type(dataset.get()), H5Tclose);
    if (!type || H5Tget_class(type.get()) != type_class)
      fail(full + (type_class == H5T_FLOAT ? " is not of reals" : " is not of integers"));
    const int dimensions = columns == 0 ? 1 : 2;
    hsize_t extent[2] = {0, 0};
    if (!space || H5Sget_simple_extent_ndims(space.get()) != dimensions ||
        H5Sget_simple_extent_dims(space.get(), extent, nullptr) < 0 || extent[0] != rows ||
        (dimensions == 2 && extent[1] != columns))
      fail(full + " is not " + std::to_string(rows) +
           (dimensions == 2 ? " x " + std::to_string(columns) : std::string()) +
           " as the checkpoint's counts say");
    const std::size_t count = rows * (columns == 0 ? 1 : columns);
    // The counts come from the file itself: never allocate more than it can hold.
    if (count > file_size_ / sizeof(Value) + 1)
      fail(full + " claims more values than the file holds");
    std::vector<Value> values(count);
    if (count > 0 &&
        H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(full + " cannot be read");
    return values;
  }

  std::string path_;
  hid_t file_;
  hsize_t file_size_ = 0;
};

namespace {

// -name value pairs of an options line (PetscOptionsGetAll: "-a 1 -flag -b x"). A token is a
// name when it starts with '-' followed by a letter, so "-0.5" is a value.
std::map<std::string, std::string> parse_options(const std::string& command) {
  std::map<std::string, std::string> options;
  std::istringstream tokens(command);
  std::string token, current;
  while (tokens >> token) {
    const bool name =
        token.size() > 1 && token[0] == '-' && std::isalpha(static_cast<unsigned char>(token[1]));
    if (name) {
      current = token.substr(1);
      for (char& c : current) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      options[current] = "";
    } else if (!current.empty()) {
      options[current] += (options[current].empty() ? "" : " ") + token;
    }
  }
  return options;
}

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// Options that change what a run writes or prints, never what it computes.
bool may_differ_on_restart(const std::string& name) {
  static const char* const kNames[] = {
      "steps",        "restart",       "checkpoint",     "output",
      "help",         "log_view",      "wear_figures",   "no_signal_handler",
      "options_left", "cs_dump_steps", "cs_dump_prefix", "restart_other_solver"};
  for (const char* known : kNames)
    if (name == known) return true;
  return name.rfind("checkpoint_", 0) == 0 || name.rfind("output_", 0) == 0 ||
         name.find("monitor") != std::string::npos || ends_with(name, "_view") ||
         ends_with(name, "_converged_reason");
}

// The contact solver of the run's steps (-cs_type, -cs_tol, -cs_nsn_*, …): it changes how
// each step is solved, not the scene. The wear scene's settling solver (-wear_settle_cs_*) is
// not one of them: the restart settles the sample again and must get the checkpoint's.
bool is_solver_option(const std::string& name) {
  return name.rfind("cs_", 0) == 0;
}

std::vector<PersistentContact> read_contacts(const CheckpointReader& read) {
  const Hdf5Handle contacts_group = read.group("/checkpoint/contacts");
  const hid_t c = contacts_group.get();
  const std::string kw = "/checkpoint/contacts";
  const std::size_t contacts = read.length(c, kw, "id");
  const auto wall = read.integers(c, kw, "against_wall", contacts, 0);
  const auto a = read.integers(c, kw, "a", contacts, 0);
  const auto b = read.integers(c, kw, "b", contacts, 0);
  const auto image = read.integers(c, kw, "image", contacts, 0);
  const auto id = read.integers(c, kw, "id", contacts, 0);
  const auto age = read.integers(c, kw, "age", contacts, 0);
  const auto impulses = read.reals(c, kw, "impulses", contacts, 2);
  const auto internal = read.reals(c, kw, "internal", contacts, kMaxInternalVariables);
  // Keys and ages fit an int with room; the stepper checks them against the scene.
  const auto small = [](long long value) { return value >= -kKeyBound && value < kKeyBound; };
  std::vector<PersistentContact> restored;
  for (std::size_t k = 0; k < contacts; ++k) {
    if (!small(a[k]) || !small(b[k]) || !small(image[k]) || !small(age[k]) || id[k] < 0 ||
        (wall[k] != 0 && wall[k] != 1))
      read.fail(kw + " row " + std::to_string(k) + " has a key, id, age or flag out of range");
    PersistentContact contact;
    contact.key = {wall[k] == 1, static_cast<int>(a[k]), static_cast<int>(b[k]),
                   static_cast<int>(image[k])};
    contact.id = static_cast<std::uint64_t>(id[k]);
    contact.age = static_cast<int>(age[k]);
    contact.impulse = {impulses[2 * k], impulses[2 * k + 1]};
    std::copy_n(internal.begin() + static_cast<std::ptrdiff_t>(kMaxInternalVariables * k),
                kMaxInternalVariables, contact.internal.begin());
    restored.push_back(contact);
  }
  return restored;
}

}  // namespace

void write_checkpoint(const std::string& path, const std::string& scene, const std::string& command,
                      const MoreauJeanStepper& stepper, RunOutput* output) {
  write_atomically(path, "checkpoint", [&](const std::string& temporary) {
    write_file(path, temporary, scene, command, stepper, output);
  });
}

Checkpoint::Checkpoint(std::string path) : path_(std::move(path)) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path_, error))
    CheckpointReader::refuse(path_, "it does not exist or is not a file");
  probe_hdf5_file_in_child(path_, "checkpoint");
  file_ = hdf5_file_handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file_)
    CheckpointReader::refuse(path_, "HDF5 cannot open it (not an HDF5 file, or truncated)");
  const CheckpointReader read(path_, file_.get());
  read_header(read);
  read_bodies(read);
  const Hdf5Handle contactors_group = read.group("/checkpoint/contactors");
  const std::string where = "/checkpoint/contactors";
  const std::size_t contactors = read.length(contactors_group.get(), where, "radii");
  radii_ = read.reals(contactors_group.get(), where, "radii", contactors, 0);
  owners_ = read.integers(contactors_group.get(), where, "bodies", contactors, 0);
  snapshot_.contacts = read_contacts(read);
  has_output_ = H5Lexists(file_.get(), "/output", H5P_DEFAULT) > 0;
  if (has_output_) output_ = read.group("/output");
}

void Checkpoint::read_header(const CheckpointReader& read) {
  const Hdf5Handle top = read.group("/checkpoint");
  if (const std::string format = read.string_attribute(top.get(), "format"); format != kFormat)
    read.fail("its format is '" + format + "', not " + kFormat +
              (format == kPreviousFormat
                   ? std::string(" (") + kPreviousFormat +
                         " checkpoints, written before the contacts' internal variables were "
                         "stored generically, cannot be read: run again from the start)"
                   : std::string()));
  scene_ = read.string_attribute(top.get(), "scene");
  command_ = read.string_attribute(top.get(), "command");
  const auto steps = read.scalar_attribute<long long>(top.get(), "steps", H5T_NATIVE_LLONG);
  const auto next_id =
      read.scalar_attribute<long long>(top.get(), "next_contact_id", H5T_NATIVE_LLONG);
  walls_ = read.scalar_attribute<long long>(top.get(), "walls", H5T_NATIVE_LLONG);
  snapshot_.time = read.scalar_attribute<double>(top.get(), "time", H5T_NATIVE_DOUBLE);
  if (steps < 0 || steps > kMaxSteps || next_id < 0 || walls_ < 0 ||
      !std::isfinite(snapshot_.time) || snapshot_.time < 0.0)
    read.fail("its steps, time, next_contact_id or walls are negative or not finite");
  snapshot_.steps = static_cast<int>(steps);
  snapshot_.next_contact_id = static_cast<std::uint64_t>(next_id);
}

void Checkpoint::read_bodies(const CheckpointReader& read) {
  const Hdf5Handle bodies_group = read.group("/checkpoint/bodies");
  const hid_t b = bodies_group.get();
  const std::string bw = "/checkpoint/bodies";
  const std::size_t bodies = read.length(b, bw, "angles");
  const std::vector<double> positions = read.reals(b, bw, "positions", bodies, 2);
  snapshot_.angles = read.reals(b, bw, "angles", bodies, 0);
  const std::vector<double> velocities = read.reals(b, bw, "velocities", bodies, kDiscDofs);
  const std::vector<double> imposed = read.reals(b, bw, "imposed", bodies, kDiscDofs);
  const std::vector<long long> kinds = read.integers(b, bw, "kinds", bodies, kDiscDofs);
  const std::vector<double> gravity = read.reals(b, bw, "gravity", 2, 0);
  masses_ = read.reals(b, bw, "masses", bodies, 0);
  inertias_ = read.reals(b, bw, "inertias", bodies, 0);
  snapshot_.gravity = {gravity[0], gravity[1]};
  const auto at = [](const std::vector<double>& values, std::size_t k) {
    return DiscVector(values[kDiscDofs * k], values[kDiscDofs * k + 1], values[kDiscDofs * k + 2]);
  };
  for (std::size_t k = 0; k < bodies; ++k) {
    snapshot_.positions.emplace_back(positions[2 * k], positions[2 * k + 1]);
    snapshot_.velocities.push_back(at(velocities, k));
    snapshot_.imposed.push_back(at(imposed, k));
    DofKinds dofs{};
    for (int dof = 0; dof < kDiscDofs; ++dof) {
      const long long kind = kinds[kDiscDofs * k + dof];
      if (kind < 0 || kind > static_cast<long long>(DofKind::imposed_force))
        read.fail(bw + "/kinds has " + std::to_string(kind) + " for body " + std::to_string(k) +
                  "; must be 0 free, 1 blocked, 2 imposed velocity or 3 imposed force");
      dofs[dof] = static_cast<DofKind>(kind);
    }
    snapshot_.kinds.push_back(dofs);
  }
}

std::vector<std::string> Checkpoint::check_options(const std::string& scene,
                                                   const std::string& command, int steps,
                                                   bool other_solver) const {
  if (scene != scene_)
    throw Error("option -restart: checkpoint '" + path_ + "' is of -scene " + scene_ +
                ", not of -scene " + scene);
  if (steps != 0 && steps <= snapshot_.steps)
    throw Error("option -steps: value " + std::to_string(steps) +
                " is not allowed with -restart '" + path_ + "'; must be more than its step " +
                std::to_string(snapshot_.steps) + " (the run is done at that point)");
  const auto saved = parse_options(command_);
  const auto now = parse_options(command);
  const auto describe = [](const std::map<std::string, std::string>& options,
                           const std::string& name) {
    const auto found = options.find(name);
    if (found == options.end()) return std::string("not given");
    return found->second.empty() ? std::string("given") : "'" + found->second + "'";
  };
  std::map<std::string, std::string> names = saved;
  names.insert(now.begin(), now.end());
  std::vector<std::string> solver_changes;
  for (const auto& [name, ignored] : names) {
    if (may_differ_on_restart(name)) continue;
    const std::string before = describe(saved, name), after = describe(now, name);
    if (before == after) continue;
    if (other_solver && is_solver_option(name)) {
      solver_changes.push_back("-" + name + " " + after + " (checkpoint: " + before + ")");
      continue;
    }
    throw Error("option -" + name + ": " + after + " on -restart, " + before + " in checkpoint '" +
                path_ + "'; a restart must keep the options that change results (only -steps, " +
                "-output*, -checkpoint*, -cs_dump_*, monitors and views may differ; the " +
                "solver's -cs_* too with -restart_other_solver)");
  }
  return solver_changes;
}

const StepperSnapshot& Checkpoint::snapshot_for(const MoreauJeanStepper& stepper) const {
  const BodyState& state = stepper.state();
  const auto refuse = [](const std::string& what) {
    throw Error("it does not fit the scene built from the options: " + what);
  };
  if (masses_.size() != static_cast<std::size_t>(state.bodies()))
    refuse("it has " + std::to_string(masses_.size()) + " bodies, the scene " +
           std::to_string(state.bodies()));
  if (radii_.size() != state.contactors.size())
    refuse("it has " + std::to_string(radii_.size()) + " contactors, the scene " +
           std::to_string(state.contactors.size()));
  if (walls_ != static_cast<long long>(stepper.walls().size()))
    refuse("it has " + std::to_string(walls_) + " walls, the scene " +
           std::to_string(stepper.walls().size()));
  // Exact comparisons: the same options rebuild the same scene to the last bit.
  for (std::size_t k = 0; k < masses_.size(); ++k)
    if (masses_[k] != state.rigid_bodies[k].mass ||
        inertias_[k] != state.rigid_bodies[k].moment_of_inertia)
      refuse("body " + std::to_string(k) + " has another mass or inertia");
  for (std::size_t k = 0; k < radii_.size(); ++k)
    if (radii_[k] != state.contactors[k].radius || owners_[k] != state.contactors[k].body)
      refuse("contactor " + std::to_string(k) + " has another radius or body");
  return snapshot_;
}

}  // namespace delassus
