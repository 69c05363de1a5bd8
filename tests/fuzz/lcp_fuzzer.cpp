// libFuzzer target of the Siconos LCP text reader: any bytes, as a file, through read_lcp_file.
// A delassus::Error is the expected answer to a malformed file; a crash, undefined behaviour,
// a leak or an unbounded allocation is a defect.

#include "fuzz_petsc.hpp"
#include "problems/files/lcp_file.hpp"
#include "scratch_file.hpp"
#include "solvers/error.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  delassus::fuzz::initialise_petsc_once();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const delassus::fuzz::ScratchFile file(".dat");
  if (!file.write(data, size)) return 0;
  try {
    const delassus::LcpProblem problem = delassus::read_lcp_file(file.path());
  } catch (const delassus::Error&) {
  }
  return 0;
}
