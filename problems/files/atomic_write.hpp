#pragma once
// Writes a file under a temporary name of its own and renames it when complete, so that `path`
// is either the old file or the whole new one, never a part; a failure removes the temporary.
// Every output file of the project goes through here (fclib problems, LCP solutions, and later
// checkpoints); a file written over a whole run (run_output) uses the
// same two pieces, temporary_path and rename_into_place.

#include "solvers/error.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace delassus {

// The temporary name of `path`: beside it (same file system, so the rename is atomic), and
// per process.
inline std::string temporary_path(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

// Renames the complete `temporary` onto `path`; on failure removes it and throws Error.
inline void rename_into_place(const std::string& temporary, const std::string& path,
                              const char* what) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(std::string("cannot write ") + what + " '" + path + "': renaming '" + temporary +
                "' to it failed: " + std::strerror(error));
  }
}

// `write(temporary)` writes the whole file at `temporary`; `what` names the kind of file in
// the error message ("fclib file", "LCP solution file").
template <typename Write>
void write_atomically(const std::string& path, const char* what, Write&& write) {
  const std::string temporary = temporary_path(path);
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  rename_into_place(temporary, path, what);
}

}  // namespace delassus
