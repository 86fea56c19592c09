#include "field_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/fortran_format.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/units.hpp"

namespace hdi::simulation::detail {
namespace fs = std::filesystem;
using namespace airbearing;

namespace {
// A matrix of nx x ny values, row j on line j, as the reference writes it (E23.15).
void write_matrix(const std::string& name, std::size_t nx, std::size_t ny, const std::vector<double>& v, double scale,
                  std::vector<std::string>& written) {
  core::Field2D f(nx, ny);
  for (std::size_t k = 0; k < v.size(); ++k) f.values()[k] = v[k] * scale;
  core::write_matrix_file(name, f);
  written.push_back(name);
}
std::string numbered(const fs::path& out, const char* stem, int index) {
  return (out / fmt::format("{}{:02d}.dat", stem, index)).string();
}
}  // namespace

void write_grid_files(const fs::path& out, const SurfaceModel& surface, const core::Grid2D& grid, double length,
                      std::vector<std::string>& written) {
  core::write_grid_file((out / "x.dat").string(), grid.x, length);
  core::write_grid_file((out / "y.dat").string(), grid.y, length);
  // the reference's geom.dat holds the surface's height over the reference plane: minus our recess offset g
  core::write_matrix_file((out / "geom.dat").string(), sample_offset(surface, grid), -1.0);
  for (const char* f : {"x.dat", "y.dat", "geom.dat"}) written.push_back((out / f).string());
}

void write_pressure_files(const fs::path& out, const SurfaceModel& surface, const SliderGeometry& g,
                          const RunFields& r, bool save, std::vector<std::string>& written) {
  const auto& grid = *r.grid;
  {
    PressureSvgOptions so;
    so.title = r.title;
    const auto name = (out / fmt::format("press{:02d}.svg", r.index)).string();
    auto f = fmt::output_file(name);
    f.print("{}", pressure_svg(g, grid, *r.pressure, so));
    f.close();
    written.push_back(name);
  }
  // the run's grid, for every run (the manual: "grid files for each radial position"); the reference writes it
  // twice, as xNN.dat (the manual's name) and xxNN.dat
  for (const char* stem : {"x", "y", "xx", "yy"}) {
    const auto name = numbered(out, stem, r.index);
    core::write_grid_file(name, stem[0] == 'x' ? grid.x : grid.y, g.length);
    written.push_back(name);
  }
  if (!save) return;
  std::vector<double> gauge(*r.pressure);
  for (double& p : gauge) p -= 1.0;  // (p - pa) / pa, as the manual's pressure plot and the reference's file
  write_matrix(numbered(out, "press", r.index), grid.nx(), grid.ny(), gauge, 1.0, written);
  // the spacing at every node: x / L, y [m] and h [nm] in G18.12, x fastest (the reference's columns)
  const auto name = numbered(out, "FHSpacingGrid", r.index);
  try {
    auto f = fmt::output_file(name);
    for (std::size_t j = 0; j < grid.ny(); ++j)
      for (std::size_t i = 0; i < grid.nx(); ++i) {
        const double x = grid.x[i], y = grid.y[j];
        f.print("{}{}{}\n", core::fortran_g(x / g.length, 18, 12), core::fortran_g(y, 18, 12),
                core::fortran_g(surface.spacing(r.attitude, x, y) * 1e9, 18, 12));
      }
  } catch (const std::system_error& e) {
    throw InputError(name, 0, "", fmt::format("cannot write the file: {}", e.what()));
  }
  written.push_back(name);
}

void write_contact_files(const fs::path& out, const RunFields& r, const ContactEvaluation* contact, bool asperity,
                         bool surface_forces, std::vector<std::string>& written) {
  const std::size_t nx = r.grid->nx(), ny = r.grid->ny();
  auto write = [&](const char* stem, const core::Field2D& f, double scale) {
    const auto name = numbered(out, stem, r.index);
    core::write_matrix_file(name, f, scale);
    written.push_back(name);
  };
  // kgf/m^2 (the manual's kg/(m*m)), pressNN.dat's layout; zero when the model is off
  if (asperity && contact) write("cprss", contact->contact_pressure, 1.0 / units::kg_force);
  else write("cprss", core::Field2D(nx, ny), 1.0);
  if (surface_forces && contact) write("imf", contact->imf_pressure, 1.0 / units::kg_force);
  else write("imf", core::Field2D(nx, ny), 1.0);
}

void write_flow_files(const fs::path& out, double length, const RunFields& r, const FilmShear& s, bool save,
                      bool shear_files, std::vector<std::string>& written) {
  const std::size_t nx = r.grid->nx(), ny = r.grid->ny();
  if (save) {
    // The stream function psi of the mass flow at the control-volume corners (xm[a], ym[b]): zero at the first,
    // psi(a, b) - psi(a, b - 1) the flow along +x through the face between them, psi(a, b) - psi(a - 1, b) minus
    // the flow along +y; in the reference's unit (FilmShear::flow_unit). A field of (nx - 1) x (ny - 1).
    std::vector<double> psi((nx - 1) * (ny - 1));
    for (std::size_t a = 1; a + 1 < nx; ++a) psi[a] = psi[a - 1] - s.north_flow[a];
    for (std::size_t b = 1; b + 1 < ny; ++b)
      for (std::size_t a = 0; a + 1 < nx; ++a)
        psi[a + (nx - 1) * b] = psi[a + (nx - 1) * (b - 1)] + s.east_flow[a + (nx - 1) * b];
    write_matrix(numbered(out, "mflow", r.index), nx - 1, ny - 1, psi, 1.0 / r.flow_unit, written);
    // xm.dat / ym.dat hold the last run's cell corners, the midpoints between nodes (as x.dat / y.dat its nodes),
    // and xmNN.dat / ymNN.dat the run's, like xNN.dat / yNN.dat.
    for (int axis = 0; axis < 2; ++axis) {
      const auto& nodes = (axis == 0 ? r.grid->x : r.grid->y).nodes();
      std::vector<double> mid(nodes.size() - 1);
      for (std::size_t k = 0; k + 1 < nodes.size(); ++k) mid[k] = 0.5 * (nodes[k] + nodes[k + 1]);
      const core::Grid1D centres(mid);
      const std::vector<std::string> names{(out / (axis == 0 ? "xm.dat" : "ym.dat")).string(),
                                           numbered(out, axis == 0 ? "xm" : "ym", r.index)};
      for (const auto& name : names) {
        core::write_grid_file(name, centres, length);
        if (std::find(written.begin(), written.end(), name) == written.end()) written.push_back(name);
      }
    }
  }
  if (shear_files) {
    constexpr double atm = 101325.0;  // the files' unit
    write_matrix(numbered(out, "CShearX", r.index), nx - 1, ny, s.couette_x, 1.0 / atm, written);
    write_matrix(numbered(out, "PShearX", r.index), nx - 1, ny, s.poiseuille_x, 1.0 / atm, written);
    write_matrix(numbered(out, "CShearY", r.index), nx, ny - 1, s.couette_y, 1.0 / atm, written);
    write_matrix(numbered(out, "PShearY", r.index), nx, ny - 1, s.poiseuille_y, 1.0 / atm, written);
  }
}

}  // namespace hdi::simulation::detail
