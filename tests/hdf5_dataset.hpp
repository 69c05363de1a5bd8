#pragma once
// Reads a whole dataset of an HDF5 file in tests, converted by HDF5 to the element type asked
// for, or a fixed-length string attribute; REQUIREs that the file and object open and read.

#include "problems/files/hdf5_file.hpp"

#include <catch2/catch.hpp>

#include <cstring>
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

// The fixed-length string attribute `attribute` of the object `object` (a path in the file).
inline std::string read_string_attribute(const std::string& path, const std::string& object,
                                         const std::string& attribute) {
  Hdf5ErrorSilence silence;
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  const Hdf5Handle handle(
      H5Aopen_by_name(file.get(), object.c_str(), attribute.c_str(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  REQUIRE(handle);
  const Hdf5Handle type = hdf5_datatype_handle(H5Aget_type(handle.get()));
  REQUIRE(type);
  REQUIRE(H5Tget_class(type.get()) == H5T_STRING);
  REQUIRE(H5Tis_variable_str(type.get()) == 0);
  std::string text(H5Tget_size(type.get()), '\0');
  REQUIRE(H5Aread(handle.get(), type.get(), text.data()) >= 0);
  text.resize(std::strlen(text.c_str()));
  return text;
}

}  // namespace delassus::testing
