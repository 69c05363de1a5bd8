#pragma once
// RAII for the HDF5 C API: an owner that closes an identifier (file, group, dataset, dataspace,
// datatype, property list) exactly once, and a guard that keeps HDF5 from printing its error
// stack, so that the caller reports a single line of its own instead.

#include <hdf5.h>

#include <utility>

namespace delassus {

class Hdf5Handle {
 public:
  using Close = herr_t (*)(hid_t);

  Hdf5Handle() = default;
  // Takes `id` (a failed call's negative id is held as "no handle") and the H5?close that fits.
  Hdf5Handle(hid_t id, Close close) : id_(id), close_(close) {}
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  Hdf5Handle(Hdf5Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Hdf5Handle& operator=(Hdf5Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      close_ = other.close_;
    }
    return *this;
  }
  ~Hdf5Handle() { reset(); }

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

  // Closes now and returns HDF5's status: closing a file flushes it, so a writer must look.
  herr_t close() {
    const herr_t status = id_ >= 0 && close_ != nullptr ? close_(id_) : 0;
    id_ = H5I_INVALID_HID;
    return status;
  }
  void reset() { close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Close close_ = nullptr;
};

inline Hdf5Handle hdf5_file_handle(hid_t id) {
  return {id, H5Fclose};
}
inline Hdf5Handle hdf5_group_handle(hid_t id) {
  return {id, H5Gclose};
}
inline Hdf5Handle hdf5_dataset_handle(hid_t id) {
  return {id, H5Dclose};
}
inline Hdf5Handle hdf5_dataspace_handle(hid_t id) {
  return {id, H5Sclose};
}
inline Hdf5Handle hdf5_datatype_handle(hid_t id) {
  return {id, H5Tclose};
}

// While alive, HDF5 prints nothing on errors; the previous handler comes back afterwards.
// Declare it before the handles it covers, so that it outlives their closing.
class Hdf5ErrorSilence {
 public:
  Hdf5ErrorSilence() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  Hdf5ErrorSilence(const Hdf5ErrorSilence&) = delete;
  Hdf5ErrorSilence& operator=(const Hdf5ErrorSilence&) = delete;
  ~Hdf5ErrorSilence() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace delassus
