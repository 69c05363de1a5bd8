#pragma once
// A temporary folder for a test's files, unique to the test process: CTest runs test cases in
// parallel processes, and two of them must never write the same file. The folders a process
// made are removed, with everything in them, when it exits normally (pass or fail): every
// ctest run used to leave its dozens of folders and their HDF5 files behind in /tmp.
// TemporaryDirectory is a fresh, empty one for each object, removed when it goes out of scope:
// for tests that count what a failed write left in it.

#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <iterator>
#include <set>
#include <string>
#include <system_error>

namespace delassus::testing {

namespace detail {

class ScratchDirectories {
 public:
  ScratchDirectories() = default;
  ScratchDirectories(const ScratchDirectories&) = delete;
  ScratchDirectories& operator=(const ScratchDirectories&) = delete;
  ~ScratchDirectories() {
    for (const auto& directory : directories_) {
      std::error_code ignored;
      std::filesystem::remove_all(directory, ignored);
    }
  }
  void add(const std::filesystem::path& directory) { directories_.insert(directory); }

 private:
  std::set<std::filesystem::path> directories_;
};

inline ScratchDirectories& scratch_directories() {
  static ScratchDirectories directories;
  return directories;
}

}  // namespace detail

inline std::filesystem::path scratch_directory(const std::string& name) {
  const auto directory = std::filesystem::temp_directory_path() /
                         ("delassus-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  detail::scratch_directories().add(directory);
  return directory;
}

class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    static int counter = 0;
    path_ = scratch_directory("fresh-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::size_t entry_count() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(path_),
                                                  std::filesystem::directory_iterator()));
  }

 private:
  std::filesystem::path path_;
};

}  // namespace delassus::testing
