// The shock job: DynLULS.def's Shock Menu and Disk Modeling sections, the FE disk coupled to the dynamic flying
// job, shock.dat / shock.csv / shock.json (shock_job.hpp).
#include "hdi/simulation/shock_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>

#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "json_io.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The lines of a file and a cursor over them, with numbers read as the Fortran list-directed input reads them
// (1E-007, 1.0D-7).
struct Lines {
  std::string path;
  std::vector<std::string> text;
  int at = 0;  // 0-based index of the next line

  // The banner line "****...<name>...****" (a line with the name in other text is not a banner).
  int find(const std::string& banner) const {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i].find("***") != std::string::npos && lower(text[i]).find(lower(banner)) != std::string::npos)
        return static_cast<int>(i);
    return -1;
  }
  // The next line's numbers, `names` naming them; at least names.size() values (extra ones ignored).
  std::vector<double> values(const std::vector<std::string>& names) {
    if (at >= static_cast<int>(text.size()))
      throw InputError(path, at + 1, names.front(), "expected a line of " + std::to_string(names.size()) +
                                                        " values, found the end of the file");
    std::istringstream ls(text[static_cast<std::size_t>(at)]);
    std::vector<double> v;
    for (std::string word; ls >> word && v.size() < names.size();) {
      std::string w = word;
      for (char& c : w)
        if (c == 'd' || c == 'D') c = 'E';
      char* end = nullptr;
      const double x = std::strtod(w.c_str(), &end);
      if (w.empty() || end != w.c_str() + w.size() || !std::isfinite(x))
        throw InputError(path, at + 1, names[v.size()], "expected a number, found '" + word + "'");
      v.push_back(x);
    }
    if (v.size() < names.size()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : " ") + n;
      throw InputError(path, at + 1, names[v.size()],
                       fmt::format("expected {} values ({}), found {}", names.size(), all, v.size()));
    }
    ++at;
    return v;
  }
  void skip() { ++at; }
};

int integer(const Lines& l, int line, const std::string& field, double v, int lo, int hi) {
  if (v != std::floor(v) || v < lo || v > hi)
    throw InputError(l.path, line, field, fmt::format("expected a whole number from {} to {}, found {:g}", lo, hi, v));
  return static_cast<int>(v);
}

// The disk plane under the slider in the slider frame: h = z + gx (x - xr) + gy (y - yr).
struct DiskPlane {
  double z = 0, gx = 0, gy = 0;
  DiskPlane operator-(const DiskPlane& o) const { return {z - o.z, gx - o.gx, gy - o.gy}; }
};

// Where a slider-frame point is on the disk: radius and stationary angle (positive in the rotation direction,
// zero at the reference point), from the disk motion's own spindle centre and velocity (one sign convention).
struct DiskMap {
  airbearing::DiskMotion m;
  airbearing::Point2 c{}, er{}, et{};  // spindle centre, unit radial and unit tangent (rotation) at the reference
  double radius = 0, turn = 1;         // radius of the reference point; +1 counterclockwise in the slider frame
  explicit DiskMap(const airbearing::DiskMotion& motion) : m(motion) {
    c = m.spindle_centre();
    const double dx = m.x_ref - c.x, dy = m.y_ref - c.y;
    radius = std::hypot(dx, dy);
    er = {dx / radius, dy / radius};
    const auto v = m.velocity(m.x_ref, m.y_ref);
    const double vn = std::hypot(v.x, v.y);
    et = vn > 0 ? airbearing::Point2{v.x / vn, v.y / vn} : airbearing::Point2{-er.y, er.x};
    turn = er.x * et.y - er.y * et.x > 0 ? 1.0 : -1.0;
  }
  void locate(double x, double y, double& r, double& theta) const {
    const double px = x - c.x, py = y - c.y;
    r = std::hypot(px, py);
    const double cr = er.x * py - er.y * px, dt = er.x * px + er.y * py;
    theta = std::atan2(turn * cr, dt);
  }
  DiskPlane plane(const disk::DiskPointMotion& s) const {
    return {s.w, s.slope_r * er.x + s.slope_t * et.x, s.slope_r * er.y + s.slope_t * et.y};
  }
};


}  // namespace

