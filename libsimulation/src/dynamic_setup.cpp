// What hdi dynamic and hdi lul share (dynamic_setup.hpp).
#include "dynamic_setup.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/core/grid_io.hpp"

namespace hdi::simulation::detail {
namespace fs = std::filesystem;
using namespace airbearing;

// The case file a path names: a folder's dynamics.def, or the path itself.
std::string case_file_of(const std::string& path) {
  if (fs::is_directory(path)) return (fs::path(path) / "dynamics.def").string();
  return path;
}

InputError CaseRef::error(const std::string& field, const std::string& problem) const {
  auto k = cf.sources.find(field);
  const std::string name = k == cf.sources.end() ? field : k->second.first;
  const int line = k == cf.sources.end() ? 0 : k->second.second;
  return InputError(path, line, name, problem);
}
void CaseRef::unsupported(bool used, const std::string& field, const std::string& what) const {
  if (used)
    throw error(field, "not yet supported by " + program + ": " + what +
                           " (supported: the spring-damper suspension isusp = 0 on a smooth disk at constant "
                           "speed, radius and skew; docs/formats.md \"Dynamic outputs\")");
}

void check_supported(const CaseRef& r, bool lul) {
  const DynamicCase& c = r.cf.dyn;
  r.unsupported(c.suspension != SuspensionModel::SpringDamper, "isusp",
                fmt::format("suspension model isusp = {} (modal or finite element)", static_cast<int>(c.suspension)));
  r.unsupported(!c.disk_waves.empty(), "nwave", "disk waviness");
  r.unsupported(!c.zones.empty(), "nzone", "radial zone profiles");
  r.unsupported(!c.disk_asperities.empty(), "nasper", "disk asperities");
  r.unsupported(!c.slider_waves.empty(), "nswave", "slider waviness");
  r.unsupported(!c.slider_asperities.empty(), "nsasper", "slider asperities");
  r.unsupported(c.track_profile, "ims", "a point-by-point track profile");
  r.unsupported(!c.seek_times.empty(), "seek profile", "track seeking");
  r.unsupported(!c.speed_times.empty(), "speed profile", "a time-dependent disk speed");
  r.unsupported(c.flutter, "iflut", "disk flutter");
  r.unsupported(c.arm_velocity != 0, "vact", "an actuator velocity (the slider moving across the disk)");
  if (!lul) r.unsupported(!c.contact_zones.empty(), "ncz", "asperity contact zones");
  r.unsupported(c.intermolecular, "imfmode", "intermolecular forces");
  r.unsupported(c.shock != 0, "useshock", "a shock load");
  r.unsupported(c.symmetric_grid, "isymmetry", "a symmetric grid");
  r.unsupported(c.x0 != 0 || c.y0 != 0 || c.yaw0 != 0 || c.vx0 != 0 || c.vy0 != 0 || c.yaw_rate0 != 0,
                "init_disp_x", "in-plane (x, y, yaw) motion");
  r.unsupported(!c.has_air && c.altitude != 0, "halt", "an altitude (give p0, al, vis)");
}

FlowFactor flow_of(SlipModel s) {
  switch (s) {
    case SlipModel::Continuum: return FlowFactor(FlowModel::Continuum);
    case SlipModel::FirstOrder: return FlowFactor(FlowModel::FirstOrderSlip);
    case SlipModel::SecondOrder: return FlowFactor(FlowModel::SecondOrderSlip);
    case SlipModel::FukuiKaneko: break;
  }
  return FlowFactor(FlowModel::FukuiKaneko);
}

ConvectionScheme scheme_of(const CaseRef& r) {
  switch (r.cf.dyn.convection_scheme) {
    case 1: return ConvectionScheme::PowerLaw;
    case 2: return ConvectionScheme::Central;
    case 3: return ConvectionScheme::Upwind;
    case 4: return ConvectionScheme::Hybrid;
    default: break;
  }
  throw r.error("idisc", fmt::format("expected 1, 2, 3 or 4, found {}", r.cf.dyn.convection_scheme));
}

core::Grid1D series(const CaseRef& r, const std::string& field, std::size_t n, double length,
                    const std::vector<double>& cp, const std::vector<long>& ci, const std::vector<double>& ratios) {
  core::GeometricSeriesSpec spec;
  spec.total_points = n;
  spec.control_points = cp;
  for (long v : ci) spec.control_index.push_back(static_cast<std::size_t>(std::max(0L, v)));
  spec.ratios = ratios;
  auto problems = spec.validate(0.0, length);
  if (!problems.empty()) throw r.error(field, problems.front());
  try {
    return core::make_geometric_series_grid(0.0, length, spec);
  } catch (const ConfigError& e) {
    throw r.error(field, e.what());
  }
}


RunGrid set_up_grid(const CaseRef& ref, const SurfaceModel& surface, const SliderGeometry& slider,
                    const DiskMotion& motion, const GasParams& gas, const FlowFactor& flow, ConvectionScheme scheme,
                    const Attitude& guess, const SuspensionLoad& load, std::size_t grid_nodes, bool from_steady,
                    int threads) {
  const DynamicCase& c = ref.cf.dyn;
  RunGrid rg;
  SteadyOptions steady_opt;
  steady_opt.reynolds.threads = threads;
  auto solve_steady = [&](const GridGeometry& gg) {
    SteadySolver s(gg, slider, motion, gas, flow, scheme);
    auto rep = s.solve(guess, load, steady_opt);
    if (!rep.converged())
      throw NumericalError("the steady solve for the start did not converge: " + rep.message);
    rg.steady = rep.attitude, rg.has_steady = true;
    rg.P0 = s.last_pressure();
  };
  if (grid_nodes > 0) {
    rg.grid = {core::make_uniform_grid(0, slider.length, grid_nodes), core::make_uniform_grid(0, slider.width, grid_nodes)};
    rg.geometry = std::make_unique<GridGeometry>(build_grid_geometry(surface, rg.grid, threads));
    if (from_steady) solve_steady(*rg.geometry);
    return rg;
  }
  if (c.old_grid) {
    rg.grid.x = core::read_grid_file((fs::path(ref.cf.folder) / "x.dat").string(), slider.length);
    rg.grid.y = core::read_grid_file((fs::path(ref.cf.folder) / "y.dat").string(), slider.length);
  } else {
    rg.grid.x = series(ref, "nx", static_cast<std::size_t>(c.nx), slider.length, c.x_sections, c.x_section_nodes,
                       c.x_ratios);
    rg.grid.y = series(ref, "ny", static_cast<std::size_t>(c.ny), slider.width, c.y_sections, c.y_section_nodes,
                       c.y_ratios);
  }
  if (c.adaptive_grid) {
    AdaptiveSteadyOptions ao;
    ao.grid.difmax_x = ao.grid.difmax_y = c.difmax;
    ao.grid.decay_x = ao.grid.decay_y = c.decay;
    ao.grid.ipmax_x = ao.grid.ipmax_y = static_cast<int>(c.gradient_weight);
    auto ar = solve_steady_adaptive(surface, slider, rg.grid, motion, gas, flow, scheme, guess, load, steady_opt, ao);
    if (!ar.report.converged())
      throw NumericalError("the steady solve that adapts the grid did not converge: " + ar.report.message);
    rg.grid = ar.grid();
    rg.geometry = std::move(ar.geometry);
    rg.steady = ar.report.attitude, rg.has_steady = true;
    rg.P0 = ar.solver->last_pressure();
  } else {
    rg.geometry = std::make_unique<GridGeometry>(build_grid_geometry(surface, rg.grid, threads));
    if (from_steady) solve_steady(*rg.geometry);
  }
  return rg;
}

}  // namespace hdi::simulation::detail
