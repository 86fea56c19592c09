#pragma once
/// \file Readers of the disk topography files of the dynamic simulator: a#.dat / w#.dat cross-sections and
/// wave.def track profiles (1-D two columns, or the 2-D nfx x nfy table of CML Air 8.01 manual 3.2.3.7.1.5).
/// All use hdi::core::TextReader; errors are InputError naming file, line and field.
#include <string>

#include "hdi/core/units.hpp"
#include "hdi/disk/disk_surface.hpp"
#include "hdi/disk/topography.hpp"

namespace hdi::disk {

/// Reads a#.dat / w#.dat: the number of points n (>= 2), then n records "radius height" [m]
/// (dynamic manual 3.4). Radii must be >= 0 and increase strictly; no data may follow.
RadialProfile read_radial_profile(const std::string& path);

/// Profile number encoded in aamp / wamp for type 4 (1.0 -> 1); throws ConfigError naming `field` unless
/// the value is a positive whole number.
int profile_number(double encoded, const std::string& field);

/// Path of profile file `number` in `folder`: prefix "a" (asperities) or "w" (waves), e.g. folder/a1.dat.
std::string profile_file_path(const std::string& folder, char prefix, int number);

/// Reads the 1-D wave.def: records "position [m] height [m]", nfx of them (nfx = 0: every record of the
/// file); at least 2, positions increasing strictly.
TrackProfile read_track_profile(const std::string& path, int nfx = 0);

/// Reads the 2-D wave.def: for i = 1..nfx the values x(i) h(i,1) .. h(i,nfy), then y(1) .. y(nfy), read
/// list-directed as one stream; x: track position [m], y: disk radius [m], h in `height_unit` (the manual
/// gives nm).
TrackProfile read_track_profile_2d(const std::string& path, int nfx, int nfy, double height_unit = units::nm);

}  // namespace hdi::disk
