#pragma once
// Copies between PETSc Vecs and plain arrays (file I/O, command output, tests).

#include "solvers/petsc_handle.hpp"

#include <span>
#include <vector>

namespace delassus {

// The local entries of `vector`.
std::vector<double> vector_values(Vec vector);

// A new sequential Vec holding `values`, with the given block size.
OwnedVec vector_from_values(std::span<const double> values, int block_size);

}  // namespace delassus
