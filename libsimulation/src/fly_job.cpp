#include "hdi/simulation/fly_job.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <new>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/memory.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/sensitivity.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace airbearing;

namespace {
// An error about a field of the case, at the place the reader found it (RunFile::sources: the run.dat line, or the
// TOML key and its line); line 0 where that is not known.
InputError case_error(const RunFile& run, const std::string& path, const std::string& field, const std::string& problem) {
  const auto k = run.sources.find(field);
  if (k == run.sources.end()) return InputError(path, 0, field, problem);
  return InputError(path, k->second.second, k->second.first, problem);
}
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

// The air of a run: run.dat's Air Parameters (or, with use_standard_air, standard air at the temperature of the
// Additional Parameters, 25 C when absent: the reference then ignores p0, al and vis) at altitude 0; at any other
// altitude the manual ignores them and the air follows from the altitude and the drive temperature (drive_air).
bool standard_air_on(const RunFile& run) { return run.has_use_standard_air && run.use_standard_air; }
GasParams gas_for(const RunFile& run, double altitude) {
  if (altitude != 0.0) return drive_air(altitude, run.temperature);
  if (standard_air_on(run)) return standard_air(run.temperature);
  return {run.p0, run.mean_free_path, run.viscosity};
}
// Its temperature [K]: the drive temperature at altitude or with standard air, else 25 C (run.dat's own air
// parameters carry no temperature; 25 C is the one the CML defaults describe).
double air_temperature(const RunFile& run, double altitude) {
  return 273.15 + (altitude != 0.0 || standard_air_on(run) ? run.temperature : 25.0);
}
// The drag of a run's model choices, with the slip coefficient of run.dat's accommodation.
DragSettings drag_for(const RunFile& run) {
  return {run.models.drag, (2.0 - run.accommodation) / run.accommodation};
}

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

// The film scale of a fixed-attitude problem: hm, or the smallest spacing when hm is ~0, or 10 nm.
double film_scale(const Attitude& a, double min_fh) {
  return std::abs(a.hm) > 1e-10 ? std::abs(a.hm) : min_fh > 1e-10 ? min_fh : 10e-9;
}
// The Reynolds problem of a run at an attitude on a grid, as the fixed-attitude path solves it: films below the
// contact floor raised to it when contact is allowed (the count of raised values in `clamped`).
ReynoldsProblem run_problem(const GridGeometry& geo, const SliderGeometry& g, const Attitude& a,
                            const DiskMotion& motion, const GasParams& gas, const FlowFactor& flow,
                            ConvectionScheme scheme, double href, bool allows_contact, std::size_t* clamped = nullptr) {
  ReynoldsProblem problem = make_bearing_problem(geo, g, a, motion, gas, FlowModel::Continuum, href);
  const std::size_t n = allows_contact ? clamp_film(problem.film, ExtraLoadSettings{}.film_floor / href) : 0;
  if (clamped) *clamped = n;
  problem.flow = flow;
  problem.scheme = scheme;
  return problem;
}

// A run's air bearing columns from the loads (fly-height and fixed-attitude runs alike).
void take_air_loads(FlyCaseResult& c, const BearingLoads& b) {
  c.force = b.force, c.force_pos = b.force_pos, c.force_neg = b.force_neg, c.xc = b.xc, c.yc = b.yc;
  c.pitch_torque = b.moment_x, c.roll_torque = b.moment_y, c.p_max = b.p_max;
  c.drag_x = b.drag_x, c.drag_y = b.drag_y;
  c.shear_pitch_torque = b.shear_moment_x, c.shear_roll_torque = b.shear_moment_y;
}

// x.dat, y.dat (the grid, normalized by the slider length) and geom.dat (the surface offset at its nodes).
void write_grid_files(const fs::path& out, const SurfaceModel& surface, const core::Grid2D& grid, double length,
                      std::vector<std::string>& written) {
  core::write_grid_file((out / "x.dat").string(), grid.x, length);
  core::write_grid_file((out / "y.dat").string(), grid.y, length);
  core::write_matrix_file((out / "geom.dat").string(), sample_offset(surface, grid));
  for (const char* f : {"x.dat", "y.dat", "geom.dat"}) written.push_back((out / f).string());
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

// result.csv's columns: SI units in the names; the fly heights at the points of interest and the stiffness matrix
// (rows force, pitch torque, roll torque about the load point; columns per m toward the disk, per rad pitch, per
// rad roll; empty when not computed) come last.
constexpr const char* kCsvColumns =
    "run,radius_m,skew_deg,rpm,altitude_m,hm_m,pitch_rad,roll_rad,force_N,force_pos_N,force_neg_N,xc_m,yc_m,"
    "pitch_torque_Nm,roll_torque_Nm,min_fh_m,min_x_m,min_y_m,p_max_Pa,iterations,residual,seconds,status,"
    "contact_force_N,contact_pitch_torque_Nm,contact_roll_torque_Nm,imf_force_N,imf_pitch_torque_Nm,"
    "imf_roll_torque_Nm,friction_N,real_contact_area_m2,contact_p_max_Pa,total_force_N,drag_x_N,drag_y_N,"
    "shear_pitch_torque_Nm,shear_roll_torque_Nm,case";
constexpr const char* kStiffnessNames[3][3] = {
    {"k_force_hm_N_per_m", "k_force_pitch_N_per_rad", "k_force_roll_N_per_rad"},
    {"k_ptorque_hm_Nm_per_m", "k_ptorque_pitch_Nm_per_rad", "k_ptorque_roll_Nm_per_rad"},
    {"k_rtorque_hm_Nm_per_m", "k_rtorque_pitch_Nm_per_rad", "k_rtorque_roll_Nm_per_rad"}};
// From the CML units of FlyCaseResult::stiffness (g, uN m per nm, urad) to SI, per entry.
double stiffness_si(const FlyCaseResult& c, int i, int j) {
  const double row = i == 0 ? units::gram_force : units::uNm;
  const double col = j == 0 ? 1e-9 : 1e-6;
  return c.stiffness[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * row / col;
}
std::string csv_header(std::size_t points) {
  std::string h = kCsvColumns;
  for (std::size_t k = 0; k < points; ++k) h += fmt::format(",poi{}_fh_m", k + 1);
  for (const auto& row : kStiffnessNames)
    for (const char* n : row) h += fmt::format(",{}", n);
  return h;
}
// A CSV text field: quotes doubled.
std::string csv_text(const std::string& t) {
  std::string s = "\"";
  for (char ch : t) s += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return s + "\"";
}
// A JSON string: quotes, backslashes and control characters escaped.
std::string json_text(const std::string& raw) {
  const std::string t = text_as_utf8(raw);  // messages may quote run.dat's Latin-1 lines
  std::string s = "\"";
  for (char ch : t) {
    if (ch == '"' || ch == '\\') s += '\\', s += ch;
    else if (static_cast<unsigned char>(ch) < 0x20) s += fmt::format("\\u{:04x}", static_cast<int>(ch));
    else s += ch;
  }
  return s + "\"";
}

// A message as one line (result.dat rows and CSV records are lines): line breaks and the indentation after them
// become one space.
std::string one_line(const std::string& m) {
  std::string s;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k] != '\n' && m[k] != '\r') {
      s += m[k];
      continue;
    }
    while (k + 1 < m.size() && (m[k + 1] == '\n' || m[k + 1] == '\r' || m[k + 1] == ' ')) ++k;
    s += ' ';
  }
  return s;
}

