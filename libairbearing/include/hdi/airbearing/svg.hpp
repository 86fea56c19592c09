#pragma once
/// \file SVG pictures of a slider: the pieces shared by the rail picture (rails_svg in geometry_grid.hpp) and the
/// pressure picture. Frame: leading edge (x = 0) on the left, inner edge (y = 0) at the bottom.
#include <cstddef>
#include <functional>
#include <span>
#include <string>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::airbearing {

/// Where a slider sits in a picture: (0, W) at (left, top), `ppm` picture units per metre.
struct SvgFrame {
  double left = 40, top = 40;  ///< picture position of the slider corner (x, y) = (0, W), the top left
  double ppm = 0;              ///< picture units per metre, > 0
  double width = 0;            ///< slider width W [m]
  double X(double x) const { return left + x * ppm; }            ///< picture x of slider x [m]
  double Y(double y) const { return top + (width - y) * ppm; }   ///< picture y of slider y [m]
};

/// One `<polygon class="rail-outline">` per rail, in rail order, each with a `<title>` naming the rail, its kind and
/// recess. `fill(k)` gives rail k's fill colour (an empty function: no fill).
std::string rail_outlines_svg(const SliderGeometry& slider, const SvgFrame& frame,
                              const std::function<std::string(std::size_t)>& fill, const std::string& stroke,
                              double stroke_width);

/// Options of pressure_svg.
struct PressureSvgOptions {
  double pixels_per_metre = 0.0;  ///< picture scale; 0: 900 px across the slider length
  /// Largest raster side [px]. The raster has 2 pixels per smallest node spacing (so a uniform grid's control
  /// volumes are whole pixels) up to this; control volumes narrower than L / max_raster may be skipped.
  std::size_t max_raster = 1600;
  std::string title;  ///< a line above the picture (escaped for XML)
};

/// Number of palette entries for negative (p - pa) / pa: indices [0, pressure_negative_levels) from the most
/// negative (darkest red) to just below ambient; indices [pressure_negative_levels, 256) are viridis from
/// ambient to the peak (index 255).
inline constexpr std::size_t pressure_negative_levels = 48;

/// A picture of (p - pa) / pa over the slider: the field P = p / pa at the grid nodes (storage i + nx j, the grid
/// covering the slider) drawn per node-centred control volume as an embedded indexed PNG (linear viridis scale from
/// 0 to the peak, a red scale below ambient), the rail outlines, axes in mm, a colour bar with labelled values and
/// a marker at the peak. Throws ConfigError when P does not match the grid.
std::string pressure_svg(const SliderGeometry& slider, const core::Grid2D& grid, std::span<const double> P,
                         const PressureSvgOptions& options = {});

}  // namespace hdi::airbearing