ShockSections read_shock_sections(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the DynLULS.def (the Shock Menu and Disk Modeling sections)");
  return parse_shock_sections(path, {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
}

ShockSections parse_shock_sections(const std::string& path, const std::string& text) {
  Lines l;
  l.path = path;
  {
    std::istringstream in(text);
    for (std::string s; std::getline(in, s);) {
      if (!s.empty() && s.back() == '\r') s.pop_back();
      l.text.push_back(s);
    }
  }
  ShockSections r;
  const int shock = l.find("Shock Menu");
  if (shock < 0) throw InputError(path, 0, "Shock Menu", "expected the banner line of the Shock Menu section");
  r.shock_line = shock + 1;
  l.at = shock + 2;  // banner, label line
  const auto sv = l.values({"shmod", "sttime", "pulsewid", "magnitude", "tconst"});
  try {
    r.shock.mode = disk::shock_mode_from_code(integer(l, l.at, "shmod", sv[0], 0, 5), "shmod");
  } catch (const ConfigError& e) {
    throw InputError(path, l.at, "shmod", e.what());
  }
  r.shock.start_time = sv[1], r.shock.pulse_width = sv[2];
  r.shock.magnitude = sv[3] * units::standard_gravity, r.shock.time_constant = sv[4];
  const int shock_values_line = l.at;
  if (r.shock.mode == disk::ShockMode::Table) {
    const auto table = disk::read_shock_table((fs::path(path).parent_path() / "shock_data.dat").string());
    r.shock.table_times = table.table_times, r.shock.table_accelerations = table.table_accelerations;
  }
  if (auto p = r.shock.validate(); !p.empty()) throw InputError(path, shock_values_line, "pulsewid", p.front());

  const int dm = l.find("Disk Modeling");
  if (dm < 0) throw InputError(path, 0, "Disk Modeling", "expected the banner line of the Disk Modeling section");
  r.disk_line = dm + 1;
  l.at = dm + 2;
  const auto o = l.values({"disk_opt", "ramp_opt", "data_opt"});
  r.disk_model = integer(l, l.at, "disk_opt", o[0], 0, 1) == 1;
  r.ramp_option = integer(l, l.at, "ramp_opt", o[1], 0, 2);
  r.disk_history = integer(l, l.at, "data_opt", o[2], 0, 1) == 1;
  const int options_line = l.at;
  auto& d = r.disk;
  l.skip();
  const int geometry_line = l.at + 1;
  const auto g = l.values({"ri_disk", "ro_disk", "th_disk"});
  d.inner_radius = g[0], d.outer_radius = g[1], d.thickness = g[2];
  l.skip();
  const int material_line = l.at + 1;
  const auto m = l.values({"E_disk", "nu_disk", "den_disk"});
  d.youngs_modulus = m[0], d.poisson_ratio = m[1], d.density = m[2];
  l.skip();
  const auto rp = l.values({"x_ramp", "ramp_ang", "ramp_clr"});
  r.ramp_x = rp[0], r.ramp_angle = rp[1] * units::deg, r.ramp_clearance = rp[2];
  l.skip();
  const auto e = l.values({"rad_elem", "ang_elem"});
  d.radial_elements = integer(l, l.at, "rad_elem", e[0], 1, 10000);
  d.angular_elements = integer(l, l.at, "ang_elem", e[1], 3, 100000);
  l.skip();
  const auto nb = l.values({"disk_nb_1", "disk_nb_2"});
  // v6.4's reading of the disk pair: gamma and 2 beta (docs/disk.md)
  d.newmark_gamma = nb[0], d.newmark_beta = 0.5 * nb[1];
  const int newmark_line = l.at;
  l.skip();
  const auto rd = l.values({"disk_M_damp", "disk_K_damp"});
  d.rayleigh_alpha = rd[0], d.rayleigh_beta = rd[1];
  const int rayleigh_line = l.at;
  if (r.disk_model) {
    if (auto p = d.validate(); !p.empty()) {
      // the line and legacy name of the first field FeDiskParams refuses
      const std::string& f = p.front();
      struct Field {
        const char* ours;
        const char* legacy;
        int line;
      };
      const Field fields[] = {{"inner_radius", "ri_disk", geometry_line}, {"outer_radius", "ro_disk", geometry_line},
                              {"thickness", "th_disk", geometry_line},    {"youngs_modulus", "E_disk", material_line},
                              {"poisson_ratio", "nu_disk", material_line}, {"density", "den_disk", material_line},
                              {"newmark_gamma", "disk_nb_1", newmark_line}, {"newmark_beta", "disk_nb_2", newmark_line},
                              {"rayleigh_alpha", "disk_M_damp", rayleigh_line},
                              {"rayleigh_beta", "disk_K_damp", rayleigh_line}};
      for (const Field& fd : fields)
        if (f.find(fd.ours) != std::string::npos) throw InputError(path, fd.line, fd.legacy, f);
      throw InputError(path, r.disk_line, "Disk Modeling", f);
    }
  }
  if (r.ramp_option != 0)
    throw InputError(path, options_line, "ramp_opt", "not yet supported by hdi shock: disk-ramp contact (give 0)");
  if (r.disk_history && !r.disk_model)
    throw InputError(path, options_line, "data_opt", "the disk history (data_opt = 1) needs the disk model (disk_opt = 1)");
  return r;
}

std::string ShockJobResult::report() const {
  std::string r = dynamic.report();
  const auto& s = summary;
  r += fmt::format("  shock: peak spacing loss {:.4f} nm at {:.6g} s, minimum clearance {:.4f} nm at {:.6g} s\n",
                   s.max_spacing_loss * 1e9, s.max_spacing_loss_time, s.min_clearance * 1e9, s.min_clearance_time);
  if (s.lifted_off) r += fmt::format("  lifted off at {:.6g} s ({:.1f} G)\n", s.lift_off_time, s.lift_off_g);
  if (s.struck) r += fmt::format("  struck the disk at {:.6g} s\n", s.strike_time);
  return r;
}

ShockJobResult run_shock_job(const ShockJobOptions& opt) {
  if (!opt.dynamic.restart.empty()) throw ConfigError("shock job: a restart is not supported (the disk's state)");
  const fs::path case_dir =
      fs::is_directory(opt.dynamic.case_path) ? fs::path(opt.dynamic.case_path) : fs::path(opt.dynamic.case_path).parent_path();
  const std::string shock_path = opt.shock_file.empty() ? (case_dir / "DynLULS.def").string() : opt.shock_file;
  const ShockSections sec = read_shock_sections(shock_path);
  const disk::Shock shock(sec.shock);
  constexpr double g0 = units::standard_gravity;

  ShockJobResult result;
  ShockSummary& sum = result.summary;
  std::unique_ptr<disk::FeDisk> fe;
  std::unique_ptr<DiskMap> map;
  std::unique_ptr<airbearing::SurfaceModel> surface;
  const airbearing::SliderGeometry* slider = nullptr;
  DiskPlane plane, plane0;  // the disk under the slider now (film level) and at the start
  double dt = 0, prev_force = 0, prev_time = 0;
  FILE* dat = nullptr;
  FILE* csv = nullptr;
  const fs::path out = opt.dynamic.output_dir.empty() ? case_dir : fs::path(opt.dynamic.output_dir);
  const fs::path history_dir = out / "disk_history";
  detail::Json series = detail::Json::array();  // disk.vtk.series: ParaView's list of the snapshots and times
  auto write_series = [&] {
    if (!series.empty())
      detail::write_json_file(history_dir / "disk.vtk.series", {{"file-series-version", "1.0"}, {"files", series}});
  };

  DynamicJobOptions dyn = opt.dynamic;
  dyn.prepare = [&](DynamicSolver& solver, const airbearing::SliderGeometry& s, const airbearing::DiskMotion& motion,
                    const DynamicSuspensionParams&) {
    slider = &s;
    surface = std::make_unique<airbearing::SurfaceModel>(s);
    map = std::make_unique<DiskMap>(motion);
    dt = solver.options().dt;
    solver.set_base_acceleration([&shock](double t) { return shock.acceleration(t); });
    if (sec.disk_model) {
      disk::FeDiskParams p = sec.disk;
      p.angular_speed = motion.omega;
      if (!(map->radius > p.inner_radius && map->radius < p.outer_radius))
        throw InputError(shock_path, sec.disk_line, "ri_disk",
                         fmt::format("the slider's radius {:g} m is not on the disk ({:g} to {:g} m)", map->radius,
                                     p.inner_radius, p.outer_radius));
      fe = std::make_unique<disk::FeDisk>(p);
      const double xr = motion.x_ref, yr = motion.y_ref;
      solver.set_disk_height([&plane, &plane0, xr, yr](double x, double y, double) {
        const DiskPlane d = plane - plane0;
        return d.z + d.gx * (x - xr) + d.gy * (y - yr);
      });
    }
    fs::create_directories(out);
    if (sec.disk_history) fs::create_directories(history_dir);
    dat = std::fopen((out / "shock.dat").string().c_str(), "w");
    csv = std::fopen((out / "shock.csv").string().c_str(), "w");
    if (!dat || !csv) throw Error("cannot write shock.dat / shock.csv in " + out.string());
    std::fprintf(csv, "step,time_s,acceleration_m_per_s2,disk_z_m,disk_pitch_rad,disk_roll_rad,spacing_te_m,"
                      "min_clearance_m,force_N\n");
  };
  // The disk's load: the air bearing's reaction at its centre of force
  auto disk_loads = [&](const DynamicState& st) {
    double r, th;
    map->locate(st.loads.xc, st.loads.yc, r, th);
    return std::vector<disk::DiskLoad>{disk::DiskLoad{r, th - fe->rotation_angle(), -st.loads.force}};
  };
  dyn.on_step = [&](long step, const DynamicSolver& solver) {
    const DynamicState& st = solver.state();
    if (fe && step == 0) {
      // the stationary-frame steady state under the initial bearing force: the film's reference
      const auto loads = disk_loads(st);
      const auto ss = fe->steady_state(loads, shock.acceleration(st.time));
      if (!ss.ok) throw NumericalError("shock job: the disk's steady state: " + ss.message);
      fe->set_state(st.time, ss.u, ss.v, loads, shock.acceleration(st.time));
      plane0 = plane = map->plane(fe->sample_stationary(map->radius, 0.0));
    }
    // the row of this level: the disk under the slider relative to its start, the spacings over the disk
    const DiskPlane d = plane - plane0;
    const double xr = map->m.x_ref, yr = map->m.y_ref;
    auto disk_at = [&](double x, double y) { return d.z + d.gx * (x - xr) + d.gy * (y - yr); };
    const double L = slider->length, W = slider->width;
    // nominal spacing: the slider's nominal plane at the trailing-edge centre (hm) over the disk there
    const double spacing_te = st.attitude.hm - disk_at(L, 0.5 * W);
    double clearance = spacing_te;
    for (const auto& p : slider->points_of_interest)
      clearance = std::min(clearance, surface->spacing(st.attitude, p.x, p.y) - disk_at(p.x, p.y));
    const double a = shock.acceleration(st.time);
    // disk pitch and roll in the slider attitude's sense (spacing = hm + pitch (L - x) + roll (W/2 - y))
    const double pitch = -d.gx, roll = -d.gy;
    if (step == 0) {
      sum.initial_spacing = spacing_te, sum.min_clearance = clearance;
    }
    if (sum.initial_spacing - spacing_te > sum.max_spacing_loss)
      sum.max_spacing_loss = sum.initial_spacing - spacing_te, sum.max_spacing_loss_time = st.time;
    if (clearance < sum.min_clearance) sum.min_clearance = clearance, sum.min_clearance_time = st.time;
    if (!sum.lifted_off && st.loads.force <= 0) {
      // the zero of the force, linear between this level and the one before
      double t0 = st.time;
      if (step > 0 && prev_force > 0) t0 = prev_time + (st.time - prev_time) * prev_force / (prev_force - st.loads.force);
      sum.lifted_off = true, sum.lift_off_time = t0, sum.lift_off_g = shock.acceleration(t0) / g0;
    }
    prev_force = st.loads.force, prev_time = st.time;
    if (!sum.struck && clearance <= 0) sum.struck = true, sum.strike_time = st.time;
    sum.max_disk_displacement = std::max(sum.max_disk_displacement, std::abs(d.z));
    sum.max_acceleration_g = std::max(sum.max_acceleration_g, std::abs(a) / g0);
    if (fe && sec.disk_history && step % opt.dynamic.output_every == 0) {
      // data_opt = 1: the whole disk at every output step, VTK for ParaView, with a .series file of the times
      const std::string name = fmt::format("disk_{:07d}.vtk", step);
      fe->write_vtk((history_dir / name).string());
      series.push_back({{"name", name}, {"time", st.time}});
    }
    if (step % opt.dynamic.output_every == 0) {
      // 5.1 shock.dat: time [s], acceleration [G], disk z [mm], disk roll and pitch [rad] (4.21's roll sign)
      std::fprintf(dat, "%17.9E %17.9E %17.9E %17.9E %17.9E\n", st.time, a / g0, d.z / units::mm, -roll, pitch);
      std::fprintf(csv, "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", step, st.time, a, d.z, pitch, roll,
                   spacing_te, clearance, st.loads.force);
      std::fflush(dat), std::fflush(csv);
    }
    // advance the disk to the next level with this level's bearing force (one step of lag on the disk)
    if (fe) {
      const auto rep = fe->step(dt, disk_loads(st), shock.acceleration(st.time + dt));
      if (!rep.ok) throw NumericalError("shock job: the disk step: " + rep.message);
      plane = map->plane(fe->sample_stationary(map->radius, 0.0));
    }
  };
  try {
    result.dynamic = run_dynamic_job(dyn);
  } catch (...) {
    if (dat) std::fclose(dat);
    if (csv) std::fclose(csv);
    write_series();  // an interrupted run keeps the snapshots it wrote
    throw;
  }
  write_series();
  if (dat) std::fclose(dat);
  if (csv) std::fclose(csv);
  // a step that failed because the film closed somewhere (a face or cell spacing <= 0: "film.east_h[..] = -..."),
  // or with the slider in the disk, is the strike: no contact model carries the slider through it yet
  const std::string& why = result.dynamic.message;
  if (result.dynamic.status == DynamicJobResult::Status::Failed && !sum.struck &&
      (why.find("film.") != std::string::npos || why.find("disk") != std::string::npos))
    sum.struck = true, sum.strike_time = result.dynamic.final_state.time + dt;
  result.dynamic.written.push_back((out / "shock.dat").string());
  result.dynamic.written.push_back((out / "shock.csv").string());
  if (!series.empty())
    result.dynamic.written.push_back((history_dir / "disk.vtk.series").string());  // it lists the snapshots
  {
    using detail::Json, detail::number_or_null;
    const fs::path jp = out / "shock.json";
    auto& prov = result.dynamic.provenance;
    Json j = Json::object();
    j["program"] = prov.program;
    j["status"] = to_string(result.dynamic.status);
    j["message"] = result.dynamic.message;
    j["shock"] = {{"file", shock_path},
                  {"mode", disk::to_string(sec.shock.mode)},
                  {"start_s", number_or_null(sec.shock.start_time)},
                  {"pulse_width_s", number_or_null(sec.shock.pulse_width)},
                  {"magnitude_G", number_or_null(sec.shock.magnitude / g0)},
                  {"time_constant_s", number_or_null(sec.shock.time_constant)}};
    if (sec.disk_model)
      j["disk"] = {{"model", "finite elements (bicubic Hermite Kirchhoff plate)"},
                   {"radial_elements", sec.disk.radial_elements},
                   {"angular_elements", sec.disk.angular_elements},
                   {"coupling", "staggered: the disk first, with the bearing force of the step before"}};
    else
      j["disk"] = {{"model", "rigid"}};
    auto when = [&](bool happened, double v) { return happened ? number_or_null(v) : Json(nullptr); };
    j["initial_spacing_m"] = number_or_null(sum.initial_spacing);
    j["max_spacing_loss_m"] = number_or_null(sum.max_spacing_loss);
    j["max_spacing_loss_time_s"] = number_or_null(sum.max_spacing_loss_time);
    j["min_clearance_m"] = number_or_null(sum.min_clearance);
    j["min_clearance_time_s"] = number_or_null(sum.min_clearance_time);
    j["lifted_off"] = sum.lifted_off;
    j["lift_off_time_s"] = when(sum.lifted_off, sum.lift_off_time);
    j["lift_off_G"] = when(sum.lifted_off, sum.lift_off_g);
    j["struck"] = sum.struck;
    j["strike_time_s"] = when(sum.struck, sum.strike_time);
    j["peak_contact_pressure_Pa"] = nullptr;  // no contact model yet
    j["max_disk_displacement_m"] = number_or_null(sum.max_disk_displacement);
    j["max_acceleration_G"] = number_or_null(sum.max_acceleration_g);
    j["provenance"] = detail::provenance_json(prov, false);
    detail::write_json_file(jp, j);
    result.dynamic.written.push_back(jp.string());
    // provenance.json again, with the shock's input and files
    prov.add_input("shock and disk sections (DynLULS.def)", shock_path);
    prov.outputs = result.dynamic.written;
    write_provenance(out, prov);
  }
  return result;
}

}  // namespace hdi::simulation
