#pragma once
/// \file x.dat / y.dat grid files and whitespace matrices (pressNN.dat, geom.dat) of the CML codes.
#include <string>

#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::core {

/// Reads x.dat or y.dat: node coordinates normalized by the slider length, any number per line.
/// Returns the nodes in metres (multiplied by `length`). Throws InputError on bad content.
Grid1D read_grid_file(const std::string& path, double length);
/// Writes nodes normalized by `length`, on one line, as the reference does (Fortran E23.15 each).
void write_grid_file(const std::string& path, const Grid1D& grid, double length);

/// Writes a field as ny lines of nx values (line j holds y[j]), scaled by `scale`, in the reference's E23.15
/// (magnitudes below 1e-99 as 0).
void write_matrix_file(const std::string& path, const Field2D& field, double scale = 1.0);
/// Reads a matrix written by write_matrix_file (ny lines of nx values).
Field2D read_matrix_file(const std::string& path, std::size_t nx, std::size_t ny);

}  // namespace hdi::core
