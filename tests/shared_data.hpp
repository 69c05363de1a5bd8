#pragma once
// Tests that read ../shared/data (the Siconos and fclib problems) find it beside the source
// tree. A fresh clone has no ../shared: such tests then pass with a visible "SKIPPED" warning.

#include <catch2/catch.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace delassus::testing {

inline std::filesystem::path shared_data_directory() {
  return std::filesystem::path(DELASSUS_SOURCE_DIR) / ".." / "shared" / "data";
}

// Path of ../shared/data/<relative>, or std::nullopt after a WARN that says the test is skipped.
inline std::optional<std::string> shared_data_file(const std::string& relative) {
  const auto path = shared_data_directory() / relative;
  if (!std::filesystem::exists(path)) {
    WARN("SKIPPED: " << path.string() << " is absent (no ../shared/data beside this clone)");
    return std::nullopt;
  }
  return path.lexically_normal().string();
}

}  // namespace delassus::testing