std::string json_poi(const FlyCaseResult& c) {
  std::string s;
  for (double h : c.poi_fh) s += fmt::format("{}{:.9g}", s.empty() ? "" : ", ", h);
  return s;
}
// The stiffness matrix in SI (rows force N, pitch torque N m, roll torque N m about the load point; columns per m
// toward the disk, per rad pitch, per rad roll), or null.
std::string json_stiffness(const FlyCaseResult& c) {
  if (!c.has_stiffness) return "null";
  std::string s = "{\"rows\": [\"force_N\", \"pitch_torque_Nm\", \"roll_torque_Nm\"], \"columns\": [\"per_m_toward_disk\", "
                  "\"per_rad_pitch\", \"per_rad_roll\"], \"values\": [";
  for (int i = 0; i < 3; ++i)
    s += fmt::format("{}[{:.9g}, {:.9g}, {:.9g}]", i ? ", " : "", stiffness_si(c, i, 0), stiffness_si(c, i, 1),
                     stiffness_si(c, i, 2));
  return s + "]}";
}

// Where a job writes, known before any input is read: --out, else the case folder (a case file's folder).
fs::path output_folder(const FlyJobOptions& opt) {
  if (!opt.output_dir.empty()) return opt.output_dir;
  fs::path f(opt.folder);
  std::error_code ec;
  if (fs::is_regular_file(f, ec)) return f.parent_path().empty() ? fs::path(".") : f.parent_path();
  return f;
}

std::string row_label(const FlyCaseResult& c) {
  return fmt::format("{:>4} {:>12.5E} {:>10.4f} {:>9.1f} {:>10.1f}", c.index, c.radius, c.skew_deg, c.rpm, c.altitude);
}
}  // namespace

namespace {
FlyJobResult fly_job(const FlyJobOptions& opt, bool& started) {
  FlyJobResult res;
  // The job's own solver settings (the command line's), before any file is read: a bad one is the job's error, not
  // a failed row per run.
  if (auto problems = opt.solver.validate(); !problems.empty())
    throw ConfigError("fly job: Reynolds solver options: " + problems.front());
  // Inputs: a folder holding rail.dat + run.dat (the reference's way), a run.dat, or a TOML case naming its rail.
  fs::path folder(opt.folder);
  CaseFile cf;
  std::string run_path;
  if (!opt.run_path.empty()) {  // instead of <folder>/run.dat: a run.dat's rail is still <folder>/rail.dat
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
  const fs::path out = output_folder(opt);
  res.run = cf.run;
  const auto& run = res.run;
  res.warnings = run.warnings;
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
  for (auto& w : rail.warnings) res.warnings.push_back(w);
  const bool fly_height = opt.fly_height || (run.isolv == 1 && !opt.force_fixed_attitude);
  const bool adaptive = run.iadpt != 0 && opt.adapt_passes > 0;
  const AdaptiveGridOptions adapt_options = adaptive_options_for(run);
  if (adaptive) {
    auto problems = adapt_options.validate(rail.geometry.length, rail.geometry.width);
    if (!problems.empty()) throw case_error(run, run_path, "Adaptive Grid", problems.front());
  }
  if (run.has_humidity && run.do_humidity)
    res.warnings.push_back(fmt::format("{}: do_humidity = 1, but hdisim does not model humid air: the runs use dry "
                                       "air (the humidity of {:g} % is not used)",
                                       run_path, run.humidity));
  ContactLoadParams contact_params = contact_load_params(run, run_path, res.warnings);
  // The load point's height above the ABS: the arm of the air drag and, acting in the same plane, asperity friction.
  const double pivot_height = run.pivot_height >= 0 ? run.pivot_height : rail.geometry.thickness;
  contact_params.friction_arm = pivot_height;
  const bool solves = run.isolv != 2 || opt.force_fixed_attitude || opt.fly_height;
  const SolverOptions solver_opts = solver_for(run, opt, solves ? &res.warnings : nullptr);
  if (solves && run.pivot_height < 0 && !(rail.geometry.thickness > 0))
    res.warnings.push_back(fmt::format("{}: no slider thickness (quick300 files store none): the load point is taken in "
                                       "the ABS plane, so the air drag and friction add no pitch or roll moment (a "
                                       "TOML case sets it with [load] pivot_height)",
                                       rail_path));
  core::Grid2D initial;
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
  if (solves) {
    const double nodes = static_cast<double>(initial.nx()) * static_cast<double>(initial.ny());
    const double per_node = fly_height || !adaptive ? 700.0 : 1000.0;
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
      res.warnings.push_back(w);
      if (opt.on_warning) opt.on_warning(w);
    }
  }
  std::vector<SensitivityCase> variants;
  try {
    variants = sensitivity_cases(run, g0);
  } catch (const ConfigError& e) {
    throw case_error(run, run_path, "Sensitivities", e.what());
  }
  const bool allows_contact = contact_params.asperity;
  const Attitude att = opt.override_attitude ? opt.attitude : Attitude{run.hm, run.pitch, run.roll};
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string(), 0, "", fmt::format("cannot create the output folder: {}", ec.message()));
  if (!solves) {
    // Geometry only (CML Air manual 4.2: x.dat, y.dat and geom.dat over the grid), plus the picture of the rails
    // and, in result.dat, the spacing at the points of interest and the smallest one at the initial attitude.
    const SurfaceModel surface(g0);
    write_grid_files(out, surface, initial, g0.length, res.written);
    {
      auto svg = fmt::output_file((out / "rails.svg").string());
      svg.print("{}", rails_svg(surface));
    }
    const auto m = surface.min_spacing(att);
    auto dat = fmt::output_file((out / "result.dat").string());
    dat.print("hdisim 0.1.0 geometry only (isolv = 2); grid {} x {}; attitude hm {:.5E} m, pitch {:.5E} rad, roll "
              "{:.5E} rad\n",
              initial.nx(), initial.ny(), att.hm, att.pitch, att.roll);
    dat.print("fly heights at the points of interest (nm):\n");
    for (const auto& p : g0.points_of_interest) dat.print(" {:>10.4f}", surface.spacing(att, p.x, p.y) * 1e9);
    dat.print("\nminimum spacing {:.4f} nm at ({:.4f}, {:.4f}) mm (exact geometry)\n", m.h * 1e9, m.x * 1e3, m.y * 1e3);
    dat.close();
    for (const char* f : {"rails.svg", "result.dat"}) res.written.push_back((out / f).string());
    return res;
  }

