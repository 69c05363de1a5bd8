#pragma once
// A guard in front of libhdf5 for files we did not write. Debian 12's libhdf5 1.10.8 dies of
// SIGSEGV on some malformed files: fclib_fuzzer found a 9 kB file whose local heap's data
// segment overlaps the heap's own header, and H5Lexists then copies from a null pointer
// (H5HL_protect → H5F__accum_read). No check of ours before H5Fopen can know every such
// defect, so the file is first read by libhdf5 alone in a child process: the objects the caller
// will read (or all of them), their attributes and their datasets of a plausible size. If the child
// dies, or does not finish in time, the file is refused; if it finishes, whatever libhdf5 said, the
// caller reads the file itself and reports its defects by name. Our own reading code runs in the
// caller only, so the sanitizers and the fuzzers still see every defect of ours.

#include <span>
#include <string>

namespace delassus {

// Throws Error "<what> '<path>' is malformed: …" when libhdf5 crashes or hangs reading it.
// With `names` (absolute paths the caller will look up, present or not) the child does what
// the caller will: looks each up prefix by prefix, and opens and reads what it finds (and
// every link of a group by name: a lookup walks the group's B-tree keys, which an iteration
// does not read). Without, it visits every object of the file.
void probe_hdf5_file_in_child(const std::string& path, const std::string& what,
                              std::span<const std::string> names = {});

// What the child does, for the probe program (problems/files/hdf5_probe_main.cpp) and the fork
// fallback: returns when libhdf5 returned, whatever it said, leaving the file open (the
// process must end with _exit: libhdf5 can loop closing what a malformed file left).
void probe_hdf5_file(const std::string& path, std::span<const std::string> names);

}  // namespace delassus
