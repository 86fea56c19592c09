// The `hdisim` Python module (its compiled part, hdisim._core): cases read and changed in Python, the geometry, fly
// and dynamic jobs of the facade run with the GIL released, progress through a Python callback, Ctrl-C turned into
// the jobs' cooperative interruption, and results as dicts of numbers and numpy arrays with their SI unit in every
// key (docs/python.md). The Python package (python/hdisim/__init__.py) wraps these functions.
//
// A job is bound in three steps (see fly / dynamic below; the load/unload and shock jobs are meant to follow):
// options from keyword arguments, `run_job(...)` around the facade call, and a result-to-dict function.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"
#include "hdi/simulation/dynamic_job.hpp"
#include "hdi/simulation/dynamics_file.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "hdi/simulation/geometry_job.hpp"
#include "hdi/simulation/run_file.hpp"
#include "hdi/simulation/vtk_files.hpp"

namespace py = pybind11;
using namespace hdi;
using namespace hdi::simulation;
namespace fs = std::filesystem;

namespace {

// ---- numpy helpers ----
py::array_t<double> array1(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
// A field stored row by row (node (i, j) at i + nx j) as a (ny, nx) array: row j is y[j], as the legacy files.
py::array_t<double> array2(const std::vector<double>& v, std::size_t nx, std::size_t ny) {
  if (v.size() != nx * ny) throw ConfigError("internal: field size does not match its grid");
  py::array_t<double> a({static_cast<py::ssize_t>(ny), static_cast<py::ssize_t>(nx)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
std::vector<double> flat(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  return std::vector<double>(a.data(), a.data() + a.size());
}

// ---- interruption: Ctrl-C while a job runs asks the job to stop, as the hdi command's handler does ----
extern "C" void on_interrupt_signal(int signal) { core::request_interrupt(signal); }

// While a job runs: SIGINT requests the job's interruption (only from Python's main thread, which is where Python
// installs its own handler; restored afterwards), and a pending request from before is cleared.
class InterruptScope {
 public:
  explicit InterruptScope(bool main_thread) : installed_(main_thread) {
    core::clear_interrupt();
    if (!installed_) return;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    installed_ = sigaction(SIGINT, &sa, &old_) == 0;
  }
  ~InterruptScope() {
    if (installed_) sigaction(SIGINT, &old_, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  bool installed_;
  struct sigaction old_ {};
};

bool on_main_thread() {
  auto threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Calls into Python from a job's callback (GIL taken); an exception there stops the job (an interruption request)
// and is raised again when the job has returned.
class CallbackGuard {
 public:
  template <class F>
  void call(F&& f) {
    py::gil_scoped_acquire gil;
    if (error_) return;
    try {
      f();
    } catch (py::error_already_set&) {
      error_ = std::current_exception();
      core::request_interrupt(0);
    }
  }
  void rethrow() {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::exception_ptr error_;
};

// Runs `job` with the GIL released and Ctrl-C mapped onto the jobs' interruption. Returns the interruption's message
// (empty when the job ran to its end); a Python callback's exception is raised again; hdi errors propagate (they are
// translated into hdisim.InputError etc.).
template <class Job>
std::string run_job(Job&& job, CallbackGuard& guard) {
  const bool main = on_main_thread();
  std::string interrupted;
  {
    InterruptScope scope(main);
    py::gil_scoped_release release;
    try {
      job();
    } catch (const core::Interrupted& e) {
      interrupted = e.what();
    }
    if (interrupted.empty() && core::interrupt_requested())  // a request after the job's last poll
      interrupted = core::Interrupted(core::interrupt_signal()).what();
    core::clear_interrupt();
  }
  guard.rethrow();
  return interrupted;
}

// ---- steady results ----
double stiffness_si(const FlyCaseResult& c, int i, int j) {  // as result.csv: from (g, uN m per nm, urad)
  const double row = i == 0 ? units::gram_force : units::uNm;
  const double col = j == 0 ? 1e-9 : 1e-6;
  return c.stiffness[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * row / col;
}
constexpr const char* kStiffnessNames[3][3] = {
    {"k_force_hm_N_per_m", "k_force_pitch_N_per_rad", "k_force_roll_N_per_rad"},
    {"k_ptorque_hm_Nm_per_m", "k_ptorque_pitch_Nm_per_rad", "k_ptorque_roll_Nm_per_rad"},
    {"k_rtorque_hm_Nm_per_m", "k_rtorque_pitch_Nm_per_rad", "k_rtorque_roll_Nm_per_rad"}};

py::object number_or_none(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

// One run as result.csv has it (the same names), plus the stiffness as a 3 x 3 array and the points of interest.
py::dict run_dict(const FlyCaseResult& c) {
  py::dict d;
  d["run"] = c.index;
  d["case"] = c.variant;
  d["radius_no"] = c.radius_no, d["rpm_no"] = c.rpm_no, d["altitude_no"] = c.altitude_no;
  d["sensitivity"] = c.sensitivity;
  d["radius_m"] = c.radius, d["skew_deg"] = c.skew_deg, d["rpm"] = c.rpm, d["altitude_m"] = c.altitude;
  d["hm_m"] = c.attitude.hm, d["pitch_rad"] = c.attitude.pitch, d["roll_rad"] = c.attitude.roll;
  d["ok"] = c.ok, d["status"] = c.status;
  d["iterations"] = c.iterations, d["residual"] = c.residual, d["seconds"] = c.seconds;
  d["force_N"] = c.force, d["force_pos_N"] = c.force_pos, d["force_neg_N"] = c.force_neg;
  d["xc_m"] = c.xc, d["yc_m"] = c.yc;
  d["xc_pos_m"] = number_or_none(c.xc_pos), d["yc_pos_m"] = number_or_none(c.yc_pos);
  d["xc_neg_m"] = number_or_none(c.xc_neg), d["yc_neg_m"] = number_or_none(c.yc_neg);
  d["pitch_torque_Nm"] = c.pitch_torque, d["roll_torque_Nm"] = c.roll_torque, d["p_max_Pa"] = c.p_max;
  d["drag_x_N"] = c.drag_x, d["drag_y_N"] = c.drag_y;
  d["shear_pitch_torque_Nm"] = c.shear_pitch_torque, d["shear_roll_torque_Nm"] = c.shear_roll_torque;
  d["yaw_torque_Nm"] = c.yaw_torque, d["shear_force_x_N"] = c.shear_force_x, d["shear_force_y_N"] = c.shear_force_y;
  d["has_contact"] = c.has_contact, d["has_imf"] = c.has_imf;
  d["contact_force_N"] = c.contact_force, d["contact_pitch_torque_Nm"] = c.contact_pitch_torque;
  d["contact_roll_torque_Nm"] = c.contact_roll_torque;
  d["imf_force_N"] = c.imf_force, d["imf_pitch_torque_Nm"] = c.imf_pitch_torque;
  d["imf_roll_torque_Nm"] = c.imf_roll_torque;
  d["friction_N"] = c.friction_force, d["real_contact_area_m2"] = c.real_contact_area;
  d["contact_p_max_Pa"] = c.contact_p_max, d["total_force_N"] = c.total_force();
  d["poi_fh_m"] = array1(c.poi_fh);
  for (std::size_t k = 0; k < c.poi_fh.size(); ++k) d[py::str("poi{}_fh_m").format(k + 1)] = c.poi_fh[k];
  d["min_fh_m"] = c.min_fh, d["min_x_m"] = c.min_x, d["min_y_m"] = c.min_y;
  d["solved_attitude"] = c.solved_attitude;
  d["imbalance"] = c.solved_attitude ? py::object(py::float_(c.imbalance)) : py::object(py::none());
  d["attitude_iterations"] = c.attitude_iterations, d["reynolds_solves"] = c.reynolds_solves;
  if (c.has_stiffness) {
    py::array_t<double> k({3, 3});
    auto m = k.mutable_unchecked<2>();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        m(i, j) = stiffness_si(c, i, j);
        d[kStiffnessNames[i][j]] = m(i, j);
      }
    // rows: force [N], pitch torque, roll torque [N m] about the load point; columns: per m toward the disk, per
    // rad of pitch, per rad of roll
    d["stiffness_SI"] = k;
  } else {
    d["stiffness_SI"] = py::none();
  }
  d["models"] = c.models.describe();
  d["err_hm_m"] = number_or_none(c.err_hm), d["err_pitch_rad"] = number_or_none(c.err_pitch);
  d["err_roll_rad"] = number_or_none(c.err_roll), d["error_note"] = c.error_note;
  d["grid_nx"] = c.grid_nx, d["grid_ny"] = c.grid_ny, d["refinements"] = c.refinements;
  return d;
}

py::dict fields_dict(const FlyRunFields& f) {
  const std::size_t nx = f.x.size(), ny = f.y.size();
  py::dict d;
  d["x_m"] = array1(f.x), d["y_m"] = array1(f.y);
  d["ambient_pressure_Pa"] = f.ambient_pressure;
  d["pressure_Pa"] = array2(f.pressure, nx, ny);
  std::vector<double> gauge(f.pressure);
  for (double& p : gauge) p -= f.ambient_pressure;
  d["gauge_pressure_Pa"] = array2(gauge, nx, ny);
  d["spacing_m"] = array2(f.spacing, nx, ny);
  d["surface_offset_m"] = array2(f.surface_offset, nx, ny);
  d["contact_pressure_Pa"] = array2(f.contact_pressure, nx, ny);
  d["imf_pressure_Pa"] = array2(f.imf_pressure, nx, ny);
  if (!f.couette_x.empty()) {
    // faces: along x (ny, nx - 1) between nodes i and i + 1 of row j; along y (ny - 1, nx)
    d["couette_shear_x_Pa"] = array2(f.couette_x, nx - 1, ny);
    d["poiseuille_shear_x_Pa"] = array2(f.poiseuille_x, nx - 1, ny);
    d["couette_shear_y_Pa"] = array2(f.couette_y, nx, ny - 1);
    d["poiseuille_shear_y_Pa"] = array2(f.poiseuille_y, nx, ny - 1);
    d["shear_x_Pa"] = array2(f.node_shear_x(), nx, ny);
    d["shear_y_Pa"] = array2(f.node_shear_y(), nx, ny);
  }
  return d;
}

// ---- the jobs ----
py::dict geometry(const std::string& rail, const std::string& out, std::size_t nx, std::size_t ny,
                  const std::string& convert) {
  GeometryJobOptions opt;
  opt.rail_path = rail;
  opt.output_dir = out.empty() ? "." : out;
  opt.write_files = !out.empty();
  opt.nx = nx, opt.ny = ny;
  opt.convert_layout = convert;
  GeometryJobResult r;
  core::Grid2D grid;
  core::Field2D offset;
  {
    py::gil_scoped_release release;
    r = run_geometry_job(opt);
    const auto& g = r.file.geometry;
    grid = {core::make_uniform_grid(0, g.length, nx ? nx : 193), core::make_uniform_grid(0, g.width, ny ? ny : nx ? nx : 193)};
    offset = airbearing::sample_offset(airbearing::SurfaceModel(g), grid);
  }
  const auto& g = r.file.geometry;
  py::dict d;
  d["length_m"] = g.length, d["width_m"] = g.width, d["thickness_m"] = g.thickness;
  d["base_recess_m"] = g.base_recess, d["crown_m"] = g.crown, d["camber_m"] = g.camber, d["twist_m"] = g.twist;
  py::list rails;
  for (const auto& r_ : g.rails) {
    py::dict e;
    py::array_t<double> v({static_cast<py::ssize_t>(r_.vertices.size()), py::ssize_t{2}});
    auto w = v.mutable_unchecked<2>();
    for (std::size_t k = 0; k < r_.vertices.size(); ++k)
      w(static_cast<py::ssize_t>(k), 0) = r_.vertices[k].x, w(static_cast<py::ssize_t>(k), 1) = r_.vertices[k].y;
    e["vertices_m"] = v;
    e["ramp"] = r_.kind != airbearing::RailKind::Step;
    e["recess_m"] = std::vector<double>(r_.recess.begin(), r_.recess.end());
    e["walls"] = r_.wall;
    rails.append(e);
  }
  d["rails"] = rails;
  d["wall_profiles"] = g.wall_profiles.size();
  py::list levels;
  for (const auto& l : r.levels) {
    py::dict e;
    e["label"] = l.label, e["recess_m"] = l.recess, e["area_m2"] = l.area;
    levels.append(e);
  }
  d["levels"] = levels;
  py::list poi;
  for (std::size_t k = 0; k < g.points_of_interest.size(); ++k) {
    py::dict e;
    e["x_m"] = g.points_of_interest[k].x, e["y_m"] = g.points_of_interest[k].y;
    e["surface_offset_m"] = k < r.poi_offset.size() ? r.poi_offset[k] : std::nan("");
    poi.append(e);
  }
  d["points_of_interest"] = poi;
  d["pieces"] = r.pieces, d["mean_offset_m"] = r.mean_offset;
  d["x_m"] = array1(grid.x.nodes()), d["y_m"] = array1(grid.y.nodes());
  d["surface_offset_m"] = array2(offset.values(), grid.nx(), grid.ny());
  d["written"] = r.written;
  d["report"] = r.report();
  return d;
}

py::dict fly(const CaseFile& cf, const std::string& folder, const std::string& case_path, const std::string& out,
             bool fixed_attitude, bool fly_height, std::optional<std::array<double, 3>> attitude, double accuracy,
             int adapt_passes, bool direct, std::optional<double> tolerance, bool vtk, bool keep_fields,
             const py::object& progress) {
  FlyJobOptions opt;
  opt.folder = folder;
  opt.run_path = case_path;
  opt.case_file = cf;
  opt.output_dir = out;
  opt.force_fixed_attitude = fixed_attitude, opt.fly_height = fly_height;
  if (attitude) opt.override_attitude = true, opt.attitude = {(*attitude)[0], (*attitude)[1], (*attitude)[2]};
  opt.accuracy = accuracy, opt.adapt_passes = adapt_passes;
  if (direct) opt.solver.method = airbearing::SolverOptions::Method::Direct;
  if (tolerance) opt.tolerance_from_run = false, opt.solver.tolerance = *tolerance;
  opt.vtk = vtk;
  CallbackGuard guard;
  std::vector<FlyCaseResult> done;
  std::vector<FlyRunFields> fields;
  std::vector<int> field_runs;
  std::mutex m;
  opt.on_run = [&](const FlyCaseResult& c, int runs) {
    {
      std::lock_guard<std::mutex> lock(m);
      done.push_back(c);
    }
    if (!progress.is_none()) guard.call([&] { progress(run_dict(c), runs); });
  };
  if (keep_fields)
    opt.on_fields = [&](const FlyCaseResult& c, const FlyRunFields& f) {
      std::lock_guard<std::mutex> lock(m);
      fields.push_back(f);
      field_runs.push_back(c.index);
    };
  py::list warnings_seen;
  FlyJobResult r;
  const std::string interrupted = run_job([&] { r = run_fly_job(opt); }, guard);
  py::dict d;
  py::list runs;
  const auto& cases = interrupted.empty() ? r.cases : done;
  for (const auto& c : cases) {
    py::dict rd = run_dict(c);
    for (std::size_t k = 0; k < field_runs.size(); ++k)
      if (field_runs[k] == c.index) rd["fields"] = fields_dict(fields[k]);
    runs.append(rd);
  }
  d["runs"] = runs;
  d["warnings"] = r.warnings;
  d["written"] = r.written;
  d["report"] = interrupted.empty() ? r.report() : std::string();
  d["interrupted"] = interrupted.empty() ? py::object(py::none()) : py::object(py::str(interrupted));
  d["output_dir"] = (out.empty() ? folder : out);
  return d;
}

// The time history a dynamic run builds up, a row per output step.
struct History {
  std::vector<double> step, time, hm, pitch, roll, z, vz, pitch_rate, roll_rate, force, force_pos, force_neg, xc, yc;
  void add(long k, const DynamicState& s) {
    step.push_back(static_cast<double>(k)), time.push_back(s.time);
    hm.push_back(s.attitude.hm), pitch.push_back(s.attitude.pitch), roll.push_back(s.attitude.roll);
    z.push_back(s.q[0]), vz.push_back(s.velocity[0]), pitch_rate.push_back(s.velocity[1]);
    roll_rate.push_back(s.velocity[2]);
    force.push_back(s.loads.force), force_pos.push_back(s.loads.force_pos), force_neg.push_back(s.loads.force_neg);
    xc.push_back(s.loads.xc), yc.push_back(s.loads.yc);
  }
  py::dict dict() const {
    py::dict d;
    d["step"] = array1(step), d["time_s"] = array1(time);
    d["hm_m"] = array1(hm), d["pitch_rad"] = array1(pitch), d["roll_rad"] = array1(roll);
    d["z_m"] = array1(z), d["vz_m_per_s"] = array1(vz), d["pitch_rate_rad_per_s"] = array1(pitch_rate);
    d["roll_rate_rad_per_s"] = array1(roll_rate);
    d["force_N"] = array1(force), d["force_pos_N"] = array1(force_pos), d["force_neg_N"] = array1(force_neg);
    d["xc_m"] = array1(xc), d["yc_m"] = array1(yc);
    return d;
  }
};

struct Snapshot {
  double time = 0;
  long step = 0;
  std::vector<double> pressure, spacing;  // [Pa], [m]
};

py::dict dynamic(const DynamicCaseFile& cf, const std::string& case_path, const std::string& out,
                 std::size_t grid_nodes, double time_step, double end_time, bool from_steady, int output_every,
                 int checkpoint_every, const std::string& restart, int threads, int vtk_every, int snapshot_every,
                 const py::object& progress, int progress_every) {
  DynamicJobOptions opt;
  opt.case_path = case_path;
  opt.case_file = cf;
  opt.output_dir = out;
  opt.grid_nodes = grid_nodes, opt.time_step = time_step, opt.end_time = end_time;
  opt.from_steady = from_steady, opt.output_every = output_every, opt.checkpoint_every = checkpoint_every;
  opt.restart = restart, opt.threads = threads, opt.vtk_every = vtk_every;
  if (progress_every < 1) throw ConfigError("dynamic: progress_every: expected >= 1 step");
  if (snapshot_every < 0) throw ConfigError("dynamic: snapshot_every: expected >= 0 steps (0: none)");
  // the spacing of the snapshots: the job's own surface (the rail file, default surface evaluation)
  std::optional<airbearing::SurfaceModel> surface;
  airbearing::SliderGeometry slider;
  if (snapshot_every > 0) {
    slider = airbearing::read_rail_file(cf.rail_path, {}).geometry;
    surface.emplace(slider);
  }
  CallbackGuard guard;
  History history;
  std::vector<Snapshot> snaps;
  std::vector<double> grid_x, grid_y;
  bool first = true;
  auto take_snapshot = [&](const DynamicProgress& p) {
    Snapshot s;
    s.time = p.time, s.step = p.step;
    const auto& P = *p.pressure;
    const double pa = cf.dyn.has_air ? cf.dyn.p0 : airbearing::GasParams{}.pressure;
    s.pressure.resize(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) s.pressure[k] = P[k] * pa;
    s.spacing.resize(P.size());
    const auto& g = *p.grid;
    for (std::size_t j = 0; j < g.ny(); ++j)
      for (std::size_t i = 0; i < g.nx(); ++i) s.spacing[i + g.nx() * j] = surface->spacing(p.state->attitude, g.x[i], g.y[j]);
    snaps.push_back(std::move(s));
  };
  opt.on_progress = [&](const DynamicProgress& p) {
    if (first && p.grid) grid_x = p.grid->x.nodes(), grid_y = p.grid->y.nodes();
    first = false;
    if (p.state && (p.step % output_every == 0 || p.step == p.steps)) history.add(p.step, *p.state);
    if (surface && p.grid && p.pressure && p.state && (p.step % snapshot_every == 0 || p.step == p.steps))
      take_snapshot(p);
    if (!progress.is_none() && (p.step % progress_every == 0 || p.step == p.steps))
      guard.call([&] {
        py::dict d;
        d["step"] = p.step, d["steps"] = p.steps, d["time_s"] = p.time, d["end_time_s"] = p.end_time;
        d["wall_seconds"] = p.wall_seconds, d["steps_per_second"] = p.steps_per_second;
        d["eta_seconds"] = p.eta_seconds;
        if (p.state) d["hm_m"] = p.state->attitude.hm, d["pitch_rad"] = p.state->attitude.pitch,
                     d["roll_rad"] = p.state->attitude.roll;
        progress(d);
      });
  };
  DynamicJobResult r;
  const std::string interrupted = run_job([&] { r = run_dynamic_job(opt); }, guard);
  py::dict d;
  if (interrupted.empty()) {
    d["status"] = to_string(r.status);
    d["message"] = r.message;
    d["steps"] = r.steps;
    d["first_step"] = r.first_step;
    d["wall_seconds"] = r.wall_seconds;
    d["nx"] = r.nx, d["ny"] = r.ny;
    const auto& s = r.final_state;
    py::dict fs_;
    fs_["time_s"] = s.time, fs_["hm_m"] = s.attitude.hm, fs_["pitch_rad"] = s.attitude.pitch;
    fs_["roll_rad"] = s.attitude.roll, fs_["z_m"] = s.q[0], fs_["vz_m_per_s"] = s.velocity[0];
    fs_["pitch_rate_rad_per_s"] = s.velocity[1], fs_["roll_rate_rad_per_s"] = s.velocity[2];
    fs_["force_N"] = s.loads.force;
    d["final_state"] = fs_;
    if (r.has_steady) {
      py::dict st;
      st["hm_m"] = r.steady.hm, st["pitch_rad"] = r.steady.pitch, st["roll_rad"] = r.steady.roll;
      d["steady_attitude"] = st;
    } else {
      d["steady_attitude"] = py::none();
    }
    const auto& t = r.statistics;
    py::dict stats;
    stats["steps"] = t.steps, stats["coupling_iterations"] = t.coupling_iterations, stats["cycles"] = t.cycles;
    stats["sweeps"] = t.sweeps, stats["jacobian_solves"] = t.jacobian_solves, stats["not_converged"] = t.not_converged;
    stats["solver_seconds"] = t.seconds;
    d["statistics"] = stats;
    d["warnings"] = r.warnings;
    d["written"] = r.written;
    d["report"] = r.report();
  } else {
    d["status"] = "interrupted";
    d["message"] = interrupted;
    d["steps"] = history.step.empty() ? 0L : static_cast<long>(history.step.back());
  }
  d["interrupted"] = interrupted.empty() ? py::object(py::none()) : py::object(py::str(interrupted));
  d["history"] = history.dict();
  d["x_m"] = array1(grid_x), d["y_m"] = array1(grid_y);
  d["ambient_pressure_Pa"] = cf.dyn.has_air ? cf.dyn.p0 : airbearing::GasParams{}.pressure;
  py::list sl;
  for (const auto& s : snaps) {
    py::dict e;
    e["time_s"] = s.time, e["step"] = s.step;
    e["pressure_Pa"] = array2(s.pressure, grid_x.size(), grid_y.size());
    e["spacing_m"] = array2(s.spacing, grid_x.size(), grid_y.size());
    sl.append(e);
  }
  d["snapshots"] = sl;
  d["output_dir"] = out.empty() ? cf.folder : out;
  return d;
}

// The write_vtr of the module: fields given as (ny, nx) arrays.
void write_vtk(const std::string& path, const py::array_t<double>& x, const py::array_t<double>& y,
               const py::dict& fields, std::optional<double> time) {
  const auto xv = flat(x), yv = flat(y);
  std::vector<std::vector<double>> values;
  std::vector<std::string> names;
  for (auto item : fields) {
    names.push_back(py::str(item.first));
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(item.second);
    if (!a || a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != yv.size() ||
        static_cast<std::size_t>(a.shape(1)) != xv.size())
      throw ConfigError("write_vtk: field " + names.back() + ": expected an array of shape (len(y), len(x)) = (" +
                        std::to_string(yv.size()) + ", " + std::to_string(xv.size()) + ")");
    values.push_back(flat(a));
  }
  std::vector<VtkField> vf;
  for (std::size_t k = 0; k < names.size(); ++k) vf.push_back({names[k], &values[k]});
  write_vtr(path, xv, yv, vf, time ? *time : std::nan(""));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "hdisim's compiled core: cases, jobs and VTK files (use the hdisim package, which wraps it)";
  m.attr("version") = "0.1.0";

  // hdi errors as Python exceptions (InputError names file, line and field)
  static py::exception<Error> error(m, "Error");
  static py::exception<InputError> input_error(m, "InputError", error.ptr());
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<NumericalError> numerical_error(m, "NumericalError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  // ---- cases ----
  py::class_<ModelChoices>(m, "ModelChoices", "Modelling choices of a run (model_choices.hpp)")
      .def_property(
          "drag", [](const ModelChoices& c) { return std::string(c.drag == DragModel::Reference ? "reference" : "consistent"); },
          [](ModelChoices& c, const std::string& v) {
            if (v == "reference") c.drag = DragModel::Reference;
            else if (v == "consistent") c.drag = DragModel::Consistent;
            else throw ConfigError("drag: expected 'reference' or 'consistent', found '" + v + "'");
          })
      .def_readwrite("gravity", &ModelChoices::gravity, "[m/s^2] turning loads in kg / g into N")
      .def("describe", &ModelChoices::describe)
      .def("__repr__", [](const ModelChoices& c) { return "ModelChoices(" + c.describe() + ")"; });

  py::class_<RunFile> run(m, "RunFile", "The content of a run.dat (or a TOML case): run.dat's units (SI, skews in "
                                         "degrees, torques in uN m, load f0 in kg); see docs/formats.md");
  run.def(py::init<>());
#define HDI_RW(field) run.def_readwrite(#field, &RunFile::field)
  HDI_RW(istiff); HDI_RW(isolv); HDI_RW(ioldg); HDI_RW(iadpt); HDI_RW(isave);
  HDI_RW(hm); HDI_RW(pitch); HDI_RW(roll); HDI_RW(radii); HDI_RW(skews_deg); HDI_RW(rpms); HDI_RW(altitudes);
  HDI_RW(sort); HDI_RW(p0); HDI_RW(mean_free_path); HDI_RW(viscosity); HDI_RW(f0); HDI_RW(xf0); HDI_RW(yf0);
  HDI_RW(psa); HDI_RW(rsa); HDI_RW(usestiff); HDI_RW(xfs); HDI_RW(yfs); HDI_RW(emax); HDI_RW(skp); HDI_RW(skr);
  HDI_RW(pivot_height); HDI_RW(models); HDI_RW(accuracy);
  HDI_RW(nx); HDI_RW(ny); HDI_RW(nsx); HDI_RW(nsy); HDI_RW(isymm); HDI_RW(xnt); HDI_RW(ynt); HDI_RW(nxt);
  HDI_RW(nyt); HDI_RW(dxr); HDI_RW(dyr); HDI_RW(difmax_x); HDI_RW(decay_x); HDI_RW(difmax_y); HDI_RW(decay_y);
  HDI_RW(ipmax_x); HDI_RW(iadaptmode_x); HDI_RW(ipmax_y); HDI_RW(ischeme); HDI_RW(imodel); HDI_RW(mgnest);
  HDI_RW(akmax); HDI_RW(beta); HDI_RW(gamma); HDI_RW(accommodation); HDI_RW(icmodel); HDI_RW(stdasp);
  HDI_RW(dnsasp); HDI_RW(const_a); HDI_RW(const_b); HDI_RW(rdsasp); HDI_RW(eyoung); HDI_RW(yldstr);
  HDI_RW(elecpot); HDI_RW(frcoe); HDI_RW(pratio); HDI_RW(crowninc); HDI_RW(camberinc); HDI_RW(twistinc);
  HDI_RW(tlnginc); HDI_RW(tanginc); HDI_RW(loadinc); HDI_RW(ptrqinc); HDI_RW(rtrqinc); HDI_RW(recessinc);
  HDI_RW(iwscale); HDI_RW(has_additional); HDI_RW(output_shear); HDI_RW(use_imf); HDI_RW(use_standard_air);
  HDI_RW(temperature); HDI_RW(humidity); HDI_RW(comments);
#undef HDI_RW
  run.def_readonly("warnings", &RunFile::warnings);

  py::class_<CaseFile>(m, "CaseFile", "A steady case: the run.dat content and its rail file")
      .def(py::init<>())
      .def_readwrite("run", &CaseFile::run)
      .def_readwrite("rail_file", &CaseFile::rail_file)
      .def_readwrite("rail_path", &CaseFile::rail_path)
      .def("to_toml", [](const CaseFile& c) { return format_case_toml(c); })
      .def("to_run_dat", [](const CaseFile& c) { return format_run_file(c.run); });
  m.def("read_case_file", [](const std::string& path) { return read_case(path); }, py::arg("path"),
        "Reads a run.dat or a TOML case (its rail: beside a run.dat, as the TOML case names it)");
  m.def("read_run_dat", [](const std::string& path) { return read_run_file(path); }, py::arg("path"));

  py::class_<DynamicCase> dyn(m, "DynamicCase", "A dynamic case (dynamics.def or TOML): SI, hdisim's signs "
                                                "(dynamic_case.hpp)");
#define HDI_RW(field) dyn.def_readwrite(#field, &DynamicCase::field)
  HDI_RW(length); HDI_RW(width); HDI_RW(cg_x); HDI_RW(cg_y); HDI_RW(cg_depth); HDI_RW(altitude); HDI_RW(load);
  HDI_RW(load_x); HDI_RW(load_y); HDI_RW(mass); HDI_RW(pitch_inertia); HDI_RW(roll_inertia); HDI_RW(yaw_inertia);
  HDI_RW(disk_speed); HDI_RW(time_step); HDI_RW(end_time); HDI_RW(radius); HDI_RW(inner_radius);
  HDI_RW(outer_radius); HDI_RW(skew); HDI_RW(vertical_stiffness); HDI_RW(pitch_stiffness); HDI_RW(roll_stiffness);
  HDI_RW(vertical_damping); HDI_RW(pitch_damping); HDI_RW(roll_damping); HDI_RW(static_pitch); HDI_RW(static_roll);
  HDI_RW(hm); HDI_RW(pitch); HDI_RW(roll); HDI_RW(vz); HDI_RW(pitch_rate); HDI_RW(roll_rate);
  HDI_RW(reynolds_tolerance); HDI_RW(coupling_tolerance); HDI_RW(convection_scheme); HDI_RW(adaptive_grid);
  HDI_RW(nx); HDI_RW(ny); HDI_RW(x_sections); HDI_RW(x_section_nodes); HDI_RW(x_ratios); HDI_RW(y_sections);
  HDI_RW(y_section_nodes); HDI_RW(y_ratios); HDI_RW(difmax); HDI_RW(decay); HDI_RW(has_air); HDI_RW(p0);
  HDI_RW(mean_free_path); HDI_RW(viscosity);
#undef HDI_RW
  dyn.def("validate", &DynamicCase::validate);

  py::class_<DynamicCaseFile>(m, "DynamicCaseFile", "A dynamic case with its rail file and folder")
      .def_readwrite("dyn", &DynamicCaseFile::dyn)
      .def_readwrite("rail_file", &DynamicCaseFile::rail_file)
      .def_readwrite("rail_path", &DynamicCaseFile::rail_path)
      .def_readwrite("folder", &DynamicCaseFile::folder)
      .def_readonly("warnings", &DynamicCaseFile::warnings)
      .def("to_toml", [](const DynamicCaseFile& c) { return format_dynamic_case_toml(c.dyn, c.rail_file); })
      .def("to_dynamics_def", [](const DynamicCaseFile& c) { return format_dynamics_file(c.dyn); });
  m.def("read_dynamic_case_file", [](const std::string& path) { return read_dynamic_case(path); }, py::arg("path"),
        "Reads a dynamics.def (4.21 or 4.039) or a TOML dynamic case");

  // ---- jobs ----
  m.def("geometry", &geometry, py::arg("rail"), py::arg("out") = "", py::arg("nx") = 0, py::arg("ny") = 0,
        py::arg("convert") = "");
  m.def("fly", &fly, py::arg("case"), py::arg("folder"), py::arg("case_path") = "", py::arg("out") = "",
        py::arg("fixed_attitude") = false, py::arg("fly_height") = false, py::arg("attitude") = py::none(),
        py::arg("accuracy") = 0.0, py::arg("adapt_passes") = 1, py::arg("direct") = false,
        py::arg("tolerance") = py::none(), py::arg("vtk") = false, py::arg("fields") = true,
        py::arg("progress") = py::none());
  m.def("dynamic", &dynamic, py::arg("case"), py::arg("case_path"), py::arg("out") = "", py::arg("grid_nodes") = 0,
        py::arg("time_step") = 0.0, py::arg("end_time") = 0.0, py::arg("from_steady") = false,
        py::arg("output_every") = 1, py::arg("checkpoint_every") = 0, py::arg("restart") = "", py::arg("threads") = 0,
        py::arg("vtk_every") = 0, py::arg("snapshot_every") = 0, py::arg("progress") = py::none(),
        py::arg("progress_every") = 1);
  m.def("write_vtk", &write_vtk, py::arg("path"), py::arg("x"), py::arg("y"), py::arg("fields"),
        py::arg("time") = py::none(), "Writes a .vtr: fields as (len(y), len(x)) arrays at the nodes");
  m.def("write_pvd", &write_pvd, py::arg("path"), py::arg("steps"), "Writes a .pvd: [(time_s, file), ...]");
  m.def("interrupt", [] { core::request_interrupt(0); },
        "Asks the running job to stop at its next poll point (from another thread or a callback)");
}