  // result.dat and result.csv are written row by row and flushed, so an interrupted job keeps its finished runs.
  started = true;  // from here on result.dat holds this job's rows
  fs::remove(out / "result.json", ec);  // written at the end; an earlier job's must not stand in for it
  auto dat = fmt::output_file((out / "result.dat").string());
  dat.print("hdisim 0.1.0 {} solution; grid {} x {}{}; units as labelled\n",
            fly_height ? "fly-height (isolv = 1)" : "fixed-attitude (isolv = 0)", initial.nx(), initial.ny(),
            adaptive ? fmt::format(", adapted to each run ({} pass{})", opt.adapt_passes, opt.adapt_passes > 1 ? "es" : "")
                     : std::string());
  // With contact or intermolecular forces switched on, two columns (their forces in g) come before the status;
  // without, the layout is unchanged.
  const bool contact_on = contact_params.active();
  dat.print("{:>4} {:>12} {:>10} {:>9} {:>10} {:>13} {:>13} {:>13} {:>11} {:>11} {:>11} {:>12} {:>12} {:>13} {:>13} "
            "{:>11} {:>11}{}  {}\n",
            "run", "radius(m)", "skew(deg)", "rpm", "alt(m)", "hm(m)", "pitch(rad)", "roll(rad)", "force(g)", "pos(g)",
            "neg(g)", "xc(m)", "yc(m)", "ptorque(uNm)", "rtorque(uNm)", "minFH(nm)", "pmax(atm)",
            contact_on ? fmt::format(" {:>11} {:>11}", "cforce(g)", "imf(g)") : std::string(), "status");
  dat.flush();
  auto csv = fmt::output_file((out / "result.csv").string());
  csv.print("{}\n", csv_header(g0.points_of_interest.size()));
  csv.flush();
  // result.json: every run so far; written at the end, or when the job is interrupted (with "interrupted": where).
  auto write_json = [&](const std::string& interrupted) {
    auto f = fmt::output_file((out / "result.json").string());
    f.print("{{\n  \"program\": \"hdisim 0.1.0\",\n  \"mode\": \"{}\",\n  \"grid\": [{}, {}],\n  \"adaptive\": {},\n"
            "{}  \"runs\": [\n",
            fly_height ? "fly height" : "fixed attitude", initial.nx(), initial.ny(), adaptive ? "true" : "false",
            interrupted.empty() ? std::string() : fmt::format("  \"interrupted\": {},\n", json_text(interrupted)));
    for (std::size_t k = 0; k < res.cases.size(); ++k) {
      const auto& c = res.cases[k];
      f.print("    {{\"run\": {}, \"radius_m\": {:.9g}, \"skew_deg\": {:.9g}, \"rpm\": {:.9g}, \"altitude_m\": {:.9g}, "
              "\"hm_m\": {:.9g}, \"pitch_rad\": {:.9g}, \"roll_rad\": {:.9g}, \"force_N\": {:.9g}, \"force_pos_N\": "
              "{:.9g}, \"force_neg_N\": {:.9g}, \"xc_m\": {:.9g}, \"yc_m\": {:.9g}, \"pitch_torque_Nm\": {:.9g}, "
              "\"roll_torque_Nm\": {:.9g}, \"min_fh_m\": {:.9g}, \"min_x_m\": {:.9g}, \"min_y_m\": {:.9g}, "
              "\"contact_force_N\": {:.9g}, "
              "\"contact_pitch_torque_Nm\": {:.9g}, \"contact_roll_torque_Nm\": {:.9g}, \"imf_force_N\": {:.9g}, "
              "\"imf_pitch_torque_Nm\": {:.9g}, \"imf_roll_torque_Nm\": {:.9g}, \"friction_N\": {:.9g}, "
              "\"real_contact_area_m2\": {:.9g}, \"contact_p_max_Pa\": {:.9g}, \"total_force_N\": {:.9g}, "
              "\"drag_x_N\": {:.9g}, \"drag_y_N\": {:.9g}, \"shear_pitch_torque_Nm\": {:.9g}, "
              "\"shear_roll_torque_Nm\": {:.9g}, "
              "\"poi_fh_m\": [{}], \"stiffness\": {}, \"case\": {}, \"ok\": {}, \"status\": {}}}{}\n",
              c.index, c.radius, c.skew_deg, c.rpm, c.altitude, c.attitude.hm, c.attitude.pitch, c.attitude.roll,
              c.force, c.force_pos, c.force_neg, c.xc, c.yc, c.pitch_torque, c.roll_torque, c.min_fh, c.min_x, c.min_y,
              c.contact_force,
              c.contact_pitch_torque, c.contact_roll_torque, c.imf_force, c.imf_pitch_torque, c.imf_roll_torque,
              c.friction_force, c.real_contact_area, c.contact_p_max, c.total_force(), c.drag_x, c.drag_y,
              c.shear_pitch_torque, c.shear_roll_torque, json_poi(c), json_stiffness(c), json_text(c.variant),
              c.ok ? "true" : "false", json_text(c.status), k + 1 < res.cases.size() ? "," : "");
    }
    f.print("  ],\n  \"warnings\": [");
    for (std::size_t k = 0; k < res.warnings.size(); ++k) f.print("{}{}", k ? ", " : "", json_text(res.warnings[k]));
    f.print("]\n}}\n");
  };
  // The tables after the rows: fly heights at the points of interest, contact loads, stiffness, warnings (at the
  // end of the job, or before the line that says where an interrupted job stopped).
  auto write_trailer = [&]() {
    dat.print("fly heights at the points of interest (nm):\n");
    for (const auto& c : res.cases) {
      dat.print("{:>4}", c.index);
      for (double h : c.poi_fh) dat.print(" {:>10.4f}", h * 1e9);
      dat.print("\n");
    }
    if (contact_on) {
      dat.print("contact and intermolecular loads (forces g, torques about the load point uN m, friction g, real "
                "contact area um^2, peak contact pressure atm):\n");
      dat.print("{:>4} {:>11} {:>13} {:>13} {:>11} {:>13} {:>13} {:>11} {:>11} {:>11} {:>11}\n", "run", "cforce(g)",
                "cptorque", "crtorque", "imf(g)", "imfptorque", "imfrtorque", "friction", "area(um2)", "cpmax(atm)",
                "total(g)");
      for (const auto& c : res.cases)
        dat.print("{:>4} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>11.4f} {:>11.5f} "
                  "{:>11.5f}\n",
                  c.index, c.contact_force / units::gram_force, c.contact_pitch_torque / units::uNm,
                  c.contact_roll_torque / units::uNm, c.imf_force / units::gram_force, c.imf_pitch_torque / units::uNm,
                  c.imf_roll_torque / units::uNm, c.friction_force / units::gram_force, c.real_contact_area * 1e12,
                  c.contact_p_max / 101325.0, c.total_force() / units::gram_force);
    }
    for (const auto& c : res.cases)
      if (c.has_stiffness) {
        dat.print("stiffness of run {} about the load point (rows: load g, pitch torque uN m, roll torque uN m; columns: "
                  "per nm toward the disk, per urad pitch, per urad roll):\n", c.index);
        for (const auto& row : c.stiffness) dat.print("  {:>12.5f} {:>12.5f} {:>12.5f}\n", row[0], row[1], row[2]);
      }
    if (!res.warnings.empty()) {  // kept with the results, not only printed
      dat.print("warnings:\n");
      for (const auto& w : res.warnings) dat.print("  {}\n", w);
    }
  };
  std::string last_variant = "base";
  const std::vector<double> alts = run.altitudes.empty() ? std::vector<double>{0.0} : run.altitudes;
  const int total_runs = static_cast<int>(variants.size() * alts.size() * run.rpms.size() * run.radii.size());
  auto emit = [&](const FlyCaseResult& c) {
    if (c.variant != last_variant) {  // a sensitivity case starts: a line names it (the rows keep their layout)
      dat.print("sensitivity case: {}\n", c.variant);
      last_variant = c.variant;
    }
    dat.print("{} {:>13.5E} {:>13.5E} {:>13.5E} {:>11.5f} {:>11.5f} {:>11.5f} {:>12.5E} {:>12.5E} {:>13.5f} {:>13.5f} "
              "{:>11.4f} {:>11.5f}{}  {}\n",
              row_label(c), c.attitude.hm, c.attitude.pitch, c.attitude.roll, c.force / units::gram_force,
              c.force_pos / units::gram_force, c.force_neg / units::gram_force, c.xc, c.yc, c.pitch_torque / units::uNm,
              c.roll_torque / units::uNm, c.min_fh * 1e9, c.p_max / 101325.0,
              contact_on ? fmt::format(" {:>11.5f} {:>11.5f}", c.contact_force / units::gram_force,
                                       c.imf_force / units::gram_force)
                         : std::string(),
              c.status);
    dat.flush();
    csv.print("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
              "{:.9g},{:.9g},{:.9g},{:.9g},{},{:.3g},{:.4g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
              "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}",
              c.index, c.radius, c.skew_deg, c.rpm, c.altitude, c.attitude.hm, c.attitude.pitch, c.attitude.roll,
              c.force, c.force_pos, c.force_neg, c.xc, c.yc, c.pitch_torque, c.roll_torque, c.min_fh, c.min_x, c.min_y,
              c.p_max, c.iterations, c.residual, c.seconds, csv_text(c.status), c.contact_force, c.contact_pitch_torque,
              c.contact_roll_torque, c.imf_force, c.imf_pitch_torque, c.imf_roll_torque, c.friction_force,
              c.real_contact_area, c.contact_p_max, c.total_force(), c.drag_x, c.drag_y, c.shear_pitch_torque,
              c.shear_roll_torque, csv_text(c.variant));
    for (std::size_t k = 0; k < g0.points_of_interest.size(); ++k)
      csv.print("{}", k < c.poi_fh.size() ? fmt::format(",{:.9g}", c.poi_fh[k]) : std::string(","));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        csv.print("{}", c.has_stiffness ? fmt::format(",{:.9g}", stiffness_si(c, i, j)) : std::string(","));
    csv.print("\n");
    csv.flush();
    if (opt.on_run) {
      try {  // progress is for the caller's eyes; a failure there (stderr closed) must not touch the job
        opt.on_run(c, total_runs);
      } catch (const std::exception&) {
      }
    }
  };
  // pressNN.svg (a picture of (p - pa)/pa) for every converged run; pressNN.dat (P = p/pa at the nodes) when
  // run.dat asks for the pressure files; xNN.dat / yNN.dat when the run has its own adapted grid.
  auto save_fields = [&](const FlyCaseResult& c, const SliderGeometry& g, const core::Grid2D& grid,
                         const std::vector<double>& Pv) {
    const int index = c.index;
    {
      PressureSvgOptions so;
      so.title = fmt::format("run {}{}: radius {:.3f} mm, skew {:.3f} deg, {:.0f} rpm; hm {:.3f} nm, pitch {:.2f} "
                             "urad, roll {:.2f} urad; (p - pa)/pa",
                             index, c.variant == "base" ? std::string() : " (" + c.variant + ")", c.radius * 1e3,
                             c.skew_deg, c.rpm, c.attitude.hm * 1e9, c.attitude.pitch * 1e6, c.attitude.roll * 1e6);
      const auto name = (out / fmt::format("press{:02d}.svg", index)).string();
      auto f = fmt::output_file(name);
      f.print("{}", pressure_svg(g, grid, Pv, so));
      f.close();
      res.written.push_back(name);
    }
    if (c.adapted) {
      for (int axis = 0; axis < 2; ++axis) {
        const auto name = (out / fmt::format("{}{:02d}.dat", axis == 0 ? "x" : "y", index)).string();
        core::write_grid_file(name, axis == 0 ? grid.x : grid.y, g.length);
        res.written.push_back(name);
      }
    }
    if (!run.isave) return;
    core::Field2D field(grid.nx(), grid.ny());
    field.values() = Pv;
    const auto name = (out / fmt::format("press{:02d}.dat", index)).string();
    core::write_matrix_file(name, field);
    res.written.push_back(name);
  };
  // With isave, mflowNN.dat (the mass flow at the cell centres, the grid of xm.dat / ym.dat) and zero cprssNN.dat /
  // imfNN.dat when their models are off (the manual's four pressure files per run); with output_shear, the shear
  // stress on the slider at the faces between nodes, CShearXNN / PShearXNN.dat ((nx - 1) x ny) and CShearYNN /
  // PShearYNN.dat (nx x (ny - 1)), Couette and Poiseuille parts in atm, positive along +x / +y.
  auto save_flow_files = [&](const FlyCaseResult& c, const SliderGeometry& g, const ReynoldsProblem& problem,
                             double href, const GasParams& gas, const std::vector<double>& Pv) {
    const std::size_t nx = problem.grid.nx(), ny = problem.grid.ny();
    auto write = [&](const std::string& stem, const core::Field2D& f, double scale) {
      const auto name = (out / fmt::format("{}{:02d}.dat", stem, c.index)).string();
      core::write_matrix_file(name, f, scale);
      res.written.push_back(name);
    };
    if (run.isave) {
      if (!contact_params.asperity) write("cprss", core::Field2D(nx, ny), 1.0);
      if (!contact_params.surface_forces) write("imf", core::Field2D(nx, ny), 1.0);
    }
    const ReynoldsOperator op(problem);
    const FlowFields ff = flow_fields(op, Pv, drag_for(run));
    const auto ex = problem.grid.x.dual_edges(), ey = problem.grid.y.dual_edges();
    if (run.isave) {
      // Mass flow per unit width [kg/(m s)], the magnitude of the face fluxes averaged to each cell centre:
      // m' = pa^2 hm^3 / (12 mu L R T) J per unit normalized face length (reynolds.hpp's normalization).
      const double T = air_temperature(run, c.altitude);
      const double scale = gas.pressure * gas.pressure * href * href * href /
                           (12.0 * gas.viscosity * g.length * 287.05 * T);
      core::Field2D m(nx - 1, ny - 1);
      for (std::size_t j = 0; j + 1 < ny; ++j)
        for (std::size_t i = 0; i + 1 < nx; ++i) {
          const double qx = 0.5 * (ff.east_flow[i + (nx - 1) * j] / (ey[j + 1] - ey[j]) +
                                   ff.east_flow[i + (nx - 1) * (j + 1)] / (ey[j + 2] - ey[j + 1]));
          const double qy = 0.5 * (ff.north_flow[i + nx * j] / (ex[i + 1] - ex[i]) +
                                   ff.north_flow[i + 1 + nx * j] / (ex[i + 2] - ex[i + 1]));
          m(i, j) = std::hypot(qx, qy) * scale;
        }
      write("mflow", m, 1.0);
      // xm.dat / ym.dat hold the last run's cell centres (as x.dat / y.dat its nodes); a run on its own adapted grid
      // also gets xmNN.dat / ymNN.dat, like xNN.dat / yNN.dat.
      for (int axis = 0; axis < 2; ++axis) {
        // the interior control-volume boundaries are the midpoints between nodes (normalized: times the length)
        const auto& edges = axis == 0 ? ex : ey;
        std::vector<double> mid(edges.begin() + 1, edges.end() - 1);
        for (double& v : mid) v *= g.length;
        const core::Grid1D centres(mid);
        std::vector<std::string> names{(out / (axis == 0 ? "xm.dat" : "ym.dat")).string()};
        if (c.adapted) names.push_back((out / fmt::format("{}m{:02d}.dat", axis == 0 ? "x" : "y", c.index)).string());
        for (const auto& name : names) {
          core::write_grid_file(name, centres, g.length);
          if (std::find(res.written.begin(), res.written.end(), name) == res.written.end())
            res.written.push_back(name);
        }
      }
    }
    if (run.output_shear) {
      // FlowFields gives the shear of the film at the slider with the opposite sign (reynolds.hpp); stress =
      // value pa hm / L.
      const double to_atm = -gas.pressure * href / g.length / 101325.0;
      auto field = [](std::size_t fx, std::size_t fy, const std::vector<double>& v) {
        core::Field2D f(fx, fy);
        f.values() = v;
        return f;
      };
      write("CShearX", field(nx - 1, ny, ff.couette_x), to_atm);
      write("PShearX", field(nx - 1, ny, ff.poiseuille_x), to_atm);
      write("CShearY", field(nx, ny - 1, ff.couette_y), to_atm);
      write("PShearY", field(nx, ny - 1, ff.poiseuille_y), to_atm);
    }
  };
  // A converged run stays converged when its flow files cannot be made: said instead.
  const bool flow_files = run.isave || run.output_shear;
  auto save_flow = [&](const FlyCaseResult& c, const SliderGeometry& g, const GasParams& gas,
                       const ReynoldsProblem& problem, double href, const std::vector<double>& Pv) {
    try {
      save_flow_files(c, g, problem, href, gas, Pv);
    } catch (const Error& e) {
      res.warnings.push_back(fmt::format("run {}: mass flow / shear files not written: {}", c.index, one_line(e.what())));
    }
  };
  // The contact and surface-force loads of a finished run at its attitude; with isave, cprssNN.dat (asperity
  // contact) and imfNN.dat (intermolecular + electrostatic) in kgf/m^2 (the manual's kg/(m*m)), pressNN.dat's layout.
  auto contact_results = [&](FlyCaseResult& c, const SliderGeometry& g, const ContactLoads* contact, const Attitude& a) {
    if (!contact) return;
    const double xl = g.length / 2 + run.xf0, yl = g.width / 2 + run.yf0;
    const auto e = contact->evaluate(a, xl, yl, run.isave != 0);
    c.has_contact = contact_params.asperity, c.has_imf = contact_params.surface_forces;
    c.contact_force = e.loads.contact_force, c.contact_pitch_torque = e.loads.contact_moment_x;
    c.contact_roll_torque = e.loads.contact_moment_y;
    c.imf_force = e.loads.imf_force, c.imf_pitch_torque = e.loads.imf_moment_x, c.imf_roll_torque = e.loads.imf_moment_y;
    c.friction_force = std::hypot(e.friction_x, e.friction_y);
    c.real_contact_area = e.real_area, c.contact_p_max = e.contact_p_max;
    if (!run.isave) return;
    auto write = [&](const char* stem, const core::Field2D& f) {
      const auto name = (out / fmt::format("{}{:02d}.dat", stem, c.index)).string();
      core::write_matrix_file(name, f, 1.0 / units::kg_force);
      res.written.push_back(name);
    };
    if (contact_params.asperity) write("cprss", e.contact_pressure);
    if (contact_params.surface_forces) write("imf", e.imf_pressure);
  };
  auto fail = [&](FlyCaseResult& c, const std::string& why) {
    c.status = one_line(why);
    res.cases.push_back(c);
    emit(c);
  };
  auto film_warning = [&](const FlyCaseResult& c, std::size_t clamped) {
    if (clamped > 0)
      res.warnings.push_back(fmt::format("run {}: the slider touches the disk; {} film values were raised to the "
                                         "{:g} nm floor for the Reynolds solve",
                                         c.index, clamped, ExtraLoadSettings{}.film_floor * 1e9));
  };

