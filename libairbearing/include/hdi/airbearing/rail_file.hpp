#pragma once
/// \file rail.dat in the layouts of the CML tools: quick300 (normalized coordinates, recess-index table, one
/// wall profile per rail), quick400 / 4.x and CML 7 "RAIL.DAT 4.26" (metres, shared wall profiles per edge).
/// The formats are those of the CML Air 8.01 user manual 4.1.1 and the CML dynamic simulator 4.21 manual 3.3.
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"

namespace hdi::airbearing {

/// Which rail.dat layout a file uses (the body of quick400 and 4.26 files is the same; the header differs).
enum class RailLayout { Quick300, Quick400, Cml7 };
/// Name of a layout: "quick300", "quick400", "cml7".
const char* to_string(RailLayout layout);
/// Parses a layout name; throws ConfigError for an unknown one.
RailLayout rail_layout_from_string(const std::string& name);

/// What quick300 files do not store: the slider dimensions (their coordinates are normalized by the length).
struct RailReadOptions {
  double length = 0.0;     ///< slider length [m]; required for quick300 files, ignored otherwise
  double width = 0.0;      ///< slider width [m]; required for quick300 files
  double thickness = 0.0;  ///< slider thickness [m]; optional for quick300 files
};

/// A rail.dat file as read: the geometry plus what is needed to write it back the same way.
struct RailFile {
  SliderGeometry geometry;
  RailLayout layout = RailLayout::Cml7;
  std::string header1;  ///< first header line (quick400 / 4.x only)
  std::string header2;  ///< second header line (quick400 / 4.x only)
  std::vector<std::string> warnings;  ///< tolerated oddities (dropped closing points, ...)
};

/// Reads a rail.dat file, detecting the layout. Throws InputError naming file, line and field on bad input,
/// and for geometry that fails SliderGeometry::validate().
RailFile read_rail_file(const std::string& path, const RailReadOptions& options = {});
/// Parses rail.dat text already in memory; `name` appears in error messages.
RailFile parse_rail_file(const std::string& name, std::string text, const RailReadOptions& options = {});

/// Formats a geometry in a layout. Header lines default to the reference's when empty.
/// Throws ConfigError when the geometry cannot be expressed in the layout (quick300: a rail with different
/// wall profiles on its edges, or a ramp with walls).
std::string format_rail_file(const SliderGeometry& geometry, RailLayout layout, const std::string& header1 = {},
                             const std::string& header2 = {});
/// Writes format_rail_file() to a path; throws InputError if the file cannot be written.
void write_rail_file(const std::string& path, const SliderGeometry& geometry, RailLayout layout,
                     const std::string& header1 = {}, const std::string& header2 = {});

/// Formats a number as the CML tools write them ("1.5000E-006"), with as many digits as needed to read back
/// the same double (at least 4 decimals).
std::string format_cml_real(double value);

}  // namespace hdi::airbearing
