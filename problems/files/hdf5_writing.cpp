#include "problems/files/hdf5_writing.hpp"

namespace delassus {

Hdf5Handle hdf5_string_type(std::size_t bytes) {
  Hdf5Handle type = hdf5_datatype_handle(H5Tcopy(H5T_C_S1));
  if (!type || H5Tset_size(type.get(), bytes) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0)
    return {};
  return type;
}

bool write_hdf5_dataset(hid_t location, const char* name, hid_t file_type, hid_t memory_type,
                        hid_t space, const void* values) {
  const Hdf5Handle dataset = hdf5_dataset_handle(
      H5Dcreate2(location, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  return dataset && (values == nullptr || H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL,
                                                   H5P_DEFAULT, values) >= 0);
}

bool write_hdf5_array(hid_t location, const char* name, hid_t file_type, hid_t memory_type,
                      std::size_t rows, std::size_t columns, const void* values) {
  const hsize_t extent[2] = {rows, columns};
  const Hdf5Handle space =
      hdf5_dataspace_handle(H5Screate_simple(columns == 0 ? 1 : 2, extent, nullptr));
  return space && write_hdf5_dataset(location, name, file_type, memory_type, space.get(),
                                     rows > 0 ? values : nullptr);
}

bool write_hdf5_string_attribute(hid_t object, const char* name, const std::string& text) {
  const Hdf5Handle type = hdf5_string_type(text.size() + 1);
  return type && write_hdf5_scalar_attribute(object, name, type.get(), type.get(), text.c_str());
}

bool write_hdf5_scalar_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                                 const void* value) {
  const Hdf5Handle space = hdf5_dataspace_handle(H5Screate(H5S_SCALAR));
  const Hdf5Handle attribute(
      space ? H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT)
            : H5I_INVALID_HID,
      H5Aclose);
  return attribute && H5Awrite(attribute.get(), memory_type, value) >= 0;
}

}  // namespace delassus