  // Sort Runs (CML Air manual 3.1.3.6): the order of the radius/skew pairs. 0 keeps the file's order, 1 runs
  // smaller absolute skews first, 2 runs the outer radii first (docs/formats.md: the manual names the two orders
  // but not their codes; these follow its list).
  std::vector<std::size_t> radius_order(run.radii.size());
  for (std::size_t r = 0; r < radius_order.size(); ++r) radius_order[r] = r;
  if (run.sort == 1)
    std::stable_sort(radius_order.begin(), radius_order.end(), [&](std::size_t a, std::size_t b) {
      return std::abs(run.skews_deg[a]) < std::abs(run.skews_deg[b]);
    });
  else if (run.sort == 2)
    std::stable_sort(radius_order.begin(), radius_order.end(),
                     [&](std::size_t a, std::size_t b) { return run.radii[a] > run.radii[b]; });
  int index = 0;
  core::Grid2D last_grid = initial;
  const SliderGeometry* last_slider = &g0;
  std::unique_ptr<SurfaceModel> last_surface;
  for (const auto& variant : variants) {
    const SliderGeometry& g = variant.slider;
    auto surface = std::make_unique<SurfaceModel>(g);
    // Spacing at the points of interest and the exact minimum spacing over the slider, at an attitude.
    auto spacing_min = [&](FlyCaseResult& c, const Attitude& a) {
      const auto m = surface->min_spacing(a);
      c.min_fh = m.h, c.min_x = m.x, c.min_y = m.y;
      c.poi_fh.clear();
      for (const auto& p : g.points_of_interest) c.poi_fh.push_back(surface->spacing(a, p.x, p.y));
    };
    // The initial grid's moments and contact model serve every run of this slider; adapted grids get their own,
    // kept alive (per run) while solvers refer to them.
    // Built on first use: an adaptive fly-height run solves on grids of its own and never needs it.
    std::optional<GridGeometry> base_geometry_store;
    auto base_geometry = [&]() -> const GridGeometry& {
      if (!base_geometry_store) base_geometry_store.emplace(build_grid_geometry(*surface, initial));
      return *base_geometry_store;
    };
    std::optional<ContactLoads> base_contact;
    if (contact_params.active()) base_contact.emplace(*surface, initial, contact_params);
    std::deque<GridGeometry> run_geometries;
    std::deque<ContactLoads> run_contacts;
    auto geometry_for = [&](const core::Grid2D& grid) -> const GridGeometry& {
      run_geometries.push_back(build_grid_geometry(*surface, grid));
      return run_geometries.back();
    };
    auto contact_for = [&](const core::Grid2D& grid, const DiskMotion& motion) -> ContactLoads* {
      if (!contact_params.active()) return nullptr;
      ContactLoads* cl = &*base_contact;
      if (grid.x.nodes() != initial.x.nodes() || grid.y.nodes() != initial.y.nodes())
        cl = &run_contacts.emplace_back(*surface, grid, contact_params);
      cl->set_disk_motion(motion);
      return cl;
    };
    SuspensionLoad load;
    load.force = variant.f0 * run.models.gravity;  // kg to N with the case's gravity
    load.x = g.length / 2 + run.xf0, load.y = g.width / 2 + run.yf0;
    load.pitch_torque = variant.xfs * units::uNm, load.roll_torque = variant.yfs * units::uNm;
    load.use_stiffness = run.usestiff != 0;
    load.pitch_stiffness = run.skp, load.roll_stiffness = run.skr;
    load.pitch_static = run.psa, load.roll_static = run.rsa;
    load.pivot_height = pivot_height;
    std::vector<double> P;  // warm start across the runs of a fixed grid
    for (std::size_t a = 0; a < alts.size(); ++a)
      for (std::size_t q = 0; q < run.rpms.size(); ++q)
        for (std::size_t r : radius_order) {
          run_geometries.clear(), run_contacts.clear();  // the previous run's adapted grids are done with
          FlyCaseResult c;
          c.index = ++index;
          c.variant = variant.label();
          c.radius = run.radii[r], c.skew_deg = run.skews_deg[r], c.rpm = run.rpms[q], c.altitude = alts[a];
          try {
            Attitude start = att;
            spacing_min(c, start);
            if (fly_height && !(c.min_fh > 0) && !allows_contact) {
              // The initial attitude is only where the search starts: lift it clear of the disk (2 nm at the lowest
              // point, pitch and roll kept) and say so.
              start.hm += 2e-9 - c.min_fh;
              res.warnings.push_back(fmt::format("run {}: the initial attitude touches the disk (spacing {:.3f} nm at x "
                                                 "{:.4f} mm, y {:.4f} mm); the search starts from hm {:.3f} nm instead",
                                                 c.index, c.min_fh * 1e9, c.min_x * 1e3, c.min_y * 1e3,
                                                 start.hm * 1e9));
              spacing_min(c, start);
            }
            c.attitude = start;
            const auto gas = gas_for(run, c.altitude);
            if (!(c.min_fh > 0) && !allows_contact) {
              fail(c, fmt::format("failed: the slider touches the disk at this attitude (spacing {:.3f} nm at x {:.4f} "
                                  "mm, y {:.4f} mm) and no contact model is active",
                                  c.min_fh * 1e9, c.min_x * 1e3, c.min_y * 1e3));
              continue;
            }
            const DiskMotion motion{c.rpm * units::rpm, c.radius, c.skew_deg * units::deg, g.length / 2, g.width / 2};
            const FlowFactor flow = flow_for(run);
            const ConvectionScheme scheme = scheme_for(run.ischeme);
            if (fly_height) {
              SteadyOptions so;
              so.load_tolerance = run.emax;  // in (0, 0.1], checked when read
              so.reynolds = solver_opts;
              std::unique_ptr<SteadySolver> own;
              const SteadySolver* solver = nullptr;
              const ContactLoads* contact = nullptr;
              SteadyReport sr;
              const core::Grid2D* grid = &initial;
              AdaptiveSteadyResult ar;
              if (adaptive) {
                AdaptiveSteadyOptions ao;
                ao.passes = opt.adapt_passes;
                ao.grid = adapt_options;
                ar = solve_steady_adaptive(*surface, g, initial, motion, gas, flow, scheme, start, load, so, ao,
                                           [&](SteadySolver& s) {
                                             s.set_drag(drag_for(run));
                                             if (auto* cl = contact_for(s.grid().grid, motion))
                                               s.set_extra_loads(cl->model(), cl->settings()), contact = cl;
                                           });
                sr = ar.report;
                solver = ar.solver.get();
                grid = &ar.grid();
                c.adapted = ar.passes.size() > 1;
              } else {
                own = std::make_unique<SteadySolver>(base_geometry(), g, motion, gas, flow, scheme);
                own->set_drag(drag_for(run));
                if (auto* cl = contact_for(initial, motion)) own->set_extra_loads(cl->model(), cl->settings()), contact = cl;
                sr = own->solve(start, load, so);
                solver = own.get();
              }
              if (sr.converged() && (ar.flat_restart || sr.flat_restart))
                res.warnings.push_back(fmt::format(
                    "run {}: from the initial attitude (hm {:.3f} nm, pitch {:.2f} urad, roll {:.2f} urad) a solve "
                    "stalled and was done again from the flat slider (pitch and roll 0), {}",
                    c.index, start.hm * 1e9, start.pitch * 1e6, start.roll * 1e6,
                    ar.flat_restart ? ar.flat_restart_note : sr.message));
              c.solved_attitude = true;
              c.attitude = sr.attitude;
              c.imbalance = sr.imbalance, c.attitude_iterations = sr.iterations, c.reynolds_solves = sr.reynolds_solves;
              c.iterations = sr.cycles, c.seconds = sr.seconds, c.residual = sr.loads.reynolds.residual;
              const Attitude solved = sr.attitude;
              spacing_min(c, solved);
              if (!sr.converged()) {
                fail(c, fmt::format("failed: attitude not found ({}; imbalance {:.2e})", sr.message, sr.imbalance));
                continue;
              }
              c.ok = true;
              c.status = "converged";
              const auto& b = sr.loads;
              take_air_loads(c, b);
              contact_results(c, g, contact, solved);
              film_warning(c, b.film_clamped);
              std::vector<double> Ps = solver->last_pressure();
              if (run.istiff) {
                try {
                  c.stiffness = solver->stiffness(solved, load, Ps, so);
                  c.has_stiffness = true;
                } catch (const Error& e) {
                  res.warnings.push_back(fmt::format("run {}: stiffness not computed: {}", c.index, one_line(e.what())));
                }
              }
              if (!adaptive) P = Ps;
              save_fields(c, g, *grid, Ps);
              if (flow_files) {  // the solver keeps no problem of its own at the solved attitude: one is made
                const double h = film_scale(solved, c.min_fh);
                save_flow(c, g, gas, run_problem(solver->grid(), g, solved, motion, gas, flow, scheme, h, allows_contact),
                          h, Ps);
              }
              last_grid = *grid;
              res.cases.push_back(c);
              emit(c);
              continue;
            }
            // Fixed attitude: solve on the initial grid; with iadpt, adapt to that solution and solve again.
            const double href = film_scale(att, c.min_fh);
            const GridGeometry* geo = &base_geometry();
            std::vector<double> Pf = adaptive ? std::vector<double>{} : P;
            ReynoldsProblem problem;
            SolveReport rep;
            std::size_t clamped = 0;
            bool ok = true;
            for (int pass = 0; pass <= (adaptive ? opt.adapt_passes : 0); ++pass) {
              if (pass > 0) {
                geo = &geometry_for(adapt_grid(geo->grid, Pf, initial.nx(), initial.ny(), g, adapt_options));
                Pf.clear();
                c.adapted = true;
              }
              try {
                problem = run_problem(*geo, g, att, motion, gas, flow, scheme, href, allows_contact, &clamped);
              } catch (const ConfigError& e) {
                fail(c, fmt::format("failed: {}", e.what()));
                ok = false;
                break;
              }
              rep = solve_reynolds(problem, Pf, solver_opts);
              c.iterations += rep.iterations, c.seconds += rep.seconds;
              c.residual = rep.residual;
              if (!rep.converged()) {
                fail(c, fmt::format("failed: the Reynolds solver {} (residual {:.2e}) {}", to_string(rep.status),
                                    rep.residual, rep.message));
                ok = false;
                break;
              }
            }
            if (!ok) {
              P.clear();
              continue;
            }
            c.ok = true;
            c.status = "converged";
            BearingLoads b;
            set_air_bearing_loads(ReynoldsOperator(problem), Pf, g, gas, href, load, b, drag_for(run));
            take_air_loads(c, b);
            ContactLoads* fixed_contact = contact_for(geo->grid, motion);
            contact_results(c, g, fixed_contact, att);
            film_warning(c, clamped);
            if (run.istiff) {
              // The stiffness at the given attitude, as a fly-height run gives it at the solved one.
              try {
                SteadySolver stiff(*geo, g, motion, gas, flow, scheme);
                stiff.set_drag(drag_for(run));
                if (fixed_contact) stiff.set_extra_loads(fixed_contact->model(), fixed_contact->settings());
                SteadyOptions so;
                so.reynolds = solver_opts;
                c.stiffness = stiff.stiffness(att, load, Pf, so);
                c.has_stiffness = true;
              } catch (const Error& e) {
                res.warnings.push_back(fmt::format("run {}: stiffness not computed: {}", c.index, one_line(e.what())));
              }
            }
            if (!adaptive) P = Pf;
            save_fields(c, g, geo->grid, Pf);
            if (flow_files) save_flow(c, g, gas, problem, href, Pf);
            last_grid = geo->grid;
            res.cases.push_back(c);
            emit(c);
          } catch (const core::Interrupted& e) {
            // Ctrl-C or SIGTERM (polled between V-cycles): the finished rows stay, result.dat and result.json say
            // where the job stopped, and the tool exits with the signal's status.
            const std::string where = fmt::format(
                "run {} of {} (radius {:.3f} mm, skew {:.3f} deg, {:.0f} rpm, altitude {:.0f} m{})", c.index, total_runs,
                c.radius * 1e3, c.skew_deg, c.rpm, c.altitude,
                c.variant == "base" ? std::string() : ", sensitivity case " + c.variant);
            const std::string done = c.index == 1   ? std::string("no run was finished")
                                     : c.index == 2 ? std::string("run 1 is complete above")
                                                    : fmt::format("runs 1-{} are complete above", c.index - 1);
            const std::string note =
                fmt::format("{} during {}: {}; {} run(s) not solved", e.what(), where, done, total_runs - c.index + 1);
            try {  // the stop must reach the tool whatever the disk says
              write_trailer();
              dat.print("the job stopped: {}\n", note);
              dat.close();
              csv.close();
              write_json(note);
            } catch (const std::exception&) {
            }
            throw core::Interrupted(e.signal(),
                                    fmt::format("{} during {}; {} finished run(s) are in {} (result.dat, result.csv, "
                                                "result.json say where the job stopped)",
                                                e.what(), where, c.index - 1, (out / "").string()));
          } catch (const Error& e) {
            // A run that cannot be set up or solved (an air property out of range, a singular system, ...) is a
            // failed row; the job goes on with the next run.
            c.ok = false, c.has_stiffness = false;  // whatever the run had reached before it failed
            fail(c, fmt::format("failed: {}", e.what()));
            P.clear();
          }
        }
    last_slider = &g;
    last_surface = std::move(surface);
  }

