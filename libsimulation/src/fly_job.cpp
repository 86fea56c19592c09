#include "hdi/simulation/fly_job.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <memory>
#include <new>

#include "field_files.hpp"
#include "fly_run.hpp"
#include "fly_setup.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/result_writers.hpp"
#include "hdi/simulation/vtk_files.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace airbearing;

namespace {
// Geometry only (CML Air manual 4.2: x.dat, y.dat and geom.dat over the grid), plus the picture of the rails and,
// in result.dat, the spacing at the points of interest and the smallest one at the initial attitude.
void write_geometry_only(const detail::FlyCase& fc, FlyJobResult& res) {
  const auto& out = fc.out;
  const auto& g0 = fc.slider;
  const auto& att = fc.attitude;
  const SurfaceModel surface(g0);
  detail::write_grid_files(out, surface, fc.initial, g0.length, res.written);
  {
    auto svg = fmt::output_file((out / "rails.svg").string());
    svg.print("{}", rails_svg(surface));
  }
  const auto m = surface.min_spacing(att);
  auto dat = fmt::output_file((out / "result.dat").string());
  dat.print("{} geometry only (isolv = 2); grid {} x {}; attitude hm {:.5E} m, pitch {:.5E} rad, roll "
            "{:.5E} rad\n",
            core::program_name(), fc.initial.nx(), fc.initial.ny(), att.hm, att.pitch, att.roll);
  dat.print("fly heights at the points of interest (nm):\n");
  for (const auto& p : g0.points_of_interest) dat.print(" {:>10.4f}", surface.spacing(att, p.x, p.y) * 1e9);
  dat.print("\nminimum spacing {:.4f} nm at ({:.4f}, {:.4f}) mm (exact geometry)\n", m.h * 1e9, m.x * 1e3, m.y * 1e3);
  dat.close();
  for (const char* f : {"rails.svg", "result.dat"}) res.written.push_back((out / f).string());
}

// The field files of a finished run: the picture and pressures, the contact maps and the flow (isave,
// output_shear). A converged run stays converged when its flow files cannot be made: said instead.
void write_run_fields(const detail::FlyCase& fc, const detail::SliderRuns& runs, const FlyCaseResult& c,
                      const detail::RunOutput& o, FlyJobResult& res) {
  const auto& run = fc.run;
  detail::RunFields rf;
  rf.index = c.index;
  rf.grid = o.grid;
  rf.pressure = &o.pressure;
  rf.attitude = c.attitude;
  if (o.shear) rf.flow_unit = o.shear->flow_unit;
  rf.title = fmt::format("run {}{}: radius {:.3f} mm, skew {:.3f} deg, {:.0f} rpm; hm {:.3f} nm, pitch {:.2f} urad, "
                         "roll {:.2f} urad; (p - pa)/pa",
                         c.index, c.variant == "base" ? std::string() : " (" + c.variant + ")", c.radius * 1e3,
                         c.skew_deg, c.rpm, c.attitude.hm * 1e9, c.attitude.pitch * 1e6, c.attitude.roll * 1e6);
  detail::write_pressure_files(fc.out, runs.surface(), runs.slider(), rf, run.isave != 0, res.written);
  if (run.isave)
    detail::write_contact_files(fc.out, rf, o.contact ? &*o.contact : nullptr, fc.contact.asperity,
                                fc.contact.surface_forces, res.written);
  if (!o.shear || !(run.isave || run.output_shear)) return;
  try {
    detail::write_flow_files(fc.out, runs.slider().length, rf, *o.shear, run.isave != 0, run.output_shear != 0,
                             res.written);
  } catch (const Error& e) {
    res.warnings.push_back(fmt::format("run {}: mass flow / shear files not written: {}", c.index, one_line(e.what())));
  }
}

// The fields of a solved run in SI (FlyJobOptions::on_fields, the VTK files).
FlyRunFields run_fields(const detail::SliderRuns& runs, const FlyCaseResult& c, const detail::RunOutput& o) {
  FlyRunFields f;
  const auto& grid = *o.grid;
  const std::size_t nx = grid.nx(), ny = grid.ny();
  f.x = grid.x.nodes(), f.y = grid.y.nodes();
  f.ambient_pressure = o.gas.pressure;
  f.pressure.resize(nx * ny);
  for (std::size_t k = 0; k < f.pressure.size(); ++k) f.pressure[k] = o.pressure[k] * o.gas.pressure;
  f.spacing.resize(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) f.spacing[i + nx * j] = runs.surface().spacing(c.attitude, f.x[i], f.y[j]);
  f.surface_offset = sample_offset(runs.surface(), grid).values();
  f.contact_pressure.assign(nx * ny, 0.0), f.imf_pressure.assign(nx * ny, 0.0);
  if (o.contact) {
    if (o.contact->contact_pressure.values().size() == nx * ny) f.contact_pressure = o.contact->contact_pressure.values();
    if (o.contact->imf_pressure.values().size() == nx * ny) f.imf_pressure = o.contact->imf_pressure.values();
  }
  if (o.shear) {
    f.couette_x = o.shear->couette_x, f.poiseuille_x = o.shear->poiseuille_x;
    f.couette_y = o.shear->couette_y, f.poiseuille_y = o.shear->poiseuille_y;
  }
  return f;
}

// fieldsNN.vtr of a run: the fields at the nodes, SI names.
void write_run_vtk(const fs::path& out, const FlyCaseResult& c, const FlyRunFields& f, std::vector<std::string>& written) {
  std::vector<double> gauge(f.pressure);
  for (double& p : gauge) p -= f.ambient_pressure;
  std::vector<VtkField> fields{{"pressure_Pa", &f.pressure},
                               {"gauge_pressure_Pa", &gauge},
                               {"spacing_m", &f.spacing},
                               {"surface_offset_m", &f.surface_offset},
                               {"contact_pressure_Pa", &f.contact_pressure},
                               {"imf_pressure_Pa", &f.imf_pressure}};
  std::vector<double> sx, sy;
  if (!f.couette_x.empty()) {
    sx = f.node_shear_x(), sy = f.node_shear_y();
    fields.push_back({"shear_x_Pa", &sx});
    fields.push_back({"shear_y_Pa", &sy});
  }
  const auto name = (out / fmt::format("fields{:02d}.vtr", c.index)).string();
  write_vtr(name, f.x, f.y, fields, static_cast<double>(c.index));
  written.push_back(name);
}

// result.dat's signed identifier of a sensitivity case (its header lists them).
int sensitivity_id(const SensitivityCase& v) {
  static const std::pair<const char*, int> ids[] = {{"crown", 1},        {"camber", 2},       {"twist", 3},
                                                    {"load", 4},         {"pitch_torque", 5}, {"roll_torque", 6},
                                                    {"taper_length", 7}, {"taper_angle", 8},  {"base_recess", 9}};
  for (const auto& [name, id] : ids)
    if (v.parameter == name) return v.sign * id;
  return 0;
}

// The inputs, model choices and grid of a case, in its provenance record.
void record_case(const detail::FlyCase& fc, Provenance& p) {
  p.add_input(is_toml_name(fc.run_path) ? "case" : "run", fc.run_path);
  p.add_input("rail", fc.rail_path);
  if (fc.run.ioldg)
    for (const char* f : {"x.dat", "y.dat"}) p.add_input(f, (fc.folder / f).string());
  p.add_model("drag", std::string(to_string(fc.models.drag)));
  p.add_model("wall_corners", std::string(to_string(fc.models.wall_corners)));
  p.add_model("wall_visibility", std::string(to_string(fc.models.wall_visibility)));
  p.add_model("gravity_m_per_s2", fmt::format("{}", fc.models.gravity));
  p.add_model("flow", to_string(detail::flow_for(fc.run).model()));
  p.add_model("convection_scheme", to_string(detail::scheme_for(fc.run.ischeme)));
  p.add_model("solution", !fc.solves ? "geometry only" : fc.fly_height ? "fly height" : "fixed attitude");
  p.add_model("reynolds_solver", fc.solver.method == SolverOptions::Method::Direct ? "direct" : "multigrid");
  p.add_model("asperity_contact", fc.contact.asperity ? "on" : "off");
  p.add_model("intermolecular_forces", fc.contact.surface_forces ? "on" : "off");
  p.nx = fc.initial.nx(), p.ny = fc.initial.ny();
  p.grid = fmt::format("{} x {}{}{}", p.nx, p.ny,
                       fc.adaptive ? fmt::format(", adapted to each run ({} pass{})", fc.adapt_passes, fc.adapt_passes == 1 ? "" : "es")
                                   : "",
                       fc.accuracy > 0 ? fmt::format(", refined to an estimated error of {:g}", fc.accuracy) : "");
}

// The end of a job's record: the end time and the files written (provenance.json among them).
void finish_provenance(const fs::path& out, FlyJobResult& res) {
  if (res.provenance.end_time.empty()) res.provenance.finish();  // the time result.dat and result.json give
  res.provenance.outputs = res.written;
  res.provenance.outputs.push_back((out / "provenance.json").string());
  res.written.push_back(write_provenance(out, res.provenance));
}

FlyJobResult fly_job(const FlyJobOptions& opt, bool& started, Provenance& provenance) {
  FlyJobResult res;
  CallbackObserver observer;
  observer.run = opt.on_run;
  observer.warning = opt.on_warning;
  const detail::FlyCase fc = detail::set_up_fly_case(opt, res.warnings, observer);
  record_case(fc, provenance);
  res.provenance = provenance;
  res.run = fc.run;
  const auto& run = fc.run;
  const auto& out = fc.out;
  if (!fc.solves) {
    write_geometry_only(fc, res);
    finish_provenance(out, res);
    return res;
  }

  // result.dat, result.csv (and at the end result.json) are written run by run and flushed, so an interrupted job
  // keeps its finished runs.
  started = true;  // from here on result.dat holds this job's rows
  JobReporter reporter(JobReporter::steady_writers(out), observer);
  JobHeader header;
  header.fly_height = fc.fly_height;
  header.nx = fc.initial.nx(), header.ny = fc.initial.ny();
  header.adaptive = fc.adaptive;
  header.adapt_passes = fc.adapt_passes;
  header.contact_on = fc.contact.active();
  header.points_of_interest = fc.slider.points_of_interest.size();
  header.run = &res.run;
  header.slider = fc.slider;
  header.models = fc.models;
  reporter.begin(header);

  int index = 0;
  core::Grid2D last_grid = fc.initial;
  const SliderGeometry* last_slider = &fc.slider;
  std::unique_ptr<SurfaceModel> last_surface;
  std::vector<std::pair<double, std::string>> vtk_runs;  // fields.pvd: run number -> fieldsNN.vtr
  for (const auto& variant : fc.variants) {
    detail::SliderRuns runs(fc, variant);
    const SliderGeometry& g = variant.slider;
    for (std::size_t a = 0; a < fc.altitudes.size(); ++a)
      for (std::size_t q = 0; q < run.rpms.size(); ++q)
        for (std::size_t r : fc.radius_order) {
          FlyCaseResult c;
          c.index = ++index;
          c.variant = variant.label();
          c.radius = run.radii[r], c.skew_deg = run.skews_deg[r], c.rpm = run.rpms[q], c.altitude = fc.altitudes[a];
          c.radius_no = static_cast<int>(r) + 1, c.rpm_no = static_cast<int>(q) + 1;
          c.altitude_no = static_cast<int>(a) + 1, c.sensitivity = sensitivity_id(variant);
          c.models = fc.models;
          try {
            detail::RunOutput o;
            if (runs.solve(c, res.warnings, o)) {
              write_run_fields(fc, runs, c, o, res);
              if (fc.keep_fields) {
                const FlyRunFields f = run_fields(runs, c, o);
                if (opt.vtk) {
                  write_run_vtk(out, c, f, res.written);
                  vtk_runs.emplace_back(static_cast<double>(c.index), fs::path(res.written.back()).filename().string());
                  write_pvd((out / "fields.pvd").string(), vtk_runs);
                }
                if (opt.on_fields) try {
                    opt.on_fields(c, f);
                  } catch (const std::exception&) {  // the observer's trouble is not the job's
                  }
              }
              last_grid = *o.grid;
            }
            res.cases.push_back(c);
            reporter.run_done(c, fc.total_runs);
          } catch (const core::Interrupted& e) {
            // Ctrl-C or SIGTERM (polled between V-cycles): the finished rows stay, result.dat and result.json say
            // where the job stopped, and the tool exits with the signal's status.
            const std::string where = fmt::format(
                "run {} of {} (radius {:.3f} mm, skew {:.3f} deg, {:.0f} rpm, altitude {:.0f} m{})", c.index,
                fc.total_runs, c.radius * 1e3, c.skew_deg, c.rpm, c.altitude,
                c.variant == "base" ? std::string() : ", sensitivity case " + c.variant);
            const std::string done = c.index == 1   ? std::string("no run was finished")
                                     : c.index == 2 ? std::string("run 1 is complete above")
                                                    : fmt::format("runs 1-{} are complete above", c.index - 1);
            const std::string note = fmt::format("{} during {}: {}; {} run(s) not solved", e.what(), where, done,
                                                 fc.total_runs - c.index + 1);
            res.provenance.finish();
            reporter.stopped(res, note);
            try {  // the stop must reach the caller whatever the disk says
              for (const auto& f : reporter.paths()) res.written.push_back(f);
              finish_provenance(out, res);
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
            c.status = one_line(fmt::format("failed: {}", e.what()));
            res.cases.push_back(c);
            reporter.run_done(c, fc.total_runs);
            runs.forget_warm_start();
          }
        }
    last_slider = &g;
    last_surface = runs.release_surface();
  }

  // Field files of the last run's grid (the reference writes its final grid) and slider.
  if (!last_surface) last_surface = std::make_unique<SurfaceModel>(fc.slider, detail::surface_params_for(fc.models));
  const auto files = reporter.paths();
  res.provenance.finish();
  reporter.finish(res);
  detail::write_grid_files(out, *last_surface, last_grid, last_slider->length, res.written);
  for (const auto& f : files) res.written.push_back(f);
  if (!vtk_runs.empty()) res.written.push_back((out / "fields.pvd").string());
  finish_provenance(out, res);
  return res;
}
}  // namespace

FlyJobResult run_fly_job(const FlyJobOptions& opt) {
  bool started = false;
  Provenance provenance = Provenance::start("fly", opt.command_line, opt.solver.threads);
  try {
    return fly_job(opt, started, provenance);
  } catch (const Error& e) {
    write_failed_job(detail::output_folder(opt), !opt.output_dir.empty(), e.what(), started, &provenance);
    throw;
  } catch (const std::bad_alloc&) {
    write_failed_job(detail::output_folder(opt), !opt.output_dir.empty(),
                     "out of memory (the case needs more memory than this machine gives)", started, &provenance);
    throw;
  }
}

namespace {
// A face field of (nx - 1) x ny (along = true: faces between nodes i and i + 1 of a row) or nx x (ny - 1) averaged to
// the nodes; an edge node takes its one face.
std::vector<double> faces_to_nodes(const std::vector<double>& a, const std::vector<double>& b, std::size_t nx,
                                   std::size_t ny, bool along_x) {
  std::vector<double> n(nx * ny, 0.0);
  if (a.empty() || nx < 2 || ny < 2) return n;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      double sum = 0;
      int count = 0;
      auto add = [&](std::size_t k) { sum += a[k] + b[k], ++count; };
      if (along_x) {
        if (i > 0) add(i - 1 + (nx - 1) * j);
        if (i + 1 < nx) add(i + (nx - 1) * j);
      } else {
        if (j > 0) add(i + nx * (j - 1));
        if (j + 1 < ny) add(i + nx * j);
      }
      n[i + nx * j] = sum / count;
    }
  return n;
}
}  // namespace

