#include "problems/cli/petsc_argument_check.hpp"

#include "solvers/error.hpp"

#include <strings.h>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace delassus {

void refuse_unclosed_substitution(const std::string& token, const std::string& origin) {
  for (std::size_t opening = token.find("${"); opening != std::string::npos;) {
    const std::size_t closing = token.find('}', opening + 2);
    if (closing == std::string::npos)
      throw Error(origin + ": '" + token +
                  "' has '${' with no '}' after it; PETSc reads ${NAME} as the environment "
                  "variable NAME and cannot read an unclosed one");
    opening = token.find("${", closing + 1);
  }
}

namespace {

// PETSc compares option names without regard to case (-OPTIONS_FILE works).
bool names_an_options_file(const std::string& token) {
  return strcasecmp(token.c_str(), "-options_file") == 0 ||
         strcasecmp(token.c_str(), "-options_file_yaml") == 0;
}

// The whitespace-separated tokens of `text`; in an options file a '#' starts a comment.
std::vector<std::string> tokens_of(const std::string& text, bool has_comments) {
  std::vector<std::string> tokens;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (has_comments) line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string word;
    while (words >> word) tokens.push_back(word);
  }
  return tokens;
}

struct Source {
  std::string origin;
  std::vector<std::string> tokens;
};

}  // namespace

void refuse_crashing_tokens(const std::vector<std::string>& tokens, const std::string& origin) {
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::string& token = tokens[k];
    const bool is_a_value = k > 0 && token[0] != '-' && tokens[k - 1][0] == '-';
    refuse_unclosed_substitution(token,
                                 origin + (is_a_value ? ", value of option " + tokens[k - 1] : ""));
    if (k + 1 == tokens.size() && strcasecmp(token.c_str(), "-prefix_push") == 0)
      throw Error(origin + ": option " + token +
                  " has no value; it needs a prefix (a letter first, no leading '-')");
  }
}

void check_petsc_arguments(int count, const char* const* arguments) {
  std::deque<Source> sources;
  sources.push_back({"command line", {arguments, arguments + count}});
  if (const char* environment = std::getenv("PETSC_OPTIONS"))
    sources.push_back({"PETSC_OPTIONS", tokens_of(environment, false)});
  std::vector<std::string> files = {".petscrc", "petscrc"};
  if (const char* home = std::getenv("HOME")) files.push_back(std::string(home) + "/.petscrc");
  std::set<std::string> visited;
  const auto add_file = [&](const std::string& name) {
    // A name with ${…} is PETSc's to expand; its content is read by PETSc alone.
    if (name.find("${") != std::string::npos || !visited.insert(name).second) return;
    std::ifstream file(name);
    if (!file) return;  // PETSc itself says a missing -options_file is an error
    std::ostringstream text;
    text << file.rdbuf();
    sources.push_back({"options file " + name, tokens_of(text.str(), true)});
  };
  for (const std::string& name : files) add_file(name);
  while (!sources.empty()) {
    const Source source = sources.front();
    sources.pop_front();
    refuse_crashing_tokens(source.tokens, source.origin);
    for (std::size_t k = 0; k + 1 < source.tokens.size(); ++k)
      if (names_an_options_file(source.tokens[k])) add_file(source.tokens[k + 1]);
  }
}

}  // namespace delassus
