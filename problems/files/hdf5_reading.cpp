#include "problems/files/hdf5_reading.hpp"

#include "problems/files/hdf5_file.hpp"

#include <cstring>
#include <utility>

namespace delassus {

Hdf5StringRead read_hdf5_string_attribute(hid_t attribute, std::size_t largest_bytes,
                                          std::string& text) {
  const Hdf5Handle type(H5Aget_type(attribute), H5Tclose);
  if (!type || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    return Hdf5StringRead::not_fixed_length_string;
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > largest_bytes) return Hdf5StringRead::too_long;
  std::string bytes(size, '\0');
  if (H5Aread(attribute, type.get(), bytes.data()) < 0) return Hdf5StringRead::unreadable;
  bytes.resize(std::strlen(bytes.c_str()));
  text = std::move(bytes);
  return Hdf5StringRead::read;
}

const char* describe(Hdf5StringRead outcome) {
  switch (outcome) {
    case Hdf5StringRead::read:
      return "was read";
    case Hdf5StringRead::not_fixed_length_string:
      return "is not a fixed-length string";
    case Hdf5StringRead::too_long:
      return "is too long";
    case Hdf5StringRead::unreadable:
      return "cannot be read";
  }
  return "cannot be read";
}

}  // namespace delassus
