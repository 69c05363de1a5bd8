// The strategy lists of the documentation and the benchmarks against the registry
// (solvers/strategy_registry.hpp): a registered strategy missing from one of them, or a name
// there that is not registered, fails here, naming the file.

#include "solvers/strategy_registry.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace delassus;

namespace {

std::string source_file(const std::string& relative) {
  const std::string path = std::string(DELASSUS_SOURCE_DIR) + "/" + relative;
  std::ifstream file(path);
  INFO("reading " << path);
  REQUIRE(file.good());
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::vector<std::string> registered_types() {
  std::vector<std::string> types;
  for (const auto& registration : registered_strategies()) types.emplace_back(registration.type);
  return types;
}

// "a, b, c": a list as a failed check prints it.
template <typename List>
std::string joined(const List& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::set<std::string> lcp_types() {
  std::set<std::string> types;
  for (const auto& registration : registered_strategies())
    if (registration.create()->solves_lcp()) types.insert(registration.type);
  return types;
}

// The words of `text` between backquotes: "`nsgs` (…), `eg`" gives nsgs, eg.
std::vector<std::string> quoted_words(const std::string& text) {
  std::vector<std::string> words;
  const std::regex quoted("`([a-z_]+)`");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), quoted);
       it != std::sregex_iterator(); ++it)
    words.push_back((*it)[1]);
  return words;
}

// The quoted strings of a Python list assignment `NAME = ["a", "b"]`.
std::vector<std::string> python_list(const std::string& text, const std::string& name) {
  const std::regex assignment(name + R"( = \[([^\]]*)\])");
  std::smatch match;
  INFO("looking for the list " << name);
  REQUIRE(std::regex_search(text, match, assignment));
  std::vector<std::string> items;
  const std::string inside = match[1];
  const std::regex item("\"([a-z_]+)\"");
  for (auto it = std::sregex_iterator(inside.begin(), inside.end(), item);
       it != std::sregex_iterator(); ++it)
    items.push_back((*it)[1]);
  return items;
}

}  // namespace

TEST_CASE("README's strategy list names every registered strategy, in order", "[catalogue]") {
  const std::string readme = source_file("README.md");
  const auto start = readme.find("Strategies: ");
  REQUIRE(start != std::string::npos);
  const auto end = readme.find("\n\n", start);
  const std::string paragraph = readme.substr(start, end - start);
  // The paragraph's first sentence after "Strategies:" lists them; cut at the sentence's end.
  const std::string sentence = paragraph.substr(0, paragraph.find(").\n") + 2);
  CHECK(joined(quoted_words(sentence)) == joined(registered_types()));
}

TEST_CASE("docs/solve.md documents every registered strategy", "[catalogue]") {
  const std::string manual = source_file("docs/solve.md");
  SECTION("the -cs_type row lists exactly the registry, in order") {
    const std::regex row(R"(\| `-cs_type ([a-z_\\|]+)` \|)");
    std::smatch match;
    REQUIRE(std::regex_search(manual, match, row));
    std::vector<std::string> listed;
    std::string names = match[1];
    for (std::size_t at = 0; at <= names.size();) {
      const auto bar = names.find("\\|", at);
      listed.push_back(names.substr(at, bar == std::string::npos ? std::string::npos : bar - at));
      if (bar == std::string::npos) break;
      at = bar + 2;
    }
    CHECK(joined(listed) == joined(registered_types()));
  }
  SECTION("every strategy has a section whose heading names it") {
    std::set<std::string> headed;
    std::istringstream lines(manual);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("### ", 0) == 0)
        for (const auto& word : quoted_words(line)) headed.insert(word);
    for (const auto& type : registered_types()) {
      INFO("strategy " << type);
      CHECK(headed.count(type) == 1);
    }
  }
  SECTION("the strategies that take LCPs are those that say so") {
    const auto at = manual.find("a strategy that takes LCPs (");
    REQUIRE(at != std::string::npos);
    const std::string list = manual.substr(at, manual.find(';', at) - at);
    const auto words = quoted_words(list);
    CHECK(joined(std::set<std::string>(words.begin(), words.end())) == joined(lcp_types()));
  }
}

TEST_CASE("perf/strategy_table.py runs every registered strategy", "[catalogue]") {
  const std::string script = source_file("perf/strategy_table.py");
  CHECK(joined(python_list(script, "FRICTION_STRATEGIES")) == joined(registered_types()));
  const auto lcp = python_list(script, "LCP_STRATEGIES");
  CHECK(joined(std::set<std::string>(lcp.begin(), lcp.end())) == joined(lcp_types()));
}

TEST_CASE("perf/benchmark.cpp has an option set for every registered strategy", "[catalogue]") {
  const std::string driver = source_file("perf/benchmark.cpp");
  std::set<std::string> benchmarked;
  const std::regex option_set(R"re(\{"[a-z_]+", "-cs_type ([a-z_]+))re");
  for (auto it = std::sregex_iterator(driver.begin(), driver.end(), option_set);
       it != std::sregex_iterator(); ++it)
    benchmarked.insert((*it)[1]);
  const auto types = registered_types();
  CHECK(joined(benchmarked) == joined(std::set<std::string>(types.begin(), types.end())));
}