  write_trailer();
  dat.close();
  csv.close();
  // Field files of the last run's grid (the reference writes its final grid) and slider.
  if (!last_surface) last_surface = std::make_unique<SurfaceModel>(g0);
  write_grid_files(out, *last_surface, last_grid, last_slider->length, res.written);
  res.written.push_back((out / "result.dat").string());
  res.written.push_back((out / "result.csv").string());
  write_json("");
  res.written.push_back((out / "result.json").string());
  return res;
}

// A job that stops on an error outside its runs still leaves result.dat, result.csv and result.json with a row
// marked failed that says why. Before its first run (unreadable or invalid input) the three replace any earlier
// job's; after it has started, the row is added to the rows already written and result.json (written at the end,
// and removed when the job started) says the job failed. Nothing is written when the output folder does not exist
// and was not asked for.
void write_failed_job(const FlyJobOptions& opt, const std::string& why, bool started) {
  const fs::path out = output_folder(opt);
  std::error_code ec;
  if (!opt.output_dir.empty()) fs::create_directories(out, ec);
  if (!fs::is_directory(out, ec)) return;
  try {
    const std::string status = "failed: " + one_line(why);
    const auto mode = started ? std::ios::app : std::ios::trunc;
    {
      std::ofstream dat(out / "result.dat", std::ios::binary | std::ios::out | mode);
      if (started)
        dat << "the job stopped:\n";
      else
        dat << "hdisim 0.1.0 fly job stopped before its first run (input error); no run was solved\n"
            << fmt::format("{:>4}  {}\n", "run", "status");
      dat << fmt::format("{:>4}  {}\n", 0, status);
    }
    {
      std::string header = csv_header(0);
      if (started) {  // the row follows the columns of the file's own header
        std::ifstream in(out / "result.csv");
        std::getline(in, header);
      }
      std::string row;
      std::size_t column = 0, start = 0;
      for (std::size_t k = 0; k <= header.size(); ++k) {
        if (k < header.size() && header[k] != ',') continue;
        const auto name = header.substr(start, k - start);
        row += column ? "," : "";
        row += name == "run" ? std::string("0") : name == "status" ? csv_text(status) : std::string();
        ++column, start = k + 1;
      }
      std::ofstream csv(out / "result.csv", std::ios::binary | std::ios::out | mode);
      if (!started) csv << header << "\n";
      csv << row << "\n";
    }
    auto f = fmt::output_file((out / "result.json").string());
    f.print("{{\n  \"program\": \"hdisim 0.1.0\",\n  \"ok\": false,\n  \"error\": {},\n  \"runs\": [\n    {{\"run\": 0, "
            "\"ok\": false, \"status\": {}}}\n  ]\n}}\n",
            json_text(one_line(why)), json_text(status));
  } catch (const std::exception&) {
    // the error itself is what the user needs to see; an unwritable folder adds nothing to it
  }
}
}  // namespace

