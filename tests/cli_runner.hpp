#pragma once
// Runs the `delassus` program as a user would, for tests of the commands.

#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

namespace delassus::testing {

struct CommandResult {
  int status;          // exit status, −1 if the program did not exit normally
  std::string output;  // stdout and stderr together
};

// `delassus <arguments>`, with the shell's 2>&1.
inline CommandResult run_cli(const std::string& arguments) {
  const std::string command = std::string(DELASSUS_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, output};
}

inline int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace delassus::testing
