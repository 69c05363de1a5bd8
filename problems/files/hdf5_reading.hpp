#pragma once
// Reading back the string attributes our writers make (problems/files/hdf5_writing.hpp): a
// checkpoint's format and options, a run file's /run text carried across restarts. Each caller says
// what a refusal means in its own words, naming its file.

#include <hdf5.h>

#include <cstddef>
#include <string>

namespace delassus {

enum class Hdf5StringRead {
  read,
  not_fixed_length_string,  // another class, or a variable-length string: not one of ours
  too_long,                 // empty, or over `largest_bytes` (a corrupt file can claim any size)
  unreadable,               // libhdf5 refused the read
};

// Reads the fixed-length string attribute `attribute` (open) into `text`, up to its first null.
[[nodiscard]] Hdf5StringRead read_hdf5_string_attribute(hid_t attribute, std::size_t largest_bytes,
                                                        std::string& text);

// The refusal in words, for a message: "is not a fixed-length string", "is too long", …
const char* describe(Hdf5StringRead outcome);

}  // namespace delassus
