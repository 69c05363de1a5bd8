// The scene registry (problems/scenes/scene_registry.hpp) against what a user reads of it: every
// registered scene is in docs/run.md's scene table, in `delassus run -help` with its options and
// in `delassus -h`, and an unknown -scene is refused naming every registered one.

#include "cli_runner.hpp"
#include "problems/scenes/scene_registry.hpp"
#include "solvers/error.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

using delassus::registered_scenes;
using delassus::testing::run_cli;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("the registered scenes have distinct names, a description and options", "[scenes]") {
  std::set<std::string> names;
  for (const auto& registration : registered_scenes()) {
    INFO(registration.name);
    CHECK(names.insert(registration.name).second);
    CHECK(std::string(registration.description).size() > 10);
    const auto scene = registration.create();
    REQUIRE(scene != nullptr);
    CHECK(!scene->options().empty());
    CHECK(scene->stepping().time_step > 0.0);
  }
  CHECK(names.size() >= 7);
  CHECK(std::string(delassus::find_scene("wear").name) == "wear");
  CHECK_THROWS_AS(delassus::find_scene("spiral"), delassus::Error);
}

TEST_CASE("every registered scene is in docs/run.md's scene table", "[scenes][docs]") {
  const std::string manual =
      read_text(std::filesystem::path(DELASSUS_SOURCE_DIR) / "docs" / "run.md");
  REQUIRE(!manual.empty());
  for (const auto& registration : registered_scenes()) {
    INFO(registration.name);
    CHECK_THAT(manual, Catch::Contains("\n| `" + std::string(registration.name) + "` |"));
  }
}

TEST_CASE("delassus run -help and delassus -h list every registered scene", "[scenes][cli]") {
  const auto help = run_cli("run -help");
  REQUIRE(help.status == 0);
  const auto usage = run_cli("-h");
  REQUIRE(usage.status == 0);
  for (const auto& registration : registered_scenes()) {
    const std::string name = registration.name;
    INFO(name);
    // Its block of options, under its description, and one of its options by its prefix.
    CHECK_THAT(help.output, Catch::Contains("Scene " + name + ": " + registration.description));
    CHECK_THAT(help.output, Catch::Contains("\n  -" + name + "_"));
    CHECK_THAT(usage.output, Catch::Contains(name) && Catch::Contains(registration.description));
  }
}

TEST_CASE("an unknown -scene is refused naming every registered scene", "[scenes][cli]") {
  const auto run = run_cli("run -scene nope");
  CHECK(run.status == 1);
  CHECK_THAT(run.output, Catch::Contains("option -scene: value 'nope' is not allowed; must be "));
  for (const auto& registration : registered_scenes()) {
    INFO(registration.name);
    CHECK_THAT(run.output, Catch::Contains(registration.name));
  }
}
