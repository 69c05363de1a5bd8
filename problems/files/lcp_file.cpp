#include "problems/files/lcp_file.hpp"

#include "solvers/error.hpp"
#include "solvers/vector_values.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace delassus {

namespace {

// A file larger than this is not an LCP test file but a mistake; refused before it is read.
constexpr std::uintmax_t max_file_bytes = std::uintmax_t{1} << 32;

// Whitespace-separated tokens of the file's text, with the line each starts on.
class Tokens {
 public:
  Tokens(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("cannot read LCP file '" + path_ + "': " + what);
  }

  // The next token, or fail naming `what` was expected when the file ends first.
  std::string next(const std::string& what) {
    skip_space();
    if (position_ >= text_.size()) fail("the file ends before " + what);
    token_line_ = line_;
    const std::size_t start = position_;
    while (position_ < text_.size() && !is_space(text_[position_])) ++position_;
    return text_.substr(start, position_ - start);
  }

  std::int64_t integer(const std::string& what) {
    const std::string token = next(what);
    errno = 0;
    char* end = nullptr;
    const long long value = std::strtoll(token.c_str(), &end, 10);
    if (end == token.c_str() || *end != '\0' || errno == ERANGE)
      fail(what + " on line " + std::to_string(token_line_) + ": '" + token +
           "' is not an integer");
    return value;
  }

  double real(const std::string& what) {
    const std::string token = next(what);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      fail(what + " on line " + std::to_string(token_line_) + ": '" + token + "' is not a number");
    if (!std::isfinite(value))
      fail(what + " on line " + std::to_string(token_line_) + ": '" + token + "' is not finite");
    return value;
  }

  // Everything after the last token read, trimmed: the file's comment.
  std::string rest() {
    skip_space();
    std::size_t end = text_.size();
    while (end > position_ && is_space(text_[end - 1])) --end;
    return text_.substr(position_, end - position_);
  }

  std::size_t bytes() const { return text_.size(); }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  void skip_space() {
    while (position_ < text_.size() && is_space(text_[position_])) {
      if (text_[position_] == '\n') ++line_;
      ++position_;
    }
  }

  std::string path_;
  std::string text_;
  std::size_t position_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

std::string read_text(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status))
    throw Error("cannot read LCP file '" + path + "': no such file");
  if (std::filesystem::is_directory(status))
    throw Error("cannot read LCP file '" + path + "': it is a directory");
  const auto bytes = std::filesystem::file_size(path, error);
  if (error) throw Error("cannot read LCP file '" + path + "': cannot get its size");
  if (bytes > max_file_bytes)
    throw Error("cannot read LCP file '" + path + "': " + std::to_string(bytes) +
                " bytes is more than an LCP text file of this reader's 4 GiB limit");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error("cannot read LCP file '" + path + "': cannot open it");
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) throw Error("cannot read LCP file '" + path + "': reading failed");
  return text.str();
}

}  // namespace

LcpProblem read_lcp_file(const std::string& path) {
  Tokens tokens(path, read_text(path));
  const std::int64_t n = tokens.integer("the size n");
  if (n <= 0) tokens.fail("the size n = " + std::to_string(n) + " must be >= 1");
  // n² + n numbers of at least one character and one separator each: a larger n than the
  // file can hold is refused before n² of anything is allocated.
  // Counted in double: n comes from the file and n² overflows 64-bit integers past 3·10⁹.
  const double numbers = static_cast<double>(n) * static_cast<double>(n) + static_cast<double>(n);
  if (2.0 * numbers - 1.0 > static_cast<double>(tokens.bytes())) {
    char count[32];  // exact below 2⁵³, where a double holds every integer
    std::snprintf(count, sizeof count, numbers < 0x1p53 ? "%.0f" : "%.3e", numbers);
    tokens.fail("the size n = " + std::to_string(n) + " needs n² + n = " + count +
                " numbers, more than a file of " + std::to_string(tokens.bytes()) + " bytes holds");
  }

  const std::int64_t storage = tokens.integer("the matrix storage type");
  if (storage != 0)
    tokens.fail("matrix storage type " + std::to_string(storage) +
                " is not supported; only 0 (dense) is");
  const std::int64_t sizes[4] = {tokens.integer("the matrix row count"),
                                 tokens.integer("the matrix column count"),
                                 tokens.integer("the repeated matrix row count"),
                                 tokens.integer("the repeated matrix column count")};
  const char* const size_names[4] = {"row count", "column count", "repeated row count",
                                     "repeated column count"};
  for (int k = 0; k < 4; ++k)
    if (sizes[k] != n)
      tokens.fail(std::string("matrix ") + size_names[k] + " " + std::to_string(sizes[k]) +
                  " disagrees with n = " + std::to_string(n));

  // Column-major: entry k is M(k mod n, k div n). Only the nonzero entries are kept, so memory
  // follows what the file holds, not n².
  struct Entry {
    PetscInt row, column;
    double value;
  };
  std::vector<Entry> entries;
  std::vector<PetscInt> row_nonzeros(static_cast<std::size_t>(n), 0);
  for (std::int64_t column = 0; column < n; ++column)
    for (std::int64_t row = 0; row < n; ++row) {
      const double value =
          tokens.real("M(" + std::to_string(row + 1) + ", " + std::to_string(column + 1) + ")");
      if (value == 0.0) continue;
      entries.push_back({static_cast<PetscInt>(row), static_cast<PetscInt>(column), value});
      ++row_nonzeros[static_cast<std::size_t>(row)];
    }
  std::vector<double> constant(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k)
    constant[k] = tokens.real("q(" + std::to_string(k + 1) + ")");

  const auto size = static_cast<PetscInt>(n);
  OwnedMat matrix;
  DELASSUS_PETSC(MatCreate(PETSC_COMM_SELF, matrix.receive()));
  DELASSUS_PETSC(MatSetSizes(matrix, size, size, size, size));
  DELASSUS_PETSC(MatSetType(matrix, MATSEQAIJ));
  DELASSUS_PETSC(MatSeqAIJSetPreallocation(matrix, 0, row_nonzeros.data()));
  for (const Entry& entry : entries)
    DELASSUS_PETSC(MatSetValue(matrix, entry.row, entry.column, entry.value, INSERT_VALUES));
  DELASSUS_PETSC(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  DELASSUS_PETSC(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));

  LcpProblem problem(std::move(matrix), vector_from_values(constant, 1));
  problem.title = std::filesystem::path(path).filename().string();
  problem.description = tokens.rest();
  return problem;
}

}  // namespace delassus
