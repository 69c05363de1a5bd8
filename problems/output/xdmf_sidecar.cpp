#include "problems/output/xdmf_sidecar.hpp"

#include "problems/files/atomic_write.hpp"
#include "problems/files/hdf5_file.hpp"
#include "solvers/error.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace delassus {

namespace {

struct SnapshotEntry {
  std::string name;  // NNNNNN
  double time = 0.0;
  hsize_t contactors = 0;
  // Per-contactor datasets besides the centres: name and whether it holds integers.
  std::vector<std::pair<std::string, bool>> fields;
};

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names) < 0)
    throw Error("XDMF sidecar: cannot list the members of a snapshot group");
  return names;
}

// The first dimension of a dataset and whether its type is integer; rank in `rank`.
hsize_t first_extent(hid_t group, const std::string& name, int* rank, bool* integer) {
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
  if (!dataset) return 0;
  const Hdf5Handle space = hdf5_dataspace_handle(H5Dget_space(dataset.get()));
  const Hdf5Handle type = hdf5_datatype_handle(H5Dget_type(dataset.get()));
  hsize_t extent[2] = {0, 0};
  *rank = H5Sget_simple_extent_ndims(space.get());
  if (*rank < 1 || *rank > 2) return 0;
  H5Sget_simple_extent_dims(space.get(), extent, nullptr);
  *integer = H5Tget_class(type.get()) == H5T_INTEGER;
  return extent[0];
}

SnapshotEntry read_entry(hid_t snapshots, const std::string& name) {
  const Hdf5Handle group = hdf5_group_handle(H5Gopen2(snapshots, name.c_str(), H5P_DEFAULT));
  if (!group) throw Error("XDMF sidecar: cannot open snapshot " + name);
  SnapshotEntry entry;
  entry.name = name;
  const Hdf5Handle time = Hdf5Handle(H5Aopen(group.get(), "time", H5P_DEFAULT), H5Aclose);
  if (!time || H5Aread(time.get(), H5T_NATIVE_DOUBLE, &entry.time) < 0)
    throw Error("XDMF sidecar: snapshot " + name + " has no time attribute");
  int rank = 0;
  bool integer = false;
  entry.contactors = first_extent(group.get(), "contactor_centres", &rank, &integer);
  for (const std::string& member : member_names(group.get())) {
    if (member == "contactor_centres") continue;
    if (first_extent(group.get(), member, &rank, &integer) == entry.contactors && rank == 1 &&
        entry.contactors > 0)
      entry.fields.emplace_back(member, integer);
  }
  return entry;
}

}  // namespace

std::string xdmf_sidecar_path(const std::string& run_path) {
  std::filesystem::path path(run_path);
  path.replace_extension(".xdmf");
  return path.string();
}

std::string xdmf_of_run(hid_t file, const std::string& h5_name) {
  std::vector<SnapshotEntry> entries;
  if (H5Lexists(file, "/snapshots", H5P_DEFAULT) > 0) {
    const Hdf5Handle snapshots = hdf5_group_handle(H5Gopen2(file, "/snapshots", H5P_DEFAULT));
    if (!snapshots) throw Error("XDMF sidecar: cannot open /snapshots");
    for (const std::string& name : member_names(snapshots.get()))
      entries.push_back(read_entry(snapshots.get(), name));
  }
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotEntry& entry : entries) {
    if (entry.contactors == 0) continue;
    const std::string at = h5_name + ":/snapshots/" + entry.name + "/";
    xml << "   <Grid Name=\"step " << entry.name << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << entry.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << entry.contactors
        << "\"/>\n"
        << "    <Geometry GeometryType=\"XY\">\n"
        << "     <DataItem Dimensions=\"" << entry.contactors
        << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << at
        << "contactor_centres</DataItem>\n"
        << "    </Geometry>\n";
    for (const auto& [field, integer] : entry.fields)
      xml << "    <Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << entry.contactors << "\" NumberType=\""
          << (integer ? "Int" : "Float") << "\" Precision=\"8\" Format=\"HDF\">" << at << field
          << "</DataItem>\n"
          << "    </Attribute>\n";
    xml << "   </Grid>\n";
  }
  xml << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return xml.str();
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, "XDMF sidecar", [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error("cannot write XDMF sidecar '" + path + "'");
  });
}

}  // namespace delassus
