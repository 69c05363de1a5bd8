#pragma once
// The answer of an LCP solve as a small HDF5 file: /solution/z (z) and /solution/w
// (w = M z + q), each a float64 dataset of length n.

#include <span>
#include <string>

namespace delassus {

// Written under a temporary name and renamed when complete (as write_fclib_problem), so `path`
// is either the old file or the whole new one. Throws Error naming `path` on any failure.
void write_lcp_solution(const std::string& path, std::span<const double> unknowns,
                        std::span<const double> slack);

}  // namespace delassus
