#pragma once
// Siconos numerics' LCP text files (numerics/src/LCP/test/data/*.dat), whitespace-separated:
//   n
//   0  rows  columns  rows columns      (a dense NumericsMatrix: storage type 0, its sizes twice)
//   n·n entries of M in column-major order — so each text line of the block is one COLUMN of M
//   n entries of q
//   free text (a comment; kept as the problem's description)
// as Siconos' lcp_newFromFile reads it. Only dense storage (type 0) is supported.

#include "solvers/lcp_problem.hpp"

#include <string>

namespace delassus {

// Reads the LCP in `path`: M as MATSEQAIJ with the exact zeros of the file dropped, q as a Vec,
// the trailing text as `description` and the file name as `title`. Throws Error naming the file
// and the defect: missing or unreadable file, a token that is not a number, n ≤ 0 or more
// numbers than the file could hold, sizes that disagree with n, a storage type other than 0,
// NaN or Inf, a file that ends early.
LcpProblem read_lcp_file(const std::string& path);

}  // namespace delassus
