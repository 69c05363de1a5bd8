#include "problems/files/hdf5_probe.hpp"

#include "solvers/error.hpp"

#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>
#include <vector>

// Defined by the source that an installed package's DelassusConfig.cmake compiles into each
// program linking Delassus::files (CMakeLists.txt, the installation); null elsewhere.
extern "C" __attribute__((weak)) const char delassus_installed_hdf5_probe[];

namespace delassus {

namespace {

constexpr int kFinished = 0;

struct ProbeLimits {
  hsize_t bytes;  // largest dataset or attribute read
};

// Reads `count` elements of `type` (the file's) as their native type, then frees any
// variable-length data the read allocated.
template <class ReadFunction>
void read_elements(hid_t file_type, hid_t space, hssize_t count, const ProbeLimits& limits,
                   ReadFunction read) {
  const hid_t memory_type = H5Tget_native_type(file_type, H5T_DIR_DEFAULT);
  if (memory_type < 0) return;
  const std::size_t size = H5Tget_size(memory_type);
  if (count > 0 && size > 0 && static_cast<hsize_t>(count) * size <= limits.bytes) {
    std::vector<unsigned char> buffer(static_cast<std::size_t>(count) * size);
    // Variable-length data (H5Tdetect_class does not count a variable-length string as
    // H5T_VLEN) is allocated by a successful read only, and freed once.
    const bool variable_length =
        H5Tdetect_class(memory_type, H5T_VLEN) > 0 || H5Tis_variable_str(memory_type) > 0;
    if (read(memory_type, buffer.data()) >= 0 && variable_length)
      H5Dvlen_reclaim(memory_type, space, H5P_DEFAULT, buffer.data());
  }
  H5Tclose(memory_type);
}

herr_t read_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  const auto& limits = *static_cast<const ProbeLimits*>(data);
  const hid_t attribute = H5Aopen(object, name, H5P_DEFAULT);
  if (attribute < 0) return 0;
  const hid_t type = H5Aget_type(attribute);
  const hid_t space = H5Aget_space(attribute);
  if (type >= 0 && space >= 0)
    read_elements(
        type, space, H5Sget_simple_extent_npoints(space), limits,
        [&](hid_t memory_type, void* buffer) { return H5Aread(attribute, memory_type, buffer); });
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Aclose(attribute);
  return 0;
}

herr_t look_up_link(hid_t group, const char* name, const H5L_info_t*, void*) {
  H5Lexists(group, name, H5P_DEFAULT);
  return 0;
}

herr_t visit_object(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  const auto& limits = *static_cast<const ProbeLimits*>(data);
  const hid_t object = H5Oopen(file, name, H5P_DEFAULT);
  if (object < 0) return 0;
  if (info->type == H5O_TYPE_GROUP)
    H5Literate(object, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, look_up_link, nullptr);
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, read_attribute, data);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t type = H5Dget_type(object);
    const hid_t space = H5Dget_space(object);
    if (type >= 0 && space >= 0)
      read_elements(type, space, H5Sget_simple_extent_npoints(space), limits,
                    [&](hid_t memory_type, void* buffer) {
                      return H5Dread(object, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
                    });
    if (space >= 0) H5Sclose(space);
    if (type >= 0) H5Tclose(type);
  }
  H5Oclose(object);
  return 0;
}

std::string signal_name(int signal_number) {
  const char* text = strsignal(signal_number);
  return "signal " + std::to_string(signal_number) + (text ? std::string(" (") + text + ")" : "");
}

// Waits for the probing process `child` until the deadline; a hang is killed and refused.
void judge_probe(pid_t child, const std::string& path, const std::string& what,
                 std::uintmax_t bytes) {
  // Reading a sound file takes milliseconds per megabyte; a malformed one may loop. The limit
  // is generous: a base plus a second per megabyte.
  constexpr std::uintmax_t kBaseSeconds = 20;
  constexpr std::uintmax_t kBytesPerExtraSecond = 1 << 20;
  const auto limit = std::chrono::seconds(kBaseSeconds + bytes / kBytesPerExtraSecond);
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  // Polled from 20 µs up to 2 ms, doubling: a sound small file is read in milliseconds.
  constexpr auto first_pause = std::chrono::microseconds(20);
  constexpr auto longest_pause = std::chrono::microseconds(2000);
  for (auto pause = first_pause;; pause = std::min(2 * pause, longest_pause)) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0) return;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      throw Error(what + " '" + path + "' is malformed: libhdf5 did not finish reading it in " +
                  std::to_string(limit.count()) + " s; refused");
    }
    std::this_thread::sleep_for(pause);
  }
  if (WIFSIGNALED(status))
    throw Error(what + " '" + path + "' is malformed: libhdf5 crashed reading it (" +
                signal_name(WTERMSIG(status)) + "); refused");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != kFinished)
    throw Error(what + " '" + path + "' is malformed: libhdf5 failed reading it (exit status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "); refused");
}

