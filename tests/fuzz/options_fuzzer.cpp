// libFuzzer target of the options layer: any bytes, split at whitespace into argv-like tokens,
// inserted into a fresh PETSc options database, then read by ContactSolver::set_from_options
// (the -cs_* options and those of the strategy they choose, -help included). A delassus::Error
// naming the option is the expected answer to a bad value; a crash, undefined behaviour or a
// leak is a defect.

#include "fuzz_petsc.hpp"
#include "problems/cli/petsc_argument_check.hpp"
#include "solvers/contact_solver.hpp"
#include "solvers/error.hpp"

#include <strings.h>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

bool is_separator(unsigned char c) {
  return c == '\0' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// -options_file reads a file named by the input: a fuzzer that found "/dev/zero" would hang
// in PETSc's reader, not in ours. The delassus program reads no options file of its own.
// PETSc matches option names without regard to case: -OPTIONS_FILE is one too.
bool reads_a_file(const std::string& token) {
  return strncasecmp(token.c_str(), "-options_file", 13) == 0;
}

// The input's tokens, as a shell would pass them.
std::vector<std::string> command_tokens(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> tokens;
  std::string token;
  const auto finish_token = [&] {
    if (!token.empty() && !reads_a_file(token)) tokens.push_back(token);
    token.clear();
  };
  for (std::size_t k = 0; k < size; ++k) {
    if (is_separator(data[k]))
      finish_token();
    else
      token += static_cast<char>(data[k]);
  }
  finish_token();
  return tokens;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  delassus::fuzz::initialise_petsc_once();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> tokens = command_tokens(data, size);
  // What the delassus program refuses before PetscInitialize never reaches PETSc's parser.
  try {
    delassus::refuse_crashing_tokens(tokens, "fuzzed options");
  } catch (const delassus::Error&) {
    return 0;
  }
  std::string line;
  for (const std::string& token : tokens) line += (line.empty() ? "" : " ") + token;
  PetscOptions options = nullptr;
  if (PetscOptionsCreate(&options) != 0) return 0;
  if (PetscOptionsPush(options) == 0) {
    if (PetscOptionsInsertString(options, line.c_str()) == 0) {
      try {
        delassus::ContactSolver solver;
        solver.set_from_options();
      } catch (const delassus::Error&) {
      }
    }
    PetscOptionsPop();
  }
  PetscOptionsDestroy(&options);
  return 0;
}
