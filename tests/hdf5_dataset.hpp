#pragma once
// Reads a whole dataset of an HDF5 file in tests, converted by HDF5 to the element type asked
// for; REQUIREs that the file and dataset open and read.

#include "solvers/hdf5_file.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace delassus::testing {

template <typename Value>
hid_t native_type();
template <>
inline hid_t native_type<int>() {
  return H5T_NATIVE_INT;
}
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}

template <typename Value>
std::vector<Value> read_dataset(const std::string& path, const std::string& name) {
  Hdf5ErrorSilence silence;
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT));
  REQUIRE(dataset);
  const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
  std::vector<Value> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (!values.empty())
    REQUIRE(H5Dread(dataset.get(), native_type<Value>(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                    values.data()) >= 0);
  return values;
}

}  // namespace delassus::testing
