#pragma once
/// \file Geometry data of a node-centred tensor grid: cell and face moments of every control volume, the
/// recess sampled at nodes (the reference's geom.dat), and the rail picture.
#include <string>
#include <vector>

#include "hdi/airbearing/surface.hpp"
#include "hdi/core/big_vector.hpp"
#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::airbearing {

/// Moments for every control volume of a node-centred grid. Control volume (i, j) spans the dual edges
/// (midpoints between nodes, clipped to the slider). East face (i, j), i < nx - 1: x = (x_i + x_{i+1})/2,
/// spanning control volume j in y. North face (i, j), j < ny - 1: y = (y_j + y_{j+1})/2, spanning i in x.
struct GridGeometry {
  core::Grid2D grid;
  // Large on fine grids (320 bytes a node: 47 MB at 385^2), hence on huge pages, filled in place by the threads
  // of build_grid_geometry (core/big_vector.hpp).
  core::BigBuffer<CellMoments> cells;  ///< index i + nx j
  core::BigBuffer<FaceMoments> east;   ///< index i + (nx - 1) j
  core::BigBuffer<FaceMoments> north;  ///< index i + nx j
  const CellMoments& cell(std::size_t i, std::size_t j) const { return cells[i + grid.nx() * j]; }
};

/// What is wrong with a grid meant to cover a slider of length x width exactly, in metres (empty if nothing):
/// at least 2 x 2 nodes, from 0 to the length and the width (to 1e-9 of the larger).
std::string grid_coverage_problem(const core::Grid2D& grid, double length, double width);

/// Computes every cell and face moment of the grid (the grid must cover the slider exactly), on `threads` threads
/// (0: OpenMP's count, all cores unless OMP_NUM_THREADS says less); the moments do not depend on the count.
GridGeometry build_grid_geometry(const SurfaceModel& surface, const core::Grid2D& grid, int threads = 0);

/// The surface offset g at every node [m] (what geom.dat holds, see docs/formats.md).
core::Field2D sample_offset(const SurfaceModel& surface, const core::Grid2D& grid);

/// An SVG picture of the rails (later rails drawn over earlier ones, coloured by recess), walls, and the
/// points of interest; leading edge on the left, inner edge at the bottom.
std::string rails_svg(const SurfaceModel& surface, double pixels_per_metre = 0.0);

}  // namespace hdi::airbearing
