#pragma once
// The XDMF sidecar of a run file (RUN.xdmf beside RUN.h5): the snapshots (/snapshots/NNNNNN) as
// a temporal collection of point clouds, one point per contactor at contactor_centres, with
// every per-contactor dataset of the snapshot as a point attribute (radius, phase, body, and a
// scene's fields such as the wear scene's contactor_adhesion). ParaView (XDMF reader) opens it;
// a "Glyph" filter scaled by contactor_radii draws the discs. The XML only points into RUN.h5
// (by its file name, so the two move together); it holds no data itself.

#include <hdf5.h>

#include <string>

namespace delassus {

// RUN.xdmf for RUN.h5 (the extension replaced; appended when there is none).
std::string xdmf_sidecar_path(const std::string& run_path);

// The XML of the sidecar for the open run file `file`, naming it `h5_name` in its data items.
// Throws Error if the snapshots cannot be read.
std::string xdmf_of_run(hid_t file, const std::string& h5_name);

// Writes `text` to `path` under a temporary name, then renames it
// (problems/files/atomic_write.hpp).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace delassus