FlyJobResult run_fly_job(const FlyJobOptions& opt) {
  bool started = false;
  try {
    return fly_job(opt, started);
  } catch (const Error& e) {
    write_failed_job(opt, e.what(), started);
    throw;
  } catch (const std::bad_alloc&) {
    write_failed_job(opt, "out of memory (the case needs more memory than this machine gives)", started);
    throw;
  }
}

std::string FlyJobResult::report() const {
  std::string s;
  for (const auto& w : warnings) s += fmt::format("warning: {}\n", w);
  for (const auto& c : cases) {
    s += fmt::format("run {}: radius {:.3f} mm, skew {:.3f} deg, {:.0f} rpm, altitude {:.0f} m{}\n", c.index,
                     c.radius * 1e3, c.skew_deg, c.rpm, c.altitude,
                     c.variant == "base" ? std::string() : "; sensitivity case " + c.variant);
    s += fmt::format("  attitude hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad: {}\n", c.attitude.hm * 1e9,
                     c.attitude.pitch * 1e6, c.attitude.roll * 1e6, c.status);
    if (!c.ok) continue;
    s += fmt::format("  air bearing force {:.5f} g (positive {:.5f} g, suction {:.5f} g), centre ({:.4f}, {:.4f}) mm\n",
                     c.force / units::gram_force, c.force_pos / units::gram_force, c.force_neg / units::gram_force,
                     c.xc * 1e3, c.yc * 1e3);
    s += fmt::format("  torques about the load point: pitch {:.5f} uN m, roll {:.5f} uN m; peak pressure {:.3f} atm\n",
                     c.pitch_torque / units::uNm, c.roll_torque / units::uNm, c.p_max / 101325.0);
    s += fmt::format("  air drag ({:.4f}, {:.4f}) mN; its torques about the load point: pitch {:.5f} uN m, roll {:.5f} "
                     "uN m\n",
                     c.drag_x * 1e3, c.drag_y * 1e3, c.shear_pitch_torque / units::uNm,
                     c.shear_roll_torque / units::uNm);
    if (c.has_contact)
      s += fmt::format("  asperity contact force {:.5f} g (torques pitch {:.5f}, roll {:.5f} uN m), friction {:.5f} g, "
                       "real area {:.4f} um2, peak contact pressure {:.4g} atm\n",
                       c.contact_force / units::gram_force, c.contact_pitch_torque / units::uNm,
                       c.contact_roll_torque / units::uNm, c.friction_force / units::gram_force,
                       c.real_contact_area * 1e12, c.contact_p_max / 101325.0);
    if (c.has_imf)
      s += fmt::format("  intermolecular force {:.5f} g (torques pitch {:.5f}, roll {:.5f} uN m)\n",
                       c.imf_force / units::gram_force, c.imf_pitch_torque / units::uNm,
                       c.imf_roll_torque / units::uNm);
    if (c.has_contact || c.has_imf)
      s += fmt::format("  total force (air + contact + intermolecular) {:.5f} g\n", c.total_force() / units::gram_force);
    s += "  fly height at the points of interest:";
    for (double h : c.poi_fh) s += fmt::format(" {:.3f}", h * 1e9);
    s += fmt::format(" nm; minimum {:.3f} nm at ({:.4f}, {:.4f}) mm\n", c.min_fh * 1e9, c.min_x * 1e3, c.min_y * 1e3);
    if (c.solved_attitude)
      s += fmt::format("  fly height solution: {} attitude updates, {} Reynolds solves, {} V-cycles, load imbalance "
                       "{:.1e}, {:.3f} s\n",
                       c.attitude_iterations, c.reynolds_solves, c.iterations, c.imbalance, c.seconds);
    else
      s += fmt::format("  solver: {} V-cycles, relative residual {:.2e}, {:.3f} s\n", c.iterations, c.residual, c.seconds);
    if (c.has_stiffness) {
      s += "  stiffness (g, uN m per nm, urad):\n";
      for (const auto& row : c.stiffness) s += fmt::format("    {:>10.4f} {:>10.4f} {:>10.4f}\n", row[0], row[1], row[2]);
    }
  }
  for (const auto& f : written) s += fmt::format("wrote {}\n", f);
  return s;
}

}  // namespace hdi::simulation
