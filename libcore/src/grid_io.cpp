#include "hdi/core/grid_io.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <cmath>

#include "hdi/core/error.hpp"
#include "hdi/core/fortran_format.hpp"
#include "hdi/core/text_reader.hpp"

#include <limits>

namespace hdi::core {

Grid1D read_grid_file(const std::string& path, double length) {
  auto reader = TextReader::from_file(path);
  std::vector<double> nodes;
  int first_line = 0;
  while (!reader.at_end()) {
    auto values = reader.read_real_line(fmt::format("node {}", nodes.size() + 1));
    if (first_line == 0) first_line = reader.line_number();
    for (double v : values) nodes.push_back(v * length);
  }
  if (nodes.size() < 2) throw InputError(path, reader.line_number(), "nodes", "expected at least 2 grid nodes");
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (!(nodes[i] > nodes[i - 1]))
      throw InputError(path, 0, fmt::format("node {}", i + 1),
                       fmt::format("grid nodes must increase strictly ({:g} after {:g})", nodes[i] / length,
                                   nodes[i - 1] / length));
  return Grid1D(std::move(nodes));
}

void write_grid_file(const std::string& path, const Grid1D& grid, double length) {
  try {
    auto out = fmt::output_file(path);
    for (std::size_t i = 0; i < grid.size(); ++i) out.print("{}", fortran_e(grid[i] / length, 23, 15));
    out.print("\n");
  } catch (const std::system_error& e) {
    throw InputError(path, 0, "", fmt::format("cannot write the file: {}", e.what()));
  }
}

void write_matrix_file(const std::string& path, const Field2D& field, double scale) {
  try {
    auto out = fmt::output_file(path);
    for (std::size_t j = 0; j < field.ny(); ++j) {
      for (std::size_t i = 0; i < field.nx(); ++i) {
        // below 1e-99 Ew.d needs a three-digit exponent without its E ("0.1-189"), which few readers take
        // (ours neither): such values are written as 0
        const double v = field(i, j) * scale;
        out.print("{}", fortran_e(std::abs(v) < 1e-99 ? 0.0 : v, 23, 15));
      }
      out.print("\n");
    }
  } catch (const std::system_error& e) {
    throw InputError(path, 0, "", fmt::format("cannot write the file: {}", e.what()));
  }
}

Field2D read_matrix_file(const std::string& path, std::size_t nx, std::size_t ny) {
  constexpr auto most = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (nx == 0 || ny == 0 || nx > most || ny > most || nx > (std::size_t{1} << 40) / ny)
    throw ConfigError(fmt::format("{}: a matrix of {} x {} values cannot be read (expected 1 to {} columns and rows, "
                                  "at most 2^40 values)", path, nx, ny, most));
  auto reader = TextReader::from_file(path);
  Field2D f(nx, ny);
  for (std::size_t j = 0; j < ny; ++j) {
    auto v = reader.read_reals(static_cast<int>(nx), [&](int i) { return fmt::format("row {} column {}", j + 1, i + 1); });
    for (std::size_t i = 0; i < nx; ++i) f(i, j) = v[i];
  }
  return f;
}

}  // namespace hdi::core