// The probe program to spawn, or "" for none. DELASSUS_HDF5_PROBE when set (a test names its
// own). Else the first that is there of: the installed package's, for a program built against
// it (its config compiles in delassus_installed_hdf5_probe, since a static library cannot know
// the prefix it is installed to); the one installed beside this program (P/bin/delassus finds
// P/libexec/delassus/delassus_hdf5_probe); the build tree's, for the build tree's programs.
std::string probe_program() {
  if (const char* named = std::getenv("DELASSUS_HDF5_PROBE"))
    return access(named, X_OK) == 0 ? named : "";
  std::vector<std::string> candidates;
  if (delassus_installed_hdf5_probe != nullptr)
    candidates.emplace_back(delassus_installed_hdf5_probe);
#ifdef DELASSUS_PROBE_FROM_PROGRAM_DIR
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) candidates.push_back(self.parent_path() / DELASSUS_PROBE_FROM_PROGRAM_DIR);
#endif
#ifdef DELASSUS_HDF5_PROBE_PROGRAM
  candidates.emplace_back(DELASSUS_HDF5_PROBE_PROGRAM);
#endif
  for (const std::string& candidate : candidates)
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  return "";
}

}  // namespace

void probe_hdf5_file(const std::string& path, std::span<const std::string> names) {
  // Default signal dispositions: a crash is then a signal the parent sees (in a forked child,
  // PETSc's handler would call MPI_Abort and take the parent down with it).
  for (const int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
    std::signal(signal_number, SIG_DFL);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code error;
  const hsize_t file_bytes = std::filesystem::file_size(path, error);
  // Bounded memory: a 9 kB fuzzer input made libhdf5 allocate and clear 4 GB (2.7 s). Beyond
  // the bound malloc fails, and libhdf5 either says so or crashes: either way it is the file.
  const rlim_t address_space = (rlim_t{1} << 30) + 32 * static_cast<rlim_t>(file_bytes);
  const rlimit bound{address_space, address_space};
  setrlimit(RLIMIT_AS, &bound);
  // A dataset declaring more than the file can hold is for the caller to refuse by name.
  ProbeLimits limits{std::max<hsize_t>(hsize_t{1} << 20, 8 * file_bytes)};
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file >= 0) {
    void* data = &limits;
    if (names.empty())
      H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit_object, data, H5O_INFO_BASIC);
    // The caller's names only: what it will do, at about its cost (a full visit of a
    // malformed file can cost far more than the caller, which stops at its first error).
    // Every lookup as the caller makes it; each object read once (the names share their
    // groups: /fclib_local is a prefix of 13 of them).
    std::set<std::string> visited;
    for (const std::string& name : names)
      for (std::size_t slash = name.find('/', 1);; slash = name.find('/', slash + 1)) {
        const std::string prefix = name.substr(0, slash);
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) break;
        if (visited.insert(prefix).second) {
          H5O_info_t info;
          if (H5Oget_info_by_name2(file, prefix.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
            break;
          visit_object(file, prefix.c_str(), &info, data);
        }
        if (slash == std::string::npos) break;
      }
    // No H5Fclose: on some malformed files closing loops; the process ends with _exit.
  }
}

void probe_hdf5_file_in_child(const std::string& path, const std::string& what,
                              std::span<const std::string> names) {
  std::error_code error;
  const auto bytes = std::filesystem::file_size(path, error);
  if (error) return;  // the caller's own checks say what is wrong with it
  // The probe program when it is there: spawned, it shares no pages with this process. A fork
  // would make every page this process writes afterwards a copy-on-write fault, which in the
  // fuzzers (hundreds of MB of shadow and coverage maps) cost 0.1-0.4 s per input.
  const std::string program = probe_program();
  if (!program.empty()) {
    std::vector<std::string> arguments = {program, path};
    arguments.insert(arguments.end(), names.begin(), names.end());
    std::vector<char*> argv;
    for (std::string& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    pid_t child = 0;
    if (posix_spawn(&child, program.c_str(), nullptr, nullptr, argv.data(), environ) == 0) {
      judge_probe(child, path, what, bytes);
      return;
    }
  }
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) return;  // no process to spare: read it as before
  if (child == 0) {
    probe_hdf5_file(path, names);
    _exit(kFinished);
  }
  judge_probe(child, path, what, bytes);
}

}  // namespace delassus
