#pragma once
/// \file The geometry job of the facade: read a rail.dat, summarize it, write geom.dat, x.dat, y.dat and a picture.
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/simulation/provenance.hpp"

namespace hdi::simulation {

/// What to do.
struct GeometryJobOptions {
  std::string rail_path;                ///< the rail.dat to read
  airbearing::RailReadOptions read;     ///< slider size for quick300 files
  std::string output_dir = ".";         ///< where the files go
  std::size_t nx = 0, ny = 0;           ///< grid of geom.dat (0: 193 x 193, the tfc3 default)
  bool write_files = true;              ///< write geom.dat, x.dat, y.dat, rails.svg
  std::string convert_layout;           ///< if set ("quick300", "quick400", "cml7"): also write rail_<layout>.dat
  /// The process's command line, argv[0] first, for provenance.json (empty: a library call).
  std::vector<std::string> command_line;
};

/// One recess level of the summary.
struct LevelSummary {
  std::string label;
  double recess = 0;  ///< [m]
  double area = 0;    ///< [m^2]
};

/// What was found and written.
struct GeometryJobResult {
  airbearing::RailFile file;
  std::vector<LevelSummary> levels;
  std::vector<double> poi_offset;       ///< surface offset g at each point of interest [m]
  std::size_t pieces = 0;               ///< trapezoids of the exact decomposition
  double mean_offset = 0;               ///< slider-averaged g [m] (exact integral / area)
  std::vector<std::string> written;     ///< files written
  Provenance provenance;                ///< where the files came from (also in provenance.json beside them)
  /// A human-readable report of all of the above.
  std::string report() const;
};

/// Runs the job. Throws InputError / ConfigError with a message naming file, line and field.
GeometryJobResult run_geometry_job(const GeometryJobOptions& options);

}  // namespace hdi::simulation
