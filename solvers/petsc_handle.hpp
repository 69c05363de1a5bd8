#pragma once
// RAII owners for PETSc objects: a Mat or Vec is destroyed exactly once, by its owner.

#include <petscmat.h>
#include <petscvec.h>

#include <utility>

namespace delassus {

template <typename Handle, PetscErrorCode (*Destroy)(Handle*)>
class PetscOwner {
 public:
  PetscOwner() = default;
  explicit PetscOwner(Handle handle) : handle_(handle) {}
  PetscOwner(const PetscOwner&) = delete;
  PetscOwner& operator=(const PetscOwner&) = delete;
  PetscOwner(PetscOwner&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  PetscOwner& operator=(PetscOwner&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  ~PetscOwner() { reset(); }

  Handle get() const { return handle_; }
  operator Handle() const { return handle_; }  // NOLINT: passes straight into PETSc calls
  explicit operator bool() const { return handle_ != nullptr; }
  // For PETSc functions that create into a `Handle*`; releases what was held first.
  Handle* receive() {
    reset();
    return &handle_;
  }
  void reset() {
    if (handle_ != nullptr) Destroy(&handle_);
    handle_ = nullptr;
  }

 private:
  Handle handle_ = nullptr;
};

using OwnedMat = PetscOwner<Mat, MatDestroy>;
using OwnedVec = PetscOwner<Vec, VecDestroy>;

}  // namespace delassus
