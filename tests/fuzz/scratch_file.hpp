#pragma once
// The one file a file-reader fuzzer rewrites for each input: the readers take a path, so each
// input is written whole to a file of this process (TMPDIR, else /tmp) and read back.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace delassus::fuzz {

class ScratchFile {
 public:
  explicit ScratchFile(const std::string& suffix) {
    const char* folder = std::getenv("TMPDIR");
    path_ = std::string(folder != nullptr && folder[0] != '\0' ? folder : "/tmp") +
            "/delassus-fuzz-" + std::to_string(::getpid()) + suffix;
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() { std::remove(path_.c_str()); }

  // Replaces the file's contents with `data`; false if the file system refuses.
  bool write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* stream = std::fopen(path_.c_str(), "wb");
    if (stream == nullptr) return false;
    const bool written = size == 0 || std::fwrite(data, 1, size, stream) == size;
    return std::fclose(stream) == 0 && written;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace delassus::fuzz
