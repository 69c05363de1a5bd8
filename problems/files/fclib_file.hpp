#pragma once
// fclib HDF5 files of local friction-contact problems (the format of fclib 3 and Siconos):
//   /fclib_local/spacedim, /fclib_local/W/{m,n,nz,nzmax,p,i,x}, /fclib_local/vectors/{q,mu},
//   /fclib_local/info/{title,description,math_info}, /solution/{r,u},
//   /guesses/number_of_guesses and /guesses/<k>/{r,u} for k = 1..number_of_guesses.
// W kinds by nz: −2 CSR (p: m+1 row pointers, i: columns), −1 CSC (p: n+1 column pointers,
// i: rows), nz ≥ 0 triplet with i = rows and p = columns (fclib.h's comment says otherwise and
// is wrong). Global problems (/fclib_global) are recognised and refused with a clear error.
//
// Laws other than Signorini–Coulomb (DESIGN.md "Files") go in an extension group that fclib
// readers (Siconos) ignore, written only when the problem has such a law:
//   /delassus_laws/format_version  1
//   /delassus_laws/law_names       the registered law names (laws/law_registry.hpp), by spaces
//   /delassus_laws/count           L, the size of the law table
//   /delassus_laws/kind            L integers, each law's index into law_names
//   /delassus_laws/values          each law's record values (laws/law_record.hpp), in table order
//   /delassus_laws/law_index       one integer per contact, its law in the table (0 … L − 1)
// so a problem dumped from a run (the wear case's bonds and cohesive contacts) reloads with the
// laws it was solved with; without the group every contact is Signorini–Coulomb with its μ.
// Kinds are looked up by the file's own names, so a file stays readable whatever order or
// number of laws the registry has when it is read.

#include "solvers/contact_problem.hpp"

#include <optional>
#include <string>
#include <vector>

namespace delassus {

// One (r, u) pair, each of length m = dimension · contacts.
struct FclibSolution {
  std::vector<double> impulse;   // r
  std::vector<double> velocity;  // u
};

enum class FclibMatrixFormat { csr, csc, triplet };

// Reads the local problem in `path`. Throws Error naming the file and the defect: missing or
// unreadable file, not an fclib file, a global problem, sizes that do not agree, indices out
// of range, non-finite values, μ < 0, a law record its law refuses, a μ that is not its law's.
ContactProblem read_fclib_problem(const std::string& path);

// /solution of `path`, if the file has one (sizes checked against the problem in the file).
std::optional<FclibSolution> read_fclib_solution(const std::string& path);

// /guesses of `path` in file order (empty if there are none).
std::vector<FclibSolution> read_fclib_guesses(const std::string& path);

// The solution record of an impulse r of `problem`: r and u = W r + q.
FclibSolution fclib_solution(const ContactProblem& problem, Vec impulse);

// Writes `problem` (and `solution`, if given) as a new fclib local file at `path`, with its laws
// when they are not all Signorini–Coulomb (Error for a law that is not registered,
// laws/law_registry.hpp).
// The file is written under a temporary name and renamed at the end, so a failure leaves no
// half file.
void write_fclib_problem(const std::string& path, const ContactProblem& problem,
                         const FclibSolution* solution = nullptr,
                         FclibMatrixFormat format = FclibMatrixFormat::csr);

}  // namespace delassus
