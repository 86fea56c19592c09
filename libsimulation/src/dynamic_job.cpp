// The dynamic flying job: case set-up, the time loop, the history files, checkpoints (dynamic_job.hpp).
#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/dynamic_job.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/dynamics_file.hpp"
#include "hdi/simulation/result_writers.hpp"
#include "hdi/simulation/vtk_files.hpp"
#include "dynamic_setup.hpp"
#include "field_files.hpp"
#include "json_io.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace airbearing;

using detail::CaseRef;
using detail::History;

namespace {


// ---- text helpers: hexadecimal doubles for the checkpoint (exact round trip) ----
std::string hex(double v) { return fmt::format("{:a}", v); }
double unhex(const std::string& s, const std::string& file, int line, const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw InputError(file, line, field, "expected a number, found '" + s + "'");
  return v;
}

struct Checkpoint {
  long step = 0;
  std::string identity;  // case, dt, grid: a restart must be of the same run
  DynamicState state;
  double reference_spacing = 0;
  core::Grid2D grid;
  std::vector<double> pressure;
};

void write_vector(std::ostream& o, const std::string& key, const std::vector<double>& v) {
  o << key << ' ' << v.size();
  for (double x : v) o << ' ' << hex(x);
  o << '\n';
}

void write_checkpoint(const fs::path& path, const Checkpoint& c) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw Error("cannot write " + tmp.string());
    o << "hdisim dynamic checkpoint 1\n";
    o << "identity " << c.identity << '\n';
    o << "step " << c.step << '\n';
    const auto& s = c.state;
    o << "time " << hex(s.time) << '\n';
    o << "attitude " << hex(s.attitude.hm) << ' ' << hex(s.attitude.pitch) << ' ' << hex(s.attitude.roll) << '\n';
    o << "q " << hex(s.q[0]) << ' ' << hex(s.q[1]) << ' ' << hex(s.q[2]) << '\n';
    o << "velocity " << hex(s.velocity[0]) << ' ' << hex(s.velocity[1]) << ' ' << hex(s.velocity[2]) << '\n';
    o << "reference_spacing " << hex(c.reference_spacing) << '\n';
    write_vector(o, "grid_x", c.grid.x.nodes());
    write_vector(o, "grid_y", c.grid.y.nodes());
    write_vector(o, "pressure", c.pressure);
    if (!o.flush()) throw Error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);  // a checkpoint is whole or not there
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the checkpoint");
  Checkpoint c;
  std::string line;
  int n = 0;
  auto next = [&](const std::string& key) -> std::vector<std::string> {
    if (!std::getline(in, line)) throw InputError(path, n + 1, key, "expected the line '" + key + " ...', found the end");
    ++n;
    std::istringstream ls(line);
    std::string k;
    ls >> k;
    if (k != key) throw InputError(path, n, key, "expected the line '" + key + " ...', found '" + k + "'");
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    return words;
  };
  if (!std::getline(in, line) || line != "hdisim dynamic checkpoint 1")
    throw InputError(path, 1, "header", "expected 'hdisim dynamic checkpoint 1'");
  ++n;
  {
    std::getline(in, line);
    ++n;
    if (line.rfind("identity ", 0) != 0) throw InputError(path, n, "identity", "expected the run's identity");
    c.identity = line.substr(9);
  }
  auto nums = [&](const std::string& key, std::size_t count) {
    auto w = next(key);
    if (w.size() != count) throw InputError(path, n, key, fmt::format("expected {} values, found {}", count, w.size()));
    std::vector<double> v;
    for (const auto& s : w) v.push_back(unhex(s, path, n, key));
    return v;
  };
  auto vec = [&](const std::string& key) {
    auto w = next(key);
    if (w.empty()) throw InputError(path, n, key, "expected a count");
    const double counted = unhex(w[0], path, n, key);
    if (!(counted >= 0 && counted < 1e9) || counted != std::floor(counted))
      throw InputError(path, n, key, "expected a count");
    const auto count = static_cast<std::size_t>(counted);
    if (w.size() != count + 1) throw InputError(path, n, key, fmt::format("expected {} values, found {}", count, w.size() - 1));
    std::vector<double> v;
    for (std::size_t i = 1; i < w.size(); ++i) v.push_back(unhex(w[i], path, n, key));
    return v;
  };
  c.step = static_cast<long>(nums("step", 1)[0]);
  c.state.time = nums("time", 1)[0];
  auto a = nums("attitude", 3);
  c.state.attitude = {a[0], a[1], a[2]};
  auto q = nums("q", 3);
  c.state.q = {q[0], q[1], q[2]};
  auto v = nums("velocity", 3);
  c.state.velocity = {v[0], v[1], v[2]};
  c.reference_spacing = nums("reference_spacing", 1)[0];
  try {
    c.grid.x = core::Grid1D(vec("grid_x"));
    c.grid.y = core::Grid1D(vec("grid_y"));
  } catch (const ConfigError& e) {
    throw InputError(path, n, "grid", e.what());
  }
  c.pressure = vec("pressure");
  if (c.pressure.size() != c.grid.nx() * c.grid.ny())
    throw InputError(path, n, "pressure", "expected a value per grid node");
  return c;
}

