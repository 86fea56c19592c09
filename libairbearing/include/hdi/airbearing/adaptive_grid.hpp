#pragma once
/// \file Adaptive grids for the steady air bearing (CML Air 8.01 manual 3.1.3.5.2, run.dat "Adaptive Grid" and
/// "Mesh Refinement" blocks): node density from the pressure (or geometry) gradient of a first solution, spread by
/// an exponentially decaying kernel, mapped to [1, Max/Min], multiplied in refinement bands, equidistributed, and
/// the grid lines snapped onto the step edges of the rails. The manual gives no formulas; the definitions used
/// here are those of docs/grids.md.
#include <cstddef>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::airbearing {

/// A mesh refinement region along one axis: the node density is multiplied by `amount` in [lower, upper].
struct RefinementBand {
  double lower = 0.0;   ///< lower bound [m], >= 0
  double upper = 0.0;   ///< upper bound [m], > lower and <= the slider length (x) or width (y)
  double amount = 1.0;  ///< density factor, > 0 (> 1 refines, < 1 coarsens)
};

/// Options of adapt_grid, named after the run.dat fields (defaults: the manual's sample run.dat and tfc3).
struct AdaptiveGridOptions {
  double difmax_x = 100.0;  ///< Max/Min: ratio of the largest to the smallest node density along x, >= 1 (1: uniform)
  double decay_x = 50.0;    ///< decay factor along x, >= 0: the kernel exp(-decay |x - x'| / L); larger is more abrupt
  double difmax_y = 40.0;   ///< the same along y, >= 1
  double decay_y = 50.0;    ///< the same along y (kernel scale W), >= 0
  int ipmax_x = 0;          ///< weight of a grid line x = const: 0 the maximum gradient over all y, 1 the average
  int ipmax_y = 0;          ///< weight of a grid line y = const: 0 maximum over all x, 1 average
  int adapt_mode_x = 1;     ///< iadaptmode_x: 1 adapt x to the pressure gradient, 0 to the geometry gradient along x
  int adapt_mode_y = 1;     ///< the same for y (run.dat has no such field: 1, the pressure gradient, as the reference)
  /// Pressure mode only: the line weight is the pressure-gradient weight scaled to a maximum of 1 plus this times
  /// the geometry-gradient weight scaled to a maximum of 1, >= 0. 0 is the manual's pure pressure weight; on tfc3
  /// that starves the oblique rail edges upstream of the trailing pad and gives loads worse than a uniform grid,
  /// while 1 gives the best loads of the variants measured (docs/grids.md).
  double geometry_weight_x = 1.0;
  double geometry_weight_y = 1.0;  ///< the same along y
  std::vector<RefinementBand> x_bands;  ///< mesh refinement regions along x [m]
  std::vector<RefinementBand> y_bands;  ///< mesh refinement regions along y [m]
  bool snap_to_rail_edges = true;       ///< move grid lines onto every axis-parallel rail edge
  /// x-normal edges (steps across the flow) get a control-volume face just upstream of them (snap_faces_to_edges)
  /// instead of a node on them; false: nodes, as on the y axis (docs/grids.md 4).
  bool snap_x_faces = true;
  /// y-normal edges (the pads' sides, along the flow) get a face just on their raised side (raised_sides) instead
  /// of a node on them; false: nodes.
  bool snap_y_faces = true;
  /// A snap is refused when it would leave an adjacent cell smaller than this fraction of its neighbour (or make a
  /// pair that was already below it worse); in (0, 1).
  double snap_min_cell_ratio = 0.3;
  /// No cell larger than this many times the uniform grid's (L / (n - 1)) before snapping: the density gets the
  /// floor (integral of the floored density) / (max_cell_factor L), which keeps every rail edge, pad and wall in
  /// reach of a few nodes whatever the weights elsewhere (floor_density; docs/grids.md 2). 0: no floor (the earlier
  /// behaviour: on model1 with difmax 60 it left 48 um cells over the leading pads, 27 uniform cells).
  double max_cell_factor = 3.0;
  /// Walls on axis-parallel rail edges that stand proud of their own rail (a rim shallower than the rail's top: a
  /// film minimum narrower than the cells elsewhere, which a face cannot represent; wall_zones): each such sloped
  /// profile segment across which the film changes by more than this fraction of itself gets cells of
  /// fraction * film / slope, at least 4 and at most 16 across the segment (the film at the segment's shallow end at
  /// the attitude adapt_grid is given; without one, 4 across). A 1 um rim standing 150 nm proud of a step rail
  /// chokes the flow onto it (docs/grids.md 7). 0: no zones (the behaviour before 2026-12-22).
  double wall_film_fraction = 0.5;
  /// The largest share of the nodes the wall zones may take, in (0, 1); when the zones would need more, every
  /// zone's cells grow by the same factor and check_wall_resolution reports the walls as under-resolved.
  double wall_node_share = 0.4;
  /// Lists every problem (empty when valid) for a slider of the given length and width [m].
  std::vector<std::string> validate(double length, double width) const;
};

