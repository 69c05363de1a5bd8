#include "problems/files/lcp_solution_file.hpp"
#include "problems/files/atomic_write.hpp"

#include "problems/files/hdf5_writing.hpp"
#include "solvers/error.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace delassus {

namespace {

void write_file(const std::string& path, const std::string& temporary,
                std::span<const double> unknowns, std::span<const double> slack) {
  auto fail = [&](const std::string& what) {
    throw Error("cannot write LCP solution file '" + path + "': " + what);
  };
  const Hdf5ErrorSilence silence;  // before the handles: HDF5 stays quiet until they close
  Hdf5Handle file =
      hdf5_file_handle(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file) fail("cannot create the temporary file '" + temporary + "'");
  {
    const Hdf5Handle group = hdf5_group_handle(
        H5Gcreate2(file.get(), "/solution", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!group) fail("cannot create group /solution");
  }
  for (const auto& [name, values] :
       {std::pair{"/solution/z", unknowns}, std::pair{"/solution/w", slack}}) {
    if (!write_hdf5_array(file.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), 0,
                          values.data()))
      fail(std::string("cannot write dataset ") + name);
  }
  if (file.close() < 0) fail("closing the temporary file failed");  // closing flushes
}

}  // namespace

void write_lcp_solution(const std::string& path, std::span<const double> unknowns,
                        std::span<const double> slack) {
  if (unknowns.size() != slack.size())
    throw Error("cannot write LCP solution file '" + path + "': z has " +
                std::to_string(unknowns.size()) + " entries but w has " +
                std::to_string(slack.size()));
  write_atomically(path, "LCP solution file", [&](const std::string& temporary) {
    write_file(path, temporary, unknowns, slack);
  });
}

}  // namespace delassus
