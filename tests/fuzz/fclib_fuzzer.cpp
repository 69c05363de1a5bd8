// libFuzzer target of the fclib reader: any bytes, as a file, through read_fclib_problem,
// read_fclib_solution and read_fclib_guesses. A delassus::Error is the expected answer to a
// malformed file; a crash, undefined behaviour, a leak or an unbounded allocation is a defect.

#include "fuzz_petsc.hpp"
#include "scratch_file.hpp"
#include "solvers/error.hpp"
#include "solvers/fclib_file.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  delassus::fuzz::initialise_petsc_once();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const delassus::fuzz::ScratchFile file(".hdf5");
  if (!file.write(data, size)) return 0;
  try {
    const delassus::ContactProblem problem = delassus::read_fclib_problem(file.path());
    (void)delassus::read_fclib_solution(file.path());
    (void)delassus::read_fclib_guesses(file.path());
  } catch (const delassus::Error&) {
  }
  return 0;
}
