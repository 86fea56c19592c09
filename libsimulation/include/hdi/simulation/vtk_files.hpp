#pragma once
/// \file VTK XML files for ParaView (docs/python.md "ParaView"): a rectilinear grid (.vtr) holding fields at the
/// nodes of a slider grid, and a ParaView data collection (.pvd) that makes a time series of such files. The values
/// are written as Float64 in base64 ("binary" inline data), so they read back bit for bit.
#include <string>
#include <utility>
#include <vector>

namespace hdi::simulation {

/// One point-data array of a .vtr: a value per node (node (i, j) at i + nx j), SI units in its name.
struct VtkField {
  std::string name;                      ///< e.g. "pressure_Pa"
  const std::vector<double>* values = nullptr;  ///< nx * ny values
};

/// Writes a .vtr: the nodes x [m] (nx) by y [m] (ny) in the plane z = 0, with the fields as point data; `time` [s]
/// (when finite) goes into the file's field data as TimeValue. Throws InputError when the file cannot be written and
/// ConfigError for a field of the wrong size.
void write_vtr(const std::string& path, const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<VtkField>& fields, double time);

/// Writes a .pvd collection: (time [s], file name relative to the .pvd) per step. Throws InputError when the file
/// cannot be written.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps);

}  // namespace hdi::simulation
