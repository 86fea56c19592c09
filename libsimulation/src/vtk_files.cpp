#include "hdi/simulation/vtk_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hdi/core/error.hpp"

namespace hdi::simulation {
namespace {
// Base64 of raw bytes (RFC 4648, with padding), as VTK's "binary" inline format wants.
std::string base64(const unsigned char* data, std::size_t n) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t b0 = data[i], b1 = i + 1 < n ? data[i + 1] : 0u, b2 = i + 2 < n ? data[i + 2] : 0u;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < n ? table[(v >> 6) & 63] : '=';
    out += i + 2 < n ? table[v & 63] : '=';
  }
  return out;
}

// One DataArray of Float64 values: a UInt64 byte count, then the values, in one base64 block (VTK's header_type
// UInt64, little-endian as the file's byte_order says).
std::string data_array(const std::string& name, const std::vector<double>& v) {
  const std::uint64_t bytes = v.size() * sizeof(double);
  std::string raw(sizeof bytes + bytes, '\0');
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes) std::memcpy(raw.data() + sizeof bytes, v.data(), bytes);
  return fmt::format("        <DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"binary\">\n          {}\n        "
                     "</DataArray>\n",
                     name, v.size(), base64(reinterpret_cast<const unsigned char*>(raw.data()), raw.size()));
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw InputError(path, 0, "", "cannot write the file");
}
}  // namespace

void write_vtr(const std::string& path, const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<VtkField>& fields, double time) {
  const std::size_t nx = x.size(), ny = y.size();
  for (const auto& f : fields)
    if (!f.values || f.values->size() != nx * ny)
      throw ConfigError(fmt::format("VTK field {}: expected {} x {} = {} values, got {}", f.name, nx, ny, nx * ny,
                                    f.values ? f.values->size() : 0));
  const std::string extent = fmt::format("0 {} 0 {} 0 0", nx - 1, ny - 1);
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"1.0\" "
                  "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += fmt::format("  <RectilinearGrid WholeExtent=\"{}\">\n", extent);
  if (std::isfinite(time)) s += "    <FieldData>\n" + data_array("TimeValue", {time}) + "    </FieldData>\n";
  s += fmt::format("    <Piece Extent=\"{}\">\n      <PointData>\n", extent);
  for (const auto& f : fields) s += data_array(f.name, *f.values);
  s += "      </PointData>\n      <Coordinates>\n";
  s += data_array("x_m", x) + data_array("y_m", y) + data_array("z_m", {0.0});
  s += "      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n</VTKFile>\n";
  write_text(path, s);
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  for (const auto& [t, file] : steps)
    s += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", t, file);
  s += "  </Collection>\n</VTKFile>\n";
  write_text(path, s);
}

}  // namespace hdi::simulation
