// delassus_hdf5_probe FILE [NAME...]: reads FILE with libhdf5 alone, as the caller of
// probe_hdf5_file_in_child (problems/files/hdf5_probe.hpp) will; exits 0 when libhdf5 returned,
// whatever it said. A crash is the answer the caller looks for.

#include "problems/files/hdf5_probe.hpp"

#include <unistd.h>

#include <string>
#include <vector>

// HDF5 leaks on its own error paths; a leak report would turn a refused read into a failure.
extern "C" const char* __asan_default_options() {
  return "detect_leaks=0";
}

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::vector<std::string> names(argv + 2, argv + argc);
  delassus::probe_hdf5_file(argv[1], names);
  // Not exit(): libhdf5's atexit shutdown can loop on what a malformed file left open.
  _exit(0);
}