/// Node density on the sample points s (increasing, at least 2) from raw weights at those points (>= 0):
/// the weights smoothed by the normalized kernel exp(-decay |s - s'| / (s_back - s_front)) (control-volume
/// quadrature), mapped linearly onto [1, difmax] (minimum to 1, maximum to difmax; all 1 when the smoothed
/// weights are uniform), then multiplied by each band's amount at the points inside the band (bounds inclusive).
/// Throws ConfigError on invalid arguments.
std::vector<double> density_from_weights(const std::vector<double>& s, const std::vector<double>& weights,
                                         double difmax, double decay, const std::vector<RefinementBand>& bands = {});

/// The density raised to a floor f = (integral of max(w, f)) / (factor (s_back - s_front)), so that equidistributed
/// cells are at most about `factor` times the uniform grid's: the fixed point is unique for factor > 1 (found by
/// bisection to 1e-12 relative), integrals by the trapezoid rule on the sample points (the density is linear between
/// them). factor <= 0 returns w unchanged; 0 < factor <= 1 (a floor at or above the mean) gives the constant density.
std::vector<double> floor_density(const std::vector<double>& s, const std::vector<double>& w, double factor);

/// n nodes on [s_front, s_back] that equidistribute the density w (> 0 at the points s, linear in between):
/// node i satisfies integral from s_front to x_i of w = i / (n - 1) times the whole integral, solved exactly on
/// each linear piece. End nodes are exactly s_front and s_back; a constant density gives make_uniform_grid exactly.
core::Grid1D equidistribute(const std::vector<double>& s, const std::vector<double>& w, std::size_t n);

/// Moves grid nodes onto edge coordinates: for each edge strictly inside the grid (closest candidates first) the
/// nearest node, which then lies within half of the cell containing the edge, moves onto it unless it is an end
/// node, is already on another edge, or the move would leave an adjacent cell below min_cell_ratio of its neighbour
/// (or lower the ratio of a pair already below it). The grid stays strictly increasing.
core::Grid1D snap_to_edges(const core::Grid1D& grid, const std::vector<double>& edges, double min_cell_ratio = 0.3);

/// Moves pairs of neighbouring nodes so that a control-volume face (their midpoint) lies just beside each edge, at
/// e + side * offset_fraction * h' (h' the pair's new spacing). Side -1, the default when `sides` is empty, puts
/// the face below the edge: upstream along x, where the disk brings the film from. For each edge strictly inside
/// the grid (those whose containing cell's midpoint is closest first) the two nodes of the cell holding it shift
/// together by less than half a cell; when one of them is an end node or already placed for another edge, only the
/// other moves (the cell's width changes). A move is refused when it would leave an adjacent cell below
/// min_cell_ratio of its neighbour (or lower the ratio of a pair already below it). The face then takes the film of
/// that side entirely, and the node on that side keeps its control volume there; with a node on the step instead,
/// half of its control volume lies on the far side (docs/grids.md 4). The grid stays strictly increasing. Throws
/// ConfigError for a ratio outside (0, 1), an offset outside [0, 0.5), or sides of the wrong size or value.
core::Grid1D snap_faces_to_edges(const core::Grid1D& grid, const std::vector<double>& edges,
                                 double min_cell_ratio = 0.3, double offset_fraction = 1e-3,
                                 const std::vector<int>& sides = {});