// Keeps the first `rows` lines of a file (a restart drops what an interrupted run wrote after its checkpoint).
void truncate_lines(const fs::path& path, std::size_t rows) {
  std::ifstream in(path);
  if (!in) throw Error("cannot continue " + path.string() + ": it is not there");
  std::vector<std::string> lines;
  for (std::string l; lines.size() < rows && std::getline(in, l);) lines.push_back(l);
  in.close();
  if (lines.size() < rows)
    throw Error(fmt::format("cannot continue {}: it holds {} rows, the checkpoint needs {}", path.string(),
                            lines.size(), rows));
  std::ofstream o(path, std::ios::trunc);
  for (const auto& l : lines) o << l << '\n';
}

}  // namespace

std::vector<std::string> DynamicJobOptions::validate() const {
  std::vector<std::string> p;
  if (!(time_step >= 0) || !std::isfinite(time_step)) p.push_back("time_step: expected >= 0 s (0: the case's)");
  if (!(end_time >= 0) || !std::isfinite(end_time)) p.push_back("end_time: expected >= 0 s (0: the case's)");
  if (output_every < 1) p.push_back("output_every: expected >= 1");
  if (checkpoint_every < 0) p.push_back("checkpoint_every: expected >= 0");
  if (vtk_every < 0) p.push_back("vtk_every: expected >= 0");
  if (grid_nodes != 0 && grid_nodes < 5) p.push_back("grid_nodes: expected 0 (the case's grid) or >= 5");
  return p;
}

const char* to_string(DynamicJobResult::Status s) {
  switch (s) {
    case DynamicJobResult::Status::Completed: return "completed";
    case DynamicJobResult::Status::Interrupted: return "interrupted";
    case DynamicJobResult::Status::Failed: break;
  }
  return "failed";
}

std::string DynamicJobResult::report() const {
  std::string r = fmt::format("hdi dynamic: {} after {} steps ({} x {} grid, {:.2f} s)\n", to_string(status), steps, nx,
                              ny, wall_seconds);
  if (!message.empty()) r += "  " + message + "\n";
  const auto& a = final_state.attitude;
  r += fmt::format("  t = {:.6g} s: hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad\n", final_state.time,
                   a.hm * 1e9, a.pitch * 1e6, a.roll * 1e6);
  if (has_steady)
    r += fmt::format("  steady attitude: hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad\n", steady.hm * 1e9,
                     steady.pitch * 1e6, steady.roll * 1e6);
  for (const auto& w : written) r += "  wrote " + w + "\n";
  return r;
}