std::vector<double> FlyRunFields::node_shear_x() const {
  return faces_to_nodes(couette_x, poiseuille_x, x.size(), y.size(), true);
}
std::vector<double> FlyRunFields::node_shear_y() const {
  return faces_to_nodes(couette_y, poiseuille_y, x.size(), y.size(), false);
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
    const double gram = c.models.gravity * 1e-3;  // N per g: the case's gravity, as result.dat
    s += fmt::format("  air bearing force {:.5f} g (positive {:.5f} g, suction {:.5f} g), centre ({:.4f}, {:.4f}) mm\n",
                     c.force / gram, c.force_pos / gram, c.force_neg / gram,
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
                       c.contact_force / gram, c.contact_pitch_torque / units::uNm,
                       c.contact_roll_torque / units::uNm, c.friction_force / gram,
                       c.real_contact_area * 1e12, c.contact_p_max / 101325.0);
    if (c.has_imf)
      s += fmt::format("  intermolecular force {:.5f} g (torques pitch {:.5f}, roll {:.5f} uN m)\n",
                       c.imf_force / gram, c.imf_pitch_torque / units::uNm,
                       c.imf_roll_torque / units::uNm);
    if (c.has_contact || c.has_imf)
      s += fmt::format("  total force (air + contact + intermolecular) {:.5f} g\n", c.total_force() / gram);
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
