#include "fly_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/memory.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"

namespace hdi::simulation::detail {
namespace fs = std::filesystem;
using namespace airbearing;

InputError case_error(const RunFile& run, const std::string& path, const std::string& field, const std::string& problem) {
  const auto k = run.sources.find(field);
  if (k == run.sources.end()) return InputError(path, 0, field, problem);
  return InputError(path, k->second.second, k->second.first, problem);
}

namespace {
// The initial grid of one direction from run.dat's geometric series (`key`: "xnt/nxt/dxr" or "ynt/nyt/dyr"; `note`
// is added to a problem's message).
core::Grid1D initial_grid(const RunFile& run, const std::string& file, const std::string& key, const std::string& note,
                          std::size_t n, double length, const std::vector<double>& cp, const std::vector<long>& ci,
                          const std::vector<double>& ratios) {
  core::GeometricSeriesSpec spec;
  spec.total_points = n;
  spec.control_points = cp;
  for (long v : ci) spec.control_index.push_back(static_cast<std::size_t>(std::max(0L, v)));
  spec.ratios = ratios;
  auto problems = spec.validate(0.0, length);
  if (!problems.empty()) throw case_error(run, file, key, problems.front() + note);
  try {
    return core::make_geometric_series_grid(0.0, length, spec);
  } catch (const ConfigError& e) {  // e.g. ratios so extreme that nodes coincide in floating point
    throw case_error(run, file, key, e.what() + note);
  }
}

// The Reynolds solver controls of a run: the job's, with run.dat's akmax as the relative residual to reach when the
// job takes it from the file and it is usable (warned once otherwise).
SolverOptions solver_for(const RunFile& run, const FlyJobOptions& opt, std::vector<std::string>* warnings) {
  SolverOptions s = opt.solver;
  if (!opt.tolerance_from_run) return s;
  if (run.akmax > 0 && run.akmax <= 1e-3) {
    s.tolerance = run.akmax;
  } else if (warnings) {
    warnings->push_back(fmt::format("run.dat akmax = {:g} is not a usable Reynolds residual (expected a value in (0, "
                                    "1e-3]); the solver uses {:g}",
                                    run.akmax, s.tolerance));
  }
  return s;
}

// The Adaptive Grid and Mesh Refinement blocks of run.dat.
AdaptiveGridOptions adaptive_options_for(const RunFile& run) {
  AdaptiveGridOptions o;
  o.difmax_x = run.difmax_x, o.decay_x = run.decay_x, o.ipmax_x = run.ipmax_x;
  o.adapt_mode_x = run.has_iadaptmode ? run.iadaptmode_x : 1;
  o.difmax_y = run.difmax_y, o.decay_y = run.decay_y, o.ipmax_y = run.ipmax_y;
  for (const auto& b : run.x_regions) o.x_bands.push_back({b.lower, b.upper, b.amount});
  for (const auto& b : run.y_regions) o.y_bands.push_back({b.lower, b.upper, b.amount});
  return o;
}
}  // namespace

namespace {
bool standard_air_on(const RunFile& run) { return run.has_use_standard_air && run.use_standard_air; }
}  // namespace

// With use_standard_air the reference ignores p0, al and vis and takes standard air at the temperature of the
// Additional Parameters (25 C when absent).
GasParams gas_for(const RunFile& run, double altitude) {
  if (altitude != 0.0) return drive_air(altitude, run.temperature);
  if (standard_air_on(run)) return standard_air(run.temperature);
  return {run.p0, run.mean_free_path, run.viscosity};
}
// run.dat's own air parameters carry no temperature; 25 C is the one the CML defaults describe.
double air_temperature(const RunFile& run, double altitude) {
  return 273.15 + (altitude != 0.0 || standard_air_on(run) ? run.temperature : 25.0);
}

SurfaceParams surface_params_for(const ModelChoices& models) {
  SurfaceParams p;
  p.wall_corners = models.wall_corners;
  p.wall_visibility = models.wall_visibility;
  return p;
}

DragSettings drag_for(const RunFile& run) { return {run.models.drag, (2.0 - run.accommodation) / run.accommodation}; }

FlowFactor flow_for(const RunFile& run) {
  switch (run.imodel) {
    case 0: return FlowFactor(FlowModel::Continuum);
    case 1: return FlowFactor(FlowModel::FirstOrderSlip, {}, (2.0 - run.accommodation) / run.accommodation);
    case 2: return FlowFactor(FlowModel::SecondOrderSlip);
    default: return FlowFactor(FlowModel::FukuiKaneko);
  }
}

// ischeme 0-2 are the reference's; 3 (exponential) and 4 (central) are hdisim extensions (docs/formats.md).
ConvectionScheme scheme_for(int ischeme) {
  switch (ischeme) {
    case 0: return ConvectionScheme::Upwind;
    case 1: return ConvectionScheme::Hybrid;
    case 3: return ConvectionScheme::Exponential;
    case 4: return ConvectionScheme::Central;
    default: return ConvectionScheme::PowerLaw;
  }
}

SuspensionLoad load_for(const FlyCase& fc, const SensitivityCase& variant) {
  const auto& run = fc.run;
  const SliderGeometry& g = variant.slider;
  SuspensionLoad load;
  load.force = variant.f0 * run.models.gravity;  // kg to N with the case's gravity (the reference's 9.81)
  load.x = g.length / 2 + run.xf0, load.y = g.width / 2 + run.yf0;
  load.pitch_torque = variant.xfs * units::uNm, load.roll_torque = variant.yfs * units::uNm;
  load.use_stiffness = run.usestiff != 0;
  load.pitch_stiffness = run.skp, load.roll_stiffness = run.skr;
  load.pitch_static = run.psa, load.roll_static = run.rsa;
  load.pivot_height = fc.pivot_height;
  return load;
}

fs::path output_folder(const FlyJobOptions& opt) {
  if (!opt.output_dir.empty()) return opt.output_dir;
  fs::path f(opt.folder);
  std::error_code ec;
  if (fs::is_regular_file(f, ec)) return f.parent_path().empty() ? fs::path(".") : f.parent_path();
  return f;
}

FlyCase set_up_fly_case(const FlyJobOptions& opt, std::vector<std::string>& warnings, JobObserver& observer) {
  FlyCase fc;
  // The job's own solver settings (the command line's), before any file is read: a bad one is the job's error, not
  // a failed row per run.
  if (auto problems = opt.solver.validate(); !problems.empty())
    throw ConfigError("fly job: Reynolds solver options: " + problems.front());
  // Inputs: a folder holding rail.dat + run.dat (the reference's way), a run.dat, or a TOML case naming its rail.
  fs::path folder(opt.folder);
  CaseFile cf;
  std::string run_path;
  if (opt.case_file) {  // read (and perhaps changed) by the caller
    cf = *opt.case_file;
    if (fs::is_regular_file(folder)) folder = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
    run_path = !opt.run_path.empty() ? opt.run_path : (folder / "run.dat").string();
    check_run_values(cf.run, run_path, [&](const std::string& field) {
      auto k = cf.run.sources.find(field);
      return k == cf.run.sources.end() ? 0 : k->second.second;
    });
  } else if (!opt.run_path.empty()) {  // instead of <folder>/run.dat: a run.dat's rail is still <folder>/rail.dat
    run_path = opt.run_path;
    cf = read_case(run_path);
    if (!is_toml_name(run_path)) cf.rail_path = (folder / "rail.dat").string();
  } else if (fs::is_regular_file(folder)) {
    run_path = folder.string();
    cf = read_case(run_path);
    folder = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  } else {
    if (!fs::is_directory(folder))
      throw InputError(opt.folder, 0, "case", "no such folder or case file (give a folder holding rail.dat and "
                                              "run.dat, a run.dat, or a .toml case)");
    run_path = (folder / "run.dat").string();
    cf.run = read_run_file(run_path);
    cf.rail_path = (folder / "rail.dat").string();
  }
  const std::string rail_path = !opt.rail_path.empty() ? opt.rail_path
                                : !cf.rail_path.empty() ? cf.rail_path
                                                        : (folder / "rail.dat").string();
  fc.folder = folder;
  fc.run_path = run_path;
  fc.rail_path = rail_path;
  fc.out = output_folder(opt);
  fc.run = cf.run;
  fc.models = fc.run.models;  // a run.dat's: the reference's; a TOML case's: its [models]
  const auto& run = fc.run;
  warnings = run.warnings;
  auto rail = read_rail_file(rail_path, {});
  {
    const auto& sg = rail.geometry;
    if (!(std::abs(run.xf0) <= sg.length / 2))
      throw case_error(run, run_path, "xf0",
                       fmt::format("expected a load point on the slider (|xf0| <= {:g} m, half its length), found {:g} m",
                                   sg.length / 2, run.xf0));
    if (!(std::abs(run.yf0) <= sg.width / 2))
      throw case_error(run, run_path, "yf0",
                       fmt::format("expected a load point on the slider (|yf0| <= {:g} m, half its width), found {:g} m",
                                   sg.width / 2, run.yf0));
  }
  for (auto& w : rail.warnings) warnings.push_back(w);
  fc.slider = rail.geometry;
  fc.fly_height = opt.fly_height || (run.isolv == 1 && !opt.force_fixed_attitude);
  fc.adaptive = run.iadpt != 0 && opt.adapt_passes > 0;
  fc.adapt_passes = opt.adapt_passes;
  fc.accuracy = opt.accuracy > 0 ? opt.accuracy : run.accuracy;
  fc.accuracy_max_nodes = opt.accuracy_max_nodes;
  fc.keep_fields = opt.vtk || static_cast<bool>(opt.on_fields);
  fc.adapt_options = adaptive_options_for(run);
  if (fc.adaptive) {
    auto problems = fc.adapt_options.validate(rail.geometry.length, rail.geometry.width);
    if (!problems.empty()) throw case_error(run, run_path, "Adaptive Grid", problems.front());
  }
  if (run.has_humidity && run.do_humidity)
    warnings.push_back(fmt::format("{}: do_humidity = 1, but hdisim does not model humid air: the runs use dry "
                                   "air (the humidity of {:g} % is not used)",
                                   run_path, run.humidity));
  fc.contact = contact_load_params(run, run_path, warnings);
  // The load point's height above the ABS: the arm of the air drag and, acting in the same plane, asperity friction.
  fc.pivot_height = run.pivot_height >= 0 ? run.pivot_height : rail.geometry.thickness;
  fc.contact.friction_arm = fc.pivot_height;
  fc.solves = run.isolv != 2 || opt.force_fixed_attitude || opt.fly_height;
  fc.solver = solver_for(run, opt, fc.solves ? &warnings : nullptr);
  if (fc.solves && run.pivot_height < 0 && !(rail.geometry.thickness > 0))
    warnings.push_back(fmt::format("{}: no slider thickness (quick300 files store none): the load point is taken in "
                                   "the ABS plane, so the air drag and friction add no pitch or roll moment (a "
                                   "TOML case sets it with [load] pivot_height)",
                                   rail_path));
  core::Grid2D& initial = fc.initial;
  const auto& g0 = rail.geometry;
  if (run.ioldg) {
    initial.x = core::read_grid_file((folder / "x.dat").string(), g0.length);
    initial.y = core::read_grid_file((folder / "y.dat").string(), g0.length);
  } else {
    initial.x = initial_grid(run, run_path, "xnt/nxt/dxr", "", static_cast<std::size_t>(run.nx), g0.length, run.xnt,
                             run.nxt, run.dxr);
    if (run.isymm) {
      // Symmetry in width (CML Air manual 3.1.3.5.1): the y series describes the first half of the width, node 1 at
      // the inner edge to node (ny + 1) / 2 on the centre line, and the rest is its mirror image.
      if (run.ny % 2 == 0)
        throw case_error(run, run_path, "ny",
                         fmt::format("isymm = 1 mirrors the first half of the y grid across the centre line, which "
                                     "must then be a node: expected an odd ny, got {}",
                                     run.ny));
      initial.y = core::mirror_grid(initial_grid(run, run_path, "ynt/nyt/dyr",
                                                 " (isymm = 1: the series is the first half, 0 to width / 2)",
                                                 static_cast<std::size_t>(run.ny + 1) / 2, g0.width / 2, run.ynt,
                                                 run.nyt, run.dyr));
    } else {
      initial.y = initial_grid(run, run_path, "ynt/nyt/dyr", "", static_cast<std::size_t>(run.ny), g0.width, run.ynt,
                               run.nyt, run.dyr);
    }
  }
  // A fly-height run needs a load to balance (the reader allows 0 for the other modes).
  if (run.isolv == 1 && !(run.f0 > 0))
    throw case_error(run, run_path, "f0",
                     fmt::format("a fly-height run (isolv = 1) needs a load > 0 kg, found {:g} kg", run.f0));
  // Memory, before anything grid-sized is built: measured peaks of `hdi fly` on tfc3 (fly height, adaptive,
  // stiffness) were 105 MB at 385^2, 387 MB at 769^2 and 688 MB at 1025^2, about 0.65-0.7 kB per node; a
  // fixed-attitude run with iadpt keeps the initial grid's moments (about 0.3 kB per node) beside the adapted one's.
  if (fc.solves) {
    const double nodes = static_cast<double>(initial.nx()) * static_cast<double>(initial.ny());
    const double per_node = fc.fly_height || !fc.adaptive ? 700.0 : 1000.0;
    const double need = 20e6 + per_node * nodes;
    const auto avail = core::available_memory();
    if (avail && need > static_cast<double>(*avail)) {
      const auto problem = fmt::format("a {} x {} grid ({:.3g} nodes) needs about {:.1f} GB of memory and this machine "
                                       "has {:.1f} GB available: use fewer nodes (about {:.1f} kB each)",
                                       initial.nx(), initial.ny(), nodes, need / 1e9,
                                       static_cast<double>(*avail) / 1e9, per_node / 1e3);
      // with x.dat / y.dat (ioldg) their node counts decide, and no line of run.dat holds them
      if (run.ioldg) throw InputError((folder / "x.dat").string() + ", y.dat", 0, "nx ny", problem);
      throw case_error(run, run_path, "nx ny", problem);
    }
    if (need > 1e9) {
      const auto w = fmt::format("a {} x {} grid ({:.3g} nodes): about {:.1f} GB of memory{}; a run takes about 20 s "
                                 "per million nodes on 2 cores (tfc3 at 1025^2: 17 s with its stiffness and files)",
                                 initial.nx(), initial.ny(), nodes, need / 1e9,
                                 avail ? fmt::format(" of the {:.1f} GB available", static_cast<double>(*avail) / 1e9)
                                       : std::string());
      warnings.push_back(w);
      try {  // for the caller's eyes; a failure there must not touch the job
        observer.on_warning(w);
      } catch (const std::exception&) {
      }
    }
  }
  try {
    fc.variants = sensitivity_cases(run, g0);
  } catch (const ConfigError& e) {
    throw case_error(run, run_path, "Sensitivities", e.what());
  }
  fc.allows_contact = fc.contact.asperity;
  fc.attitude = opt.override_attitude ? opt.attitude : Attitude{run.hm, run.pitch, run.roll};
  fc.altitudes = run.altitudes.empty() ? std::vector<double>{0.0} : run.altitudes;
  fc.total_runs = static_cast<int>(fc.variants.size() * fc.altitudes.size() * run.rpms.size() * run.radii.size());
  // Sort Runs (CML Air manual 3.1.3.6): the order of the radius/skew pairs. 0 keeps the file's order, 1 runs
  // smaller absolute skews first, 2 runs the outer radii first (docs/formats.md: the manual names the two orders
  // but not their codes; these follow its list).
  fc.radius_order.resize(run.radii.size());
  for (std::size_t r = 0; r < fc.radius_order.size(); ++r) fc.radius_order[r] = r;
  if (run.sort == 1)
    std::stable_sort(fc.radius_order.begin(), fc.radius_order.end(), [&](std::size_t a, std::size_t b) {
      return std::abs(run.skews_deg[a]) < std::abs(run.skews_deg[b]);
    });
  else if (run.sort == 2)
    std::stable_sort(fc.radius_order.begin(), fc.radius_order.end(),
                     [&](std::size_t a, std::size_t b) { return run.radii[a] > run.radii[b]; });
  std::error_code ec;
  fs::create_directories(fc.out, ec);
  if (ec) throw InputError(fc.out.string(), 0, "", fmt::format("cannot create the output folder: {}", ec.message()));
  return fc;
}

}  // namespace hdi::simulation::detail