DynamicJobResult run_dynamic_job(const DynamicJobOptions& opt) {
  if (auto p = opt.validate(); !p.empty()) throw ConfigError("dynamic job: " + p.front());
  DynamicJobResult result;
  result.provenance = Provenance::start("dynamic", opt.command_line, opt.threads);
  const std::string case_path = detail::case_file_of(opt.case_path);
  const DynamicCaseFile cf = opt.case_file ? *opt.case_file : read_dynamic_case(case_path);
  const CaseRef ref{cf, case_path};
  if (opt.case_file)  // changed in code: checked as the readers check a file
    check_dynamic_case(cf.dyn, case_path, [&](const std::string& field) {
      auto k = cf.sources.find(field);
      return k == cf.sources.end() ? 0 : k->second.second;
    });
  detail::check_supported(ref);
  const DynamicCase& c = cf.dyn;
  result.warnings = cf.warnings;
  for (const auto& w : cf.warnings)
    if (opt.on_warning) opt.on_warning(w);

  const fs::path out = opt.output_dir.empty() ? fs::path(cf.folder.empty() ? "." : cf.folder) : fs::path(opt.output_dir);
  fs::create_directories(out);

  // Slider, air, flow, disk, suspension
  const auto rail = read_rail_file(cf.rail_path, {});
  auto& prov = result.provenance;
  prov.add_input(is_toml_name(case_path) ? "case" : "dynamics.def", case_path);
  prov.add_input("rail", cf.rail_path);
  if (c.old_grid && opt.grid_nodes == 0)
    for (const char* f : {"x.dat", "y.dat"}) prov.add_input(f, (fs::path(cf.folder) / f).string());
  if (!opt.restart.empty()) prov.add_input("checkpoint", opt.restart);
  const SliderGeometry& slider = rail.geometry;
  const SurfaceModel surface(slider);
  GasParams gas;
  if (c.has_air) gas = {c.p0, c.mean_free_path, c.viscosity};
  const FlowFactor flow = detail::flow_of(c.slip);
  const ConvectionScheme scheme = detail::scheme_of(ref);
  const DiskMotion motion{c.disk_speed, c.radius, c.skew, c.cg_x, c.cg_y};
  DynamicSuspensionParams sp;
  sp.mass = c.mass, sp.pitch_inertia = c.pitch_inertia, sp.roll_inertia = c.roll_inertia;
  sp.preload = c.load, sp.x = c.load_x, sp.y = c.load_y;
  sp.vertical_stiffness = c.vertical_stiffness, sp.pitch_stiffness = c.pitch_stiffness;
  sp.roll_stiffness = c.roll_stiffness;
  sp.vertical_damping = c.vertical_damping, sp.pitch_damping = c.pitch_damping, sp.roll_damping = c.roll_damping;
  sp.static_pitch = c.static_pitch, sp.static_roll = c.static_roll;
  if (auto p = sp.validate(); !p.empty()) throw ref.error("amz", p.front());

  DynamicOptions dopt;
  dopt.dt = opt.time_step > 0 ? opt.time_step : c.time_step;
  dopt.reynolds.threads = opt.threads;
  // The case's tolerances in their file's sense. akmax is the Reynolds solves' relative residual (as hdi fly takes
  // it, when in (0, 1e-3]). 4.21's emax is the normalized change of the flying height between the predicted and the
  // final values of a step (manual 3.2.4), so the coupling tolerance is emax times the initial spacing (tfc3-dynamic:
  // 1e-4 x 6.87 nm = 6.9e-13 m, beside the solver's own 1e-12 m). CML Air's emax is a load error, which the
  // coupling does not measure: the solver's tolerance stays (dynamic.json states the tolerances used).
  if (c.reynolds_tolerance > 0 && c.reynolds_tolerance <= 1e-3) dopt.reynolds.tolerance = c.reynolds_tolerance;
  if (c.coupling_measure == CouplingMeasure::AttitudeChange && c.coupling_tolerance > 0)
    dopt.coupling_tolerance = c.coupling_tolerance * std::max(std::abs(c.hm), 1e-9);
  const double end_time = opt.end_time > 0 ? opt.end_time : c.end_time;
  const long steps = std::lround(end_time / dopt.dt);
  if (steps < 1) throw ref.error("tf", fmt::format("expected an end time of at least one step ({:g} s), found {:g} s",
                                                   dopt.dt, end_time));
  // The initial rates: 4.21's vz is the gravity centre's; the solver's z is the load point's (dynamic_solver.hpp:
  // the spacing at (x, y) is z - pitch (x - xl) - roll (y - yl)).
  const std::array<double, 3> rates0{c.vz + c.pitch_rate * (c.cg_x - c.load_x) + c.roll_rate * (c.cg_y - c.load_y),
                                     c.pitch_rate, c.roll_rate};
  const Attitude file_attitude{c.hm, c.pitch, c.roll};

  // Restart: the checkpoint gives the grid, the state and the reference spacing
  Checkpoint ck;
  const bool restart = !opt.restart.empty();
  const std::string identity =
      fmt::format("{} dt {} n {} steady {} output {}", fs::absolute(case_path).lexically_normal().string(),
                  hex(dopt.dt), opt.grid_nodes, opt.from_steady ? 1 : 0, opt.output_every);
  if (restart) {
    ck = read_checkpoint(opt.restart);
    if (ck.identity != identity)
      throw InputError(opt.restart, 2, "identity",
                       "the checkpoint is of another run: expected '" + identity + "', found '" + ck.identity + "'");
    if (ck.step > steps) throw InputError(opt.restart, 3, "step", "the checkpoint is past the run's end");
  }

  // Grid: the checkpoint's, the override, or the case's (adapted by a steady solve with iadpt = 1)
  Attitude start = file_attitude;
  const SuspensionLoad load = sp.steady_load();
  detail::RunGrid rg = detail::set_up_grid(ref, surface, slider, motion, gas, flow, scheme, file_attitude, load,
                                           opt.grid_nodes, opt.from_steady, opt.threads);
  const core::Grid2D& grid = rg.grid;
  std::unique_ptr<GridGeometry>& geometry = rg.geometry;
  std::vector<double>& P0 = rg.P0;
  result.steady = rg.steady, result.has_steady = rg.has_steady;
  result.nx = grid.x.size(), result.ny = grid.y.size();
  prov.nx = result.nx, prov.ny = result.ny;
  prov.grid = fmt::format("{} x {}{}", result.nx, result.ny,
                          opt.grid_nodes > 0   ? " (uniform, --grid)"
                          : c.adaptive_grid    ? " (adapted by the steady solve at the start)"
                          : c.old_grid         ? " (x.dat / y.dat)"
                                               : " (the case's series)");
  prov.add_model("suspension", "spring-damper (isusp 0)");
  prov.add_model("slip", to_string(flow.model()));
  prov.add_model("convection_scheme", to_string(scheme));
  prov.add_model("film_time_scheme", "BDF2 (first step backward Euler)");
  prov.add_model("structure", "Newmark average acceleration");
  prov.add_model("start", opt.from_steady ? "steady attitude" : "case attitude");
  prov.add_model("time_step_s", fmt::format("{}", dopt.dt));
  if (restart && (grid.x.nodes() != ck.grid.x.nodes() || grid.y.nodes() != ck.grid.y.nodes()))
    throw InputError(opt.restart, 0, "grid_x",
                     "the run's set-up gives another grid than the checkpoint's (a different thread count?): the "
                     "restart cannot reproduce the run");
  if (opt.from_steady) start = result.steady;
  if (!opt.from_steady) P0.clear();  // the file's attitude: the film's start is solved there, cold
  // The vertical spring is relaxed at the start's load-point spacing (kept through restarts).
  sp.reference_spacing = to_load_point(start, slider, sp.x, sp.y)[0];

  DynamicSolver solver(*geometry, slider, motion, gas, flow, scheme, sp, dopt);
  if (restart && (opt.prepare || opt.on_step))
    throw ConfigError("dynamic job: a restart cannot replay the state of the prepare / on_step extensions");
  if (opt.prepare) opt.prepare(solver, slider, motion, sp);
  long step = 0;
  solver.start(start, rates0, 0.0, P0);
  if (restart) {
    // DynamicSolver exports no history (the BDF2 film level before the last, the predictor's levels, the step
    // Jacobian and its refresh count, the sweep / multigrid switch), so a restart steps again, silently, up to the
    // checkpoint, and checks that it got there bit for bit before it continues (dynamic_job.hpp).
    for (; step < ck.step; ++step) {
      core::check_interrupt();
      const auto rep = solver.step();
      if (!rep.ok())
        throw NumericalError(fmt::format("the restart's replay failed at step {}: {}", step + 1, rep.message));
    }
    const auto& s = solver.state();
    if (s.time != ck.state.time || s.q != ck.state.q || s.velocity != ck.state.velocity ||
        s.attitude.hm != ck.state.attitude.hm || s.attitude.pitch != ck.state.attitude.pitch ||
        s.attitude.roll != ck.state.attitude.roll || solver.pressure() != ck.pressure)
      throw InputError(opt.restart, 0, "state",
                       fmt::format("the replay to step {} does not reproduce the checkpoint's state bit for bit (hm "
                                   "{:a} against {:a} m): the restart cannot continue this run",
                                   ck.step, s.attitude.hm, ck.state.attitude.hm));
  }
  result.first_step = step;

  // Files: x.dat / y.dat / geom.dat of the grid; the histories (continued after the checkpoint's rows)
  detail::write_grid_files(out, surface, grid, slider.length, result.written);
  const auto rows_at = [&](long k) { return static_cast<std::size_t>(k / opt.output_every + 1); };
  if (restart) {
    const auto names = History::names();
    for (std::size_t i = 0; i < names.size(); ++i) truncate_lines(out / names[i], History::header_lines(i) + rows_at(ck.step));
  }
  History history(out, restart, surface, slider);
  for (const auto& p : history.paths()) result.written.push_back(p);
  if (!restart) history.row(0, solver.state(), nullptr);
  if (opt.on_step) opt.on_step(0, solver);

  // Snapshots for ParaView (vtk_every): a .vtr per snapshot, dynamic.pvd listing them
  std::vector<std::pair<double, std::string>> snapshots;
  auto snapshot = [&](long k) {
    const auto& P = solver.pressure();
    const auto& a = solver.state().attitude;
    std::vector<double> p(P.size()), gauge(P.size()), h(P.size());
    for (std::size_t n = 0; n < P.size(); ++n) p[n] = P[n] * gas.pressure, gauge[n] = p[n] - gas.pressure;
    for (std::size_t j = 0; j < grid.ny(); ++j)
      for (std::size_t i = 0; i < grid.nx(); ++i) h[i + grid.nx() * j] = surface.spacing(a, grid.x[i], grid.y[j]);
    fs::create_directories(out / "vtk");
    const std::string name = fmt::format("vtk/dynamic{:06d}.vtr", k);
    write_vtr((out / name).string(), grid.x.nodes(), grid.y.nodes(),
              {{"pressure_Pa", &p}, {"gauge_pressure_Pa", &gauge}, {"spacing_m", &h}}, solver.state().time);
    snapshots.emplace_back(solver.state().time, name);
    write_pvd((out / "dynamic.pvd").string(), snapshots);
  };
  if (opt.vtk_every > 0 && !restart) snapshot(step);

  const fs::path ck_path = out / "checkpoint.txt";
  auto checkpoint_of = [&](long k) {
    Checkpoint c2;
    c2.step = k, c2.identity = identity, c2.state = solver.state(), c2.reference_spacing = sp.reference_spacing;
    c2.grid = grid, c2.pressure = solver.pressure();
    return c2;
  };

  auto progress = [&](long k, double wall, long done) {
    if (!opt.on_progress) return;
    DynamicProgress pr;
    pr.start = done == 0;
    pr.step = k, pr.steps = steps, pr.time = solver.state().time, pr.end_time = static_cast<double>(steps) * dopt.dt;
    pr.wall_seconds = wall;
    pr.steps_per_second = wall > 0 ? static_cast<double>(done) / wall : 0;
    pr.eta_seconds = pr.steps_per_second > 0 ? static_cast<double>(steps - k) / pr.steps_per_second : 0;
    pr.state = &solver.state();
    pr.grid = &grid;
    pr.pressure = &solver.pressure();
    try {
      opt.on_progress(pr);
    } catch (...) {  // the observer's trouble is not the job's
    }
  };
  progress(step, 0.0, 0);  // the start (step 0, or the checkpoint's)

  // The time loop
  std::string stopped;
  int stop_signal = 0;
  DynamicStepReport last;
  last.status = DynamicStepReport::Status::Ok;
  const auto t_start = std::chrono::steady_clock::now();
  long done_here = 0;
  while (step < steps) {
    if (core::interrupt_requested()) {
      stop_signal = core::interrupt_signal();
      break;
    }
    try {
      last = solver.step();
    } catch (const core::Interrupted& e) {  // a solve polled the request: the step is not taken
      stop_signal = e.signal();
      break;
    }
    if (!last.ok()) break;
    ++step, ++done_here;
    if (opt.on_step) opt.on_step(step, solver);
    const bool final = step == steps;
    if (step % opt.output_every == 0 || final) history.row(step, solver.state(), &last);
    if (opt.checkpoint_every > 0 && step % opt.checkpoint_every == 0 && !final) write_checkpoint(ck_path, checkpoint_of(step));
    if (opt.vtk_every > 0 && (step % opt.vtk_every == 0 || final)) snapshot(step);
    progress(step, std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(), done_here);
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  result.steps = step;
  result.final_state = solver.state();
  result.statistics = solver.statistics();
  const bool interrupted = step < steps && last.ok();
  if (step == steps) {
    result.status = DynamicJobResult::Status::Completed;
  } else if (interrupted) {
    result.status = DynamicJobResult::Status::Interrupted;
    if (step % opt.output_every != 0) history.row(step, solver.state(), &last);  // the files end where it stopped
    result.message = fmt::format("{} at step {} of {}, t = {:.9g} s: every file holds the steps up to there",
                                 core::Interrupted(stop_signal).what(), step, steps, solver.state().time);
    if (opt.checkpoint_every > 0) {
      // Continuing from the last regular checkpoint keeps the run identical to an uninterrupted one.
      result.message += fmt::format("; continue with --restart {} (step {})", ck_path.string(),
                                    step / opt.checkpoint_every * opt.checkpoint_every);
    }
    stopped = result.message;
  } else {
    result.status = DynamicJobResult::Status::Failed;
    result.message = fmt::format("step {} failed ({}): {}", step + 1, to_string(last.status), last.message);
  }
  if (fs::exists(ck_path) && opt.checkpoint_every > 0) result.written.push_back(ck_path.string());
  if (!snapshots.empty()) {
    for (const auto& s2 : snapshots) result.written.push_back((out / s2.second).string());
    result.written.push_back((out / "dynamic.pvd").string());
  }

  // The last level's pressure: p2.dat (P = p / pa, ny lines of nx values, like pressNN.dat) and its picture
  {
    const fs::path pp = out / "p2.dat";
    FILE* f = std::fopen(pp.string().c_str(), "w");
    if (!f) throw Error("cannot write " + pp.string());
    const auto& P = solver.pressure();
    for (std::size_t j = 0; j < result.ny; ++j) {
      for (std::size_t i = 0; i < result.nx; ++i) std::fprintf(f, " %.10E", P[i + result.nx * j]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
    result.written.push_back(pp.string());
    detail::RunFields rf;
    rf.index = 1;
    rf.title = fmt::format("t = {:.6g} s", solver.state().time);
    rf.grid = &grid;
    rf.pressure = &P;
    rf.attitude = solver.state().attitude;
    detail::write_pressure_files(out, surface, slider, rf, false, result.written);
  }

  // The summary
  {
    using detail::Json, detail::number_or_null;
    const fs::path jp = out / "dynamic.json";
    const auto& s = result.final_state;
    const auto& st = result.statistics;
    result.provenance.finish();
    Json j = Json::object();
    j["program"] = result.provenance.program;
    j["case"] = case_path;
    j["rail"] = cf.rail_path;
    j["status"] = to_string(result.status);
    j["message"] = result.message;
    j["parameters"] = {{"dt_s", dopt.dt},
                       {"end_time_s", static_cast<double>(steps) * dopt.dt},
                       {"steps", steps},
                       {"nx", result.nx},
                       {"ny", result.ny},
                       {"adaptive_grid", c.adaptive_grid && opt.grid_nodes == 0},
                       {"start", opt.from_steady ? "steady attitude" : "case attitude"},
                       {"output_every", opt.output_every},
                       {"checkpoint_every", opt.checkpoint_every},
                       {"restarted_from_step", result.first_step}};
    j["models"] = {{"suspension", "spring-damper (isusp 0)"},
                   {"slip", to_string(flow.model())},
                   {"convection_scheme", to_string(scheme)},
                   {"film_time_scheme", "BDF2 (first step backward Euler)"},
                   {"structure", "Newmark average acceleration"},
                   {"coupling_tolerance_m", number_or_null(dopt.coupling_tolerance)},
                   {"reynolds_tolerance", number_or_null(dopt.reynolds.tolerance)},
                   {"gas", {{"pressure_Pa", number_or_null(gas.pressure)},
                            {"mean_free_path_m", number_or_null(gas.mean_free_path)},
                            {"viscosity_Pa_s", number_or_null(gas.viscosity)}}}};
    j["steps_done"] = result.steps;
    j["statistics"] = {{"steps", st.steps},
                       {"coupling_iterations", st.coupling_iterations},
                       {"cycles", st.cycles},
                       {"sweeps", st.sweeps},
                       {"jacobian_solves", st.jacobian_solves},
                       {"not_converged", st.not_converged},
                       {"solver_seconds", number_or_null(st.seconds)}};
    j["wall_seconds"] = number_or_null(result.wall_seconds);
    if (result.has_steady)
      j["steady_attitude"] = {{"hm_m", number_or_null(result.steady.hm)},
                              {"pitch_rad", number_or_null(result.steady.pitch)},
                              {"roll_rad", number_or_null(result.steady.roll)}};
    j["final_state"] = {{"time_s", number_or_null(s.time)},
                        {"hm_m", number_or_null(s.attitude.hm)},
                        {"pitch_rad", number_or_null(s.attitude.pitch)},
                        {"roll_rad", number_or_null(s.attitude.roll)},
                        {"z_m", number_or_null(s.q[0])},
                        {"vz_m_per_s", number_or_null(s.velocity[0])},
                        {"pitch_rate_rad_per_s", number_or_null(s.velocity[1])},
                        {"roll_rate_rad_per_s", number_or_null(s.velocity[2])},
                        {"force_N", number_or_null(s.loads.force)}};
    j["provenance"] = detail::provenance_json(result.provenance, false);
    detail::write_json_file(jp, j);
    result.written.push_back(jp.string());
    // provenance.json: the record with every file written (the 4.21 history files have no room for it)
    result.provenance.outputs = result.written;
    result.provenance.outputs.push_back((out / "provenance.json").string());
    result.written.push_back(write_provenance(out, result.provenance));
  }
  if (!stopped.empty()) throw core::Interrupted(stop_signal, stopped);
  return result;
}

}  // namespace hdi::simulation
