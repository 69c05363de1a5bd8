#include "solvers/factored_delassus.hpp"

#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace delassus {

namespace {

bool all_finite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

FactoredDelassus::FactoredDelassus(int dimension, int body_dofs, std::vector<double> inverse_masses,
                                   std::vector<PetscInt> body_a, std::vector<PetscInt> body_b,
                                   std::vector<double> blocks_a, std::vector<double> blocks_b)
    : dimension_(dimension),
      body_dofs_(body_dofs),
      inverse_masses_(std::move(inverse_masses)),
      body_a_(std::move(body_a)),
      body_b_(std::move(body_b)),
      blocks_a_(std::move(blocks_a)),
      blocks_b_(std::move(blocks_b)) {
  if (dimension != 2 && dimension != 3)
    throw Error("factored W: contact dimension " + std::to_string(dimension) +
                " is not allowed; must be 2 or 3");
  if (body_dofs < 1 || body_dofs > 6)
    throw Error("factored W: " + std::to_string(body_dofs) +
                " dofs per body is not allowed; must be 1 to 6");
  if (inverse_masses_.size() % body_dofs != 0)
    throw Error("factored W: " + std::to_string(inverse_masses_.size()) +
                " inverse masses is not a whole number of bodies of " + std::to_string(body_dofs) +
                " dofs");
  const std::size_t contacts = body_a_.size();
  const std::size_t values = contacts * static_cast<std::size_t>(block_size());
  if (body_b_.size() != contacts || blocks_a_.size() != values || blocks_b_.size() != values)
    throw Error("factored W: " + std::to_string(contacts) +
                " contacts need as many second bodies (" + std::to_string(body_b_.size()) +
                " given) and " + std::to_string(values) + " values in each of H's two blocks (" +
                std::to_string(blocks_a_.size()) + ", " + std::to_string(blocks_b_.size()) +
                " given)");
  const PetscInt count = bodies();
  for (std::size_t alpha = 0; alpha < contacts; ++alpha) {
    const PetscInt a = body_a_[alpha], b = body_b_[alpha];
    if (a < 0 || a >= count || b < kNoBody || b >= count || a == b)
      throw Error("factored W: contact " + std::to_string(alpha) + " is between bodies " +
                  std::to_string(a) + " and " + std::to_string(b) + "; body a must be one of the " +
                  std::to_string(count) + " bodies, body b another one or " +
                  std::to_string(kNoBody) + " (fixed)");
    if (b == kNoBody)  // unused values must not leak a NaN into the checks below
      std::fill_n(blocks_b_.begin() + alpha * block_size(), block_size(), 0.0);
  }
  if (!all_finite(inverse_masses_) || !all_finite(blocks_a_) || !all_finite(blocks_b_))
    throw Error("factored W: H or M^-1 has a non-finite value");
  if (std::any_of(inverse_masses_.begin(), inverse_masses_.end(), [](double x) { return x < 0; }))
    throw Error("factored W: an inverse mass is negative");
}

PetscInt FactoredDelassus::stored_values() const {
  PetscInt values = static_cast<PetscInt>(inverse_masses_.size());
  for (PetscInt alpha = 0; alpha < contacts(); ++alpha)
    values += (body_b_[alpha] == kNoBody ? 1 : 2) * block_size();
  return values;
}

void FactoredDelassus::diagonal_block(PetscInt alpha, double* block) const {
  std::fill_n(block, dimension_ * dimension_, 0.0);
  const auto add = [&](const double* h, const double* m) {
    for (int i = 0; i < dimension_; ++i)
      for (int j = 0; j < dimension_; ++j) {
        double sum = 0.0;
        for (int k = 0; k < body_dofs_; ++k)
          sum += h[i * body_dofs_ + k] * m[k] * h[j * body_dofs_ + k];
        block[i * dimension_ + j] += sum;
      }
  };
  add(block_a(alpha), inverse_mass(body_a_[alpha]));
  if (body_b_[alpha] != kNoBody) add(block_b(alpha), inverse_mass(body_b_[alpha]));
}

void FactoredDelassus::body_velocity(const double* impulse, double* body_velocity) const {
  std::fill_n(body_velocity, inverse_masses_.size(), 0.0);
  const auto add = [&](const double* h, PetscInt body, const double* r) {
    double* w = body_velocity + body * body_dofs_;
    for (int i = 0; i < dimension_; ++i)
      for (int k = 0; k < body_dofs_; ++k) w[k] += h[i * body_dofs_ + k] * r[i];
  };
  for (PetscInt alpha = 0; alpha < contacts(); ++alpha) {
    const double* r = impulse + alpha * dimension_;
    add(block_a(alpha), body_a_[alpha], r);
    if (body_b_[alpha] != kNoBody) add(block_b(alpha), body_b_[alpha], r);
  }
  for (std::size_t k = 0; k < inverse_masses_.size(); ++k) body_velocity[k] *= inverse_masses_[k];
}

void FactoredDelassus::multiply(const double* impulse, double* velocity,
                                double* body_velocity_work) const {
  body_velocity(impulse, body_velocity_work);
  const auto apply = [&](const double* h, PetscInt body, double* u) {
    const double* w = body_velocity_work + body * body_dofs_;
    for (int i = 0; i < dimension_; ++i)
      for (int k = 0; k < body_dofs_; ++k) u[i] += h[i * body_dofs_ + k] * w[k];
  };
  for (PetscInt alpha = 0; alpha < contacts(); ++alpha) {
    double* u = velocity + alpha * dimension_;
    std::fill_n(u, dimension_, 0.0);
    apply(block_a(alpha), body_a_[alpha], u);
    if (body_b_[alpha] != kNoBody) apply(block_b(alpha), body_b_[alpha], u);
  }
}

namespace {

// The shell's context: the factors and a body-space workspace.
struct ShellContext {
  std::shared_ptr<const FactoredDelassus> factors;
  std::vector<double> body_velocity;
};

PetscErrorCode shell_multiply(Mat delassus, Vec impulse, Vec velocity) {
  PetscFunctionBeginUser;
  ShellContext* context = nullptr;
  PetscCall(MatShellGetContext(delassus, &context));
  const PetscScalar* r = nullptr;
  PetscScalar* u = nullptr;
  PetscCall(VecGetArrayRead(impulse, &r));
  PetscCall(VecGetArrayWrite(velocity, &u));
  context->factors->multiply(r, u, context->body_velocity.data());
  PetscCall(VecRestoreArrayWrite(velocity, &u));
  PetscCall(VecRestoreArrayRead(impulse, &r));
  PetscFunctionReturn(0);
}

PetscErrorCode shell_diagonal(Mat delassus, Vec diagonal) {
  PetscFunctionBeginUser;
  ShellContext* context = nullptr;
  PetscCall(MatShellGetContext(delassus, &context));
  const FactoredDelassus& factors = *context->factors;
  const int dimension = factors.dimension();
  std::vector<double> block(static_cast<std::size_t>(dimension) * dimension);
  PetscScalar* d = nullptr;
  PetscCall(VecGetArrayWrite(diagonal, &d));
  for (PetscInt alpha = 0; alpha < factors.contacts(); ++alpha) {
    factors.diagonal_block(alpha, block.data());
    for (int i = 0; i < dimension; ++i) d[alpha * dimension + i] = block[i * dimension + i];
  }
  PetscCall(VecRestoreArrayWrite(diagonal, &d));
  PetscFunctionReturn(0);
}

PetscErrorCode shell_destroy(Mat delassus) {
  PetscFunctionBeginUser;
  ShellContext* context = nullptr;
  PetscCall(MatShellGetContext(delassus, &context));
  delete context;
  PetscFunctionReturn(0);
}

}  // namespace

OwnedMat create_matrix_free_delassus(std::shared_ptr<const FactoredDelassus> factors) {
  if (!factors) throw Error("a matrix-free W needs its factors H and M^-1");
  const PetscInt size = factors->contacts() * factors->dimension();
  auto* context = new ShellContext{
      factors,
      std::vector<double>(static_cast<std::size_t>(factors->bodies() * factors->body_dofs()))};
  OwnedMat delassus;
  // Sizes and block size before the type, so the layout is set up once with block size d.
  const auto set_up = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(MatCreate(PETSC_COMM_SELF, delassus.receive()));
    PetscCall(MatSetSizes(delassus, size, size, size, size));
    PetscCall(MatSetBlockSize(delassus, factors->dimension()));
    PetscCall(MatSetType(delassus, MATSHELL));
    PetscCall(MatShellSetContext(delassus, context));
    PetscFunctionReturn(0);
  };
  if (const PetscErrorCode code = set_up(); code != 0) {
    delete context;
    throw_petsc_error(code, "creating the matrix-free W");
  }
  DELASSUS_PETSC(MatShellSetOperation(delassus, MATOP_DESTROY,
                                      reinterpret_cast<void (*)(void)>(shell_destroy)));
  DELASSUS_PETSC(
      MatShellSetOperation(delassus, MATOP_MULT, reinterpret_cast<void (*)(void)>(shell_multiply)));
  DELASSUS_PETSC(MatShellSetOperation(delassus, MATOP_GET_DIAGONAL,
                                      reinterpret_cast<void (*)(void)>(shell_diagonal)));
  DELASSUS_PETSC(MatSetUp(delassus));
  DELASSUS_PETSC(MatSetOption(delassus, MAT_SYMMETRIC, PETSC_TRUE));
  return delassus;
}

bool is_matrix_free(Mat delassus) {
  PetscBool shell = PETSC_FALSE;
  DELASSUS_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(delassus), MATSHELL, &shell));
  return shell == PETSC_TRUE;
}

}  // namespace delassus
