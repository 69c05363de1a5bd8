#pragma once
// A temporary folder for a test's files, unique to the test process: CTest runs test cases in
// parallel processes, and two of them must never write the same file.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace delassus::testing {

inline std::filesystem::path scratch_directory(const std::string& name) {
  const auto directory = std::filesystem::temp_directory_path() /
                         ("delassus-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  return directory;
}

}  // namespace delassus::testing
