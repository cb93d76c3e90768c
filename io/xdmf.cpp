#include "io/xdmf.hpp"

#include <cstdio>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "io/text_file.hpp"

namespace wetbed::io {

namespace {

std::string data_item(const std::string& h5_name, const XdmfArray& a, std::size_t frame, std::size_t frames,
                      std::size_t n) {
  const std::string type =
      a.integer ? "NumberType=\"Int\" Precision=\"4\"" : "NumberType=\"Float\" Precision=\"8\"";
  const std::string comp = a.components > 1 ? fmt::format(" {}", a.components) : "";
  if (!a.per_frame)
    return fmt::format("<DataItem Dimensions=\"{}{}\" {} Format=\"HDF\">{}:{}</DataItem>", n, comp, type,
                       h5_name, a.dataset);
  const std::string start = a.components > 1 ? fmt::format("{} 0 0", frame) : fmt::format("{} 0", frame);
  const std::string stride = a.components > 1 ? "1 1 1" : "1 1";
  const std::string count =
      a.components > 1 ? fmt::format("1 {} {}", n, a.components) : fmt::format("1 {}", n);
  const int rank = a.components > 1 ? 3 : 2;
  return fmt::format(
      "<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}{}\" Type=\"HyperSlab\">\n"
      "          <DataItem Dimensions=\"3 {}\" Format=\"XML\">{} {} {}</DataItem>\n"
      "          <DataItem Dimensions=\"{} {}{}\" {} Format=\"HDF\">{}:{}</DataItem>\n"
      "        </DataItem>",
      n, comp, rank, start, stride, count, frames, n, comp, type, h5_name, a.dataset);
}

}  // namespace

void write_particle_xdmf(const std::string& path, const std::string& h5_name, std::size_t n,
                         const std::vector<double>& frame_times, const std::vector<XdmfArray>& arrays) {
  std::ostringstream out;
  {
    const std::size_t frames = frame_times.size();
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
           "<Xdmf Version=\"2.0\">\n  <Domain>\n"
           "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const XdmfArray geometry{"position", "/snapshots/position", 3, true, false};
    for (std::size_t f = 0; f < frames; ++f) {
      out << fmt::format("    <Grid Name=\"frame{}\" GridType=\"Uniform\">\n", f)
          << fmt::format("      <Time Value=\"{:.9g}\"/>\n", frame_times[f])
          << fmt::format(
                 "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                 "NodesPerElement=\"1\"/>\n",
                 n)
          << "      <Geometry GeometryType=\"XYZ\">\n        " << data_item(h5_name, geometry, f, frames, n)
          << "\n      </Geometry>\n";
      for (const XdmfArray& a : arrays)
        out << fmt::format("      <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n        ",
                           a.name, a.components > 1 ? "Vector" : "Scalar")
            << data_item(h5_name, a, f, frames, n) << "\n      </Attribute>\n";
      out << "    </Grid>\n";
    }
    out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  }
  write_text_file(path, out.str());
}

void write_gas_xdmf(const std::string& path, const std::string& h5_name, const std::array<int, 3>& cells,
                    const std::array<double, 3>& spacing, const std::vector<double>& frame_times) {
  std::ostringstream out;
  {
    const std::size_t frames = frame_times.size();
    const std::string dims = fmt::format("{} {} {}", cells[2], cells[1], cells[0]);
    auto slab = [&](std::size_t f, const char* name, int comp) {
      const std::string c = comp > 1 ? " 3" : "";
      const int rank = comp > 1 ? 5 : 4;
      const std::string start = comp > 1 ? fmt::format("{} 0 0 0 0", f) : fmt::format("{} 0 0 0", f);
      const std::string stride = comp > 1 ? "1 1 1 1 1" : "1 1 1 1";
      const std::string count = fmt::format("1 {}{}", dims, c);
      return fmt::format(
          "<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}{}\" Type=\"HyperSlab\">\n"
          "          <DataItem Dimensions=\"3 {}\" Format=\"XML\">{} {} {}</DataItem>\n"
          "          <DataItem Dimensions=\"{} {}{}\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"HDF\">{}:/snapshots/gas/{}</DataItem>\n        </DataItem>",
          dims, c, rank, start, stride, count, frames, dims, c, h5_name, name);
    };
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
           "<Xdmf Version=\"2.0\">\n  <Domain>\n"
           "    <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t f = 0; f < frames; ++f) {
      out << fmt::format("    <Grid Name=\"gas{}\" GridType=\"Uniform\">\n", f)
          << fmt::format("      <Time Value=\"{:.9g}\"/>\n", frame_times[f])
          << fmt::format("      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                         cells[2] + 1, cells[1] + 1, cells[0] + 1)
          << "      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
          << "        <DataItem Dimensions=\"3\" Format=\"XML\">0 0 0</DataItem>\n"
          << fmt::format(
                 "        <DataItem Dimensions=\"3\" Format=\"XML\">{:.9g} {:.9g} {:.9g}</DataItem>\n",
                 spacing[2], spacing[1], spacing[0])
          << "      </Geometry>\n";
      for (const auto& [name, comp] :
           {std::pair<const char*, int>{"void_fraction", 1}, {"pressure", 1}, {"velocity", 3}})
        out << fmt::format("      <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Cell\">\n        ",
                           name, comp > 1 ? "Vector" : "Scalar")
            << slab(f, name, comp) << "\n      </Attribute>\n";
      out << "    </Grid>\n";
    }
    out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  }
  write_text_file(path, out.str());
}

}  // namespace wetbed::io
