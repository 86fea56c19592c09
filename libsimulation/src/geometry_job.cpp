#include "hdi/simulation/geometry_job.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;

namespace {
void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  out.flush();
  if (!out) throw InputError(path, 0, "", "write failed");
}
}  // namespace

GeometryJobResult run_geometry_job(const GeometryJobOptions& opt) {
  GeometryJobResult res;
  res.provenance = Provenance::start("geometry", opt.command_line, 0);
  res.file = airbearing::read_rail_file(opt.rail_path, opt.read);
  res.provenance.add_input("rail", opt.rail_path);
  const auto& g = res.file.geometry;
  airbearing::SurfaceModel surface(g);
  res.pieces = surface.piece_count();
  for (const auto& l : surface.level_areas()) res.levels.push_back({l.label, l.recess, l.area});
  for (const auto& p : g.points_of_interest) res.poi_offset.push_back(surface.offset(p.x, p.y));
  res.mean_offset = surface.cell_moments({0, g.length, 0, g.width}).mean_g(1);
  if (!opt.write_files) return res;

  std::error_code ec;
  fs::create_directories(opt.output_dir, ec);
  if (ec) throw InputError(opt.output_dir, 0, "", fmt::format("cannot create the output folder: {}", ec.message()));
  const std::size_t nx = opt.nx ? opt.nx : 193, ny = opt.ny ? opt.ny : 193;
  res.provenance.nx = nx, res.provenance.ny = ny;
  res.provenance.grid = fmt::format("{} x {} (uniform, geom.dat)", nx, ny);
  core::Grid2D grid{core::make_uniform_grid(0, g.length, nx), core::make_uniform_grid(0, g.width, ny)};
  auto path = [&](const char* name) { return (fs::path(opt.output_dir) / name).string(); };
  core::write_grid_file(path("x.dat"), grid.x, g.length);
  res.written.push_back(path("x.dat"));
  core::write_grid_file(path("y.dat"), grid.y, g.length);
  res.written.push_back(path("y.dat"));
  // the reference's geom.dat holds the surface's height: minus the recess offset g (docs/formats.md)
  core::write_matrix_file(path("geom.dat"), airbearing::sample_offset(surface, grid), -1.0);
  res.written.push_back(path("geom.dat"));
  write_text(path("rails.svg"), airbearing::rails_svg(surface));
  res.written.push_back(path("rails.svg"));
  if (!opt.convert_layout.empty()) {
    auto layout = airbearing::rail_layout_from_string(opt.convert_layout);
    std::string name = fmt::format("rail_{}.dat", airbearing::to_string(layout));
    airbearing::write_rail_file(path(name.c_str()), g, layout,
                                layout == res.file.layout ? res.file.header1 : std::string(),
                                layout == res.file.layout ? res.file.header2 : std::string());
    res.written.push_back(path(name.c_str()));
  }
  res.provenance.finish();
  res.provenance.outputs = res.written;
  res.provenance.outputs.push_back(path("provenance.json"));
  res.written.push_back(write_provenance(opt.output_dir, res.provenance));
  return res;
}

std::string GeometryJobResult::report() const {
  const auto& g = file.geometry;
  std::string s;
  s += fmt::format("layout            {}{}\n", airbearing::to_string(file.layout),
                   file.header1.empty() ? "" : fmt::format("  ({})", file.header1));
  s += fmt::format("slider            {:.4f} x {:.4f} x {:.4f} mm (length x width x thickness)\n", g.length * 1e3,
                   g.width * 1e3, g.thickness * 1e3);
  std::size_t steps = 0, ramps = 0;
  for (const auto& r : g.rails) (r.kind == airbearing::RailKind::Step ? steps : ramps)++;
  s += fmt::format("rails             {} ({} step, {} ramp)\n", g.rails.size(), steps, ramps);
  s += fmt::format("wall profiles     {}\n", g.wall_profiles.size());
  for (std::size_t k = 0; k < g.wall_profiles.size(); ++k) {
    const auto& w = g.wall_profiles[k];
    s += fmt::format("  profile {}: {} points, {:.3f} .. {:.3f} um from the edge, recess {:.2f} .. {:.2f} nm\n", k + 1,
                     w.distance.size(), w.distance.front() * 1e6, w.distance.back() * 1e6, w.recess.front() * 1e9,
                     w.recess.back() * 1e9);
  }
  s += fmt::format("base recess       {:.2f} nm\n", g.base_recess * 1e9);
  s += fmt::format("taper             length {:.3f} um, angle {:.2f} urad\n", g.taper_length * 1e6, g.taper_angle * 1e6);
  s += fmt::format("crown/camber/twist {:.3f} / {:.3f} / {:.3f} nm\n", g.crown * 1e9, g.camber * 1e9, g.twist * 1e9);
  s += "area by recess level (visible, nominal edges):\n";
  double total = 0;
  for (const auto& l : levels) {
    s += fmt::format("  {:>10.2f} nm  {:10.6f} mm2  {:6.2f} %   {}\n", l.recess * 1e9, l.area * 1e6,
                     100 * l.area / (g.length * g.width), l.label);
    total += l.area;
  }
  s += fmt::format("  total             {:10.6f} mm2 (slider {:.6f} mm2)\n", total * 1e6, g.length * g.width * 1e6);
  s += fmt::format("mean surface offset {:.3f} nm (exact integral over the slider)\n", mean_offset * 1e9);
  s += fmt::format("points of interest {}\n", g.points_of_interest.size());
  for (std::size_t i = 0; i < g.points_of_interest.size(); ++i)
    s += fmt::format("  {:3d}  x {:9.4f} mm  y {:9.4f} mm  surface offset {:9.3f} nm\n", i + 1,
                     g.points_of_interest[i].x * 1e3, g.points_of_interest[i].y * 1e3, poi_offset[i] * 1e9);
  s += fmt::format("exact decomposition: {} pieces\n", pieces);
  for (const auto& w : file.warnings) s += fmt::format("warning: {}\n", w);
  for (const auto& f : written) s += fmt::format("wrote {}\n", f);
  return s;
}

}  // namespace hdi::simulation
