#pragma once
// The steps every writer of ours takes (fclib problems, LCP solutions, run files, checkpoints):
// each creates one HDF5 object and says whether HDF5 accepted it, so that the caller reports
// the failure in its own words, naming its file.

#include "problems/files/hdf5_file.hpp"

#include <hdf5.h>

#include <cstddef>
#include <string>

namespace delassus {

// A null-terminated fixed-length string type of `bytes` bytes (the terminator included); no
// handle when HDF5 refuses.
Hdf5Handle hdf5_string_type(std::size_t bytes);

// Creates the dataset `name` of `location` on `space` and, unless `values` is null, writes it.
[[nodiscard]] bool write_hdf5_dataset(hid_t location, const char* name, hid_t file_type,
                                      hid_t memory_type, hid_t space, const void* values);

// A rows × columns dataset (columns = 0: 1D of rows) from `values`, row after row.
[[nodiscard]] bool write_hdf5_array(hid_t location, const char* name, hid_t file_type,
                                    hid_t memory_type, std::size_t rows, std::size_t columns,
                                    const void* values);

// A scalar attribute: a string (null-terminated), or one value of `memory_type`.
[[nodiscard]] bool write_hdf5_string_attribute(hid_t object, const char* name,
                                               const std::string& text);
[[nodiscard]] bool write_hdf5_scalar_attribute(hid_t object, const char* name, hid_t file_type,
                                               hid_t memory_type, const void* value);

}  // namespace delassus