/// For each edge coordinate along an axis (0: x values, 1: y values), the side on which the surface is raised
/// (nearer the disk): -1 below, +1 above, from the offset just either side summed across the slider.
std::vector<int> raised_sides(const SliderGeometry& slider, int axis, const std::vector<double>& edges);

/// Coordinates of the step lines of the slider along one axis (0: x values of rail edges parallel to y, and the
/// taper start; 1: y values of rail edges parallel to x), sorted, merged within 1e-9 of the slider size, strictly
/// inside the slider. An edge counts as parallel when its direction is within 1e-6 rad of the axis.
std::vector<double> rail_edge_coordinates(const SliderGeometry& slider, int axis);

/// One sloped segment of a wall on an axis-parallel rail edge, along the axis normal to the edge, and the largest
/// cell that resolves it.
struct WallZone {
  double lower = 0.0, upper = 0.0;  ///< the segment's extent [m] along the axis
  double max_cell = 0.0;            ///< the largest cell there [m]
  double edge = 0.0;                ///< the rail edge's coordinate [m]
};

/// Zones of the walls on the visible axis-parallel rail edges (axis 0: edges parallel to y, zones along x): one per
/// sloped profile segment shallower than its rail's top whose film changes by more than `fraction` across it
/// (AdaptiveGridOptions::wall_film_fraction; the film from `attitude` when given, the smallest of the spacings at
/// the segment's two ends at three points along the edge), clipped to the slider, sorted by lower bound.
/// fraction <= 0 gives none.
/// With an attitude and reference_cell > 0 (the uniform cell of the grid being made), a segment whose resistance to
/// flow across it, counted as extra length of the rail top's film (integral of (h_top / h)^3 minus its length), is
/// below a quarter of that cell gets no zone.
std::vector<WallZone> wall_zones(const SliderGeometry& slider, int axis, double fraction,
                                 const Attitude* attitude = nullptr, double reference_cell = 0);

/// How well a grid resolves the wall zones: each zone's largest cell against its max_cell.
struct WallResolution {
  std::size_t zones = 0;        ///< wall zones on both axes
  std::size_t unresolved = 0;   ///< zones whose largest cell exceeds max_cell by more than the slack
  double worst_ratio = 0.0;     ///< largest (largest cell / max_cell) over all zones
  double worst_edge = 0.0;      ///< that zone's edge [m]
  int worst_axis = 0;           ///< that zone's axis (0 x, 1 y)
  double worst_cell = 0.0, worst_max_cell = 0.0;  ///< that zone's largest cell and max_cell [m]
  /// One sentence for result files ("" when every zone is resolved).
  std::string note() const;
};

/// Checks a grid (any: uniform, adapted, read from x.dat / y.dat) against the wall zones of `slider` at `attitude`;
/// a zone counts as unresolved when its largest cell exceeds max_cell * slack (slack 2: the adapted grid meets
/// max_cell only up to the share of nodes the zones may take and the trapezoid rule of the equidistribution).
WallResolution check_wall_resolution(const core::Grid2D& grid, const SliderGeometry& slider, double fraction,
                                     const Attitude* attitude, double slack = 2.0);

/// A new grid of nx_new by ny_new nodes adapted to a first solution on `grid`: P holds p / pa at the nodes of
/// `grid` (index i + nx j, x fastest as core::Field2D), which must span the slider [0, L] x [0, W] in metres.
/// P may be empty when both axes adapt to the geometry. A uniform P (no gradient) gives uniform lines along a
/// pressure-mode axis (then refined in bands and snapped). Throws ConfigError for invalid options or inputs.
/// `attitude` (may be null): the attitude P was solved at, for the films of the wall zones.
core::Grid2D adapt_grid(const core::Grid2D& grid, const std::vector<double>& P, std::size_t nx_new,
                        std::size_t ny_new, const SliderGeometry& slider, const AdaptiveGridOptions& options = {},
                        const Attitude* attitude = nullptr);

}  // namespace hdi::airbearing
