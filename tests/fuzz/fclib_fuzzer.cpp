// libFuzzer target of the fclib reader: any bytes, as a file, through read_fclib_problem,
// read_fclib_solution and read_fclib_guesses. A delassus::Error is the expected answer to a
// malformed file; a crash, undefined behaviour, a leak, an unbounded allocation or an HDF5
// identifier left open after the reads is a defect.

#include "fuzz_petsc.hpp"
#include "problems/files/fclib_file.hpp"
#include "scratch_file.hpp"
#include "solvers/error.hpp"

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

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
  // Every file, group, dataset, datatype and attribute the readers opened must be closed, on
  // the error paths too (libhdf5's own teardown message at exit, "infinite loop closing
  // library", lists its internal free lists, not identifiers of ours).
  const ssize_t open_objects = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open_objects != 0) {
    std::fprintf(stderr, "fclib_fuzzer: %zd HDF5 objects left open after the reads\n",
                 open_objects);
    std::abort();
  }
  return 0;
}
