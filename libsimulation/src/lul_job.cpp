// The load / unload job (lul_job.hpp, docs/lul.md).
#include "hdi/simulation/lul_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "dynamic_setup.hpp"
#include "field_files.hpp"
#include "json_io.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/contact/impact.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"
#include "hdi/simulation/lul_structure.hpp"
#include "hdi/simulation/model_choices.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace airbearing;

namespace {
constexpr double kGram = ModelChoices::reference_gravity * 1e-3;  // the 421.40 files' gram [N], as its f0

// Generalized forces (Fz, F_pitch, F_roll) of DynamicSolver's equations.
std::array<double, 3> generalized(const BearingLoads& b) {
  return {b.total_force(), -b.total_moment_x(), -b.total_moment_y()};
}

// Centres of the positive and of the suction part of the air bearing force, from p - pa at the nodes over their
// node-centred control volumes [m]; (0, 0) for a part that is absent.
struct ForceCentres {
  double xp = 0, yp = 0, xn = 0, yn = 0;
};
ForceCentres force_centres(const core::Grid2D& g, const std::vector<double>& P) {
  const auto& x = g.x.nodes();
  const auto& y = g.y.nodes();
  const std::size_t nx = x.size(), ny = y.size();
  auto half = [](const std::vector<double>& v, std::size_t i) {
    const double a = i > 0 ? v[i - 1] : v[i], b = i + 1 < v.size() ? v[i + 1] : v[i];
    return 0.5 * (b - a);
  };
  double fp = 0, fpx = 0, fpy = 0, fn = 0, fnx = 0, fny = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double f = (P[i + nx * j] - 1.0) * half(x, i) * half(y, j);
      if (f > 0) fp += f, fpx += f * x[i], fpy += f * y[j];
      if (f < 0) fn += f, fnx += f * x[i], fny += f * y[j];
    }
  ForceCentres c;
  if (fp > 0) c.xp = fpx / fp, c.yp = fpy / fp;
  if (fn < 0) c.xn = fnx / fn, c.yn = fny / fn;
  return c;
}

void write_pressure(const fs::path& p, const core::Grid2D& g, const std::vector<double>& P) {
  FILE* f = std::fopen(p.string().c_str(), "w");
  if (!f) throw Error("cannot write " + p.string());
  const std::size_t nx = g.x.size(), ny = g.y.size();
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) std::fprintf(f, " %.10E", P[i + nx * j]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

// nload.dat (421.40's 13 columns) and lul.csv (SI), a row per output step, flushed.
class LulHistory {
 public:
  explicit LulHistory(const fs::path& out) {
    for (const char* name : {"nload.dat", "lul.csv"}) {
      const fs::path p = out / name;
      FILE* f = std::fopen(p.string().c_str(), "w");
      if (!f) throw Error("cannot write " + p.string());
      files_.push_back(f), paths_.push_back(p.string());
    }
    std::fprintf(files_[1],
                 "step,time_s,dt_s,state,tab_z_m,ramp_z_m,slider_force_N,ramp_force_N,slider_z_m,hm_m,pitch_rad,"
                 "roll_rad,force_N,force_pos_N,force_neg_N,contact_force_N,min_clearance_m,min_x_m,min_y_m,"
                 "coupling_iterations\n");
  }
  ~LulHistory() {
    for (FILE* f : files_) std::fclose(f);
  }
  LulHistory(const LulHistory&) = delete;
  LulHistory& operator=(const LulHistory&) = delete;
  void row(long step, double dt, const DynamicState& s, const suspension::MultiStateSuspension& m,
           const ForceCentres& fc, const SurfaceModel::MinSpacing& ms, double L, int iterations) {
    const auto mo = m.motion();
    const double zs = mo.displacement[suspension::idx(suspension::SliderDof::Z)];
    std::fprintf(files_[0],
                 "%17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E %17.9E\n",
                 s.time, mo.tab_z, m.slider_force() / kGram, m.ramp_force() / kGram, zs, 0.0, fc.xp / L, fc.yp / L,
                 fc.xn / L, fc.yn / L, ms.h, ms.x, ms.y);
    const double ramp = m.params().ramp == suspension::RampMotion::None ? 0.0 : m.ramp_height();
    const auto& l = s.loads;
    std::fprintf(files_[1], "%ld,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                            "%.17g,%.17g,%.17g,%.17g,%d\n",
                 step, s.time, dt, m.state(), mo.tab_z, ramp, m.slider_force(), m.ramp_force(), zs, s.attitude.hm,
                 s.attitude.pitch, s.attitude.roll, l.force, l.force_pos, l.force_neg, l.contact_force, ms.h, ms.x,
                 ms.y, iterations);
    for (FILE* f : files_) std::fflush(f);
  }
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  std::vector<FILE*> files_;
  std::vector<std::string> paths_;
};

// lduldpair.out: the L/UL parameters of the case as the run took them.
void write_pairs(const fs::path& p, const DynamicCase& c, const LulJobOptions& o, double dt, std::size_t nx,
                 std::size_t ny) {
  std::ofstream f(p);
  if (!f) throw Error("cannot write " + p.string());
  const auto& l = *c.load_unload;
  f << fmt::format("L/UL      = {} ({})\n", static_cast<int>(l.mode), to_string(l.mode));
  f << fmt::format("kz1       = {:.6g} N/m\nAccL/UL   = {:.6g} m/s^2\nv         = {:.6g} m/s\n", l.tab_stiffness,
                   l.acceleration, l.speed);
  f << fmt::format("N_Sta     = {}\nN_Par     = {}\nOutPr5    = {}\n", l.states.size() + 1, l.parameters,
                   l.pressure_output ? 1 : 0);
  for (std::size_t i = 0; i < 4; ++i) f << fmt::format("p@t{}      = {:.6g} ms\n", i + 1, l.pressure_times[i] * 1e3);
  f << fmt::format("S.pitch   = {:.6g} rad\nS.roll    = {:.6g} rad (hdisim's sign: + inner edge higher)\n",
                   c.static_pitch, c.static_roll);
  f << fmt::format("I_ey      = {:.6g} Pa\nI_ydst    = {:.6g} Pa\nI_rad     = {:.6g} m\n", l.impact_modulus,
                   l.impact_yield, l.impact_radius);
  for (std::size_t i = 0; i < l.states.size(); ++i) {
    const auto& s = l.states[i];
    f << fmt::format("State_{}   f{}1 = {:.6g} g, f{}2 = {:.6g} g\n", i + 2, i + 2, s.upper_force / kGram, i + 2,
                     s.lower_force / kGram);
    for (int r = 0; r < 4; ++r)
      f << fmt::format("          {:14.6e} {:14.6e} {:14.6e} {:14.6e}\n", s.stiffness(r, 0), s.stiffness(r, 1),
                       s.stiffness(r, 2), s.stiffness(r, 3));
  }
  f << fmt::format("f0        = {:.6g} g\nrpm       = {:.6g}\nra        = {:.6g} m\nskew      = {:.6g} rad\n",
                   c.load / kGram, c.disk_speed / (2 * 3.14159265358979323846 / 60), c.radius, c.skew);
  f << fmt::format("dt        = {:.6g} s (reduced x {:g} for {} steps after a state switch)\n", dt, o.reduction,
                   o.reduced_steps);
  f << fmt::format("grid      = {} x {}\nclear     = {:.6g} m\n", nx, ny, o.clear_height);
}

}  // namespace

std::vector<std::string> LulJobOptions::validate() const {
  std::vector<std::string> p;
  if (!(time_step >= 0) || !std::isfinite(time_step)) p.push_back("time_step: expected >= 0 s (0: the case's)");
  if (!(end_time >= 0) || !std::isfinite(end_time)) p.push_back("end_time: expected >= 0 s (0: the case's)");
  if (!(clear_height > 0) || !std::isfinite(clear_height)) p.push_back("clear_height: expected > 0 m");
  if (!(settle_time >= 0) || !std::isfinite(settle_time)) p.push_back("settle_time: expected >= 0 s");
  if (!(reduction > 0 && reduction <= 1)) p.push_back("reduction: expected in (0, 1]");
  if (reduced_steps < 0) p.push_back("reduced_steps: expected >= 0");
  if (max_retries < 0) p.push_back("max_retries: expected >= 0");
  if (output_every < 1) p.push_back("output_every: expected >= 1");
  if (grid_nodes != 0 && grid_nodes < 5) p.push_back("grid_nodes: expected 0 (the case's grid) or >= 5");
  return p;
}

const char* to_string(LulJobResult::Status s) {
  switch (s) {
    case LulJobResult::Status::Completed: return "completed";
    case LulJobResult::Status::Interrupted: return "interrupted";
    case LulJobResult::Status::Failed: break;
  }
  return "failed";
}

std::string LulJobResult::report() const {
  std::string r = fmt::format("hdi lul: {} after {} steps, t = {:.6g} ms ({} x {} grid, {:.2f} s){}\n", to_string(status),
                              steps, time * 1e3, nx, ny, wall_seconds,
                              stop_reason.empty() ? "" : ": " + stop_reason);
  if (!message.empty()) r += "  " + message + "\n";
  const auto& s = summary;
  if (has_steady)
    r += fmt::format("  steady start: hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad\n", steady.hm * 1e9,
                     steady.pitch * 1e6, steady.roll * 1e6);
  r += fmt::format("  largest suction {:.4f} g at t = {:.5f} ms, tab {:.3f} um; peak ramp force {:.4f} g at {:.5f} ms\n",
                   s.lift_off_force / kGram, s.lift_off_time * 1e3, s.lift_off_tab * 1e6, s.peak_ramp_force / kGram,
                   s.peak_ramp_time * 1e3);
  r += fmt::format("  minimum clearance {:.4f} nm at t = {:.5f} ms, (x, y) = ({:.1f}, {:.1f}) um; {}\n",
                   s.min_clearance * 1e9, s.min_clearance_time * 1e3, s.min_clearance_x * 1e6, s.min_clearance_y * 1e6,
                   s.contact ? "the slider touched the disk" : "no contact");
  for (const auto& w : written) r += "  wrote " + w + "\n";
  return r;
}

LulJobResult run_lul_job(const LulJobOptions& opt) {
  if (auto p = opt.validate(); !p.empty()) throw ConfigError("lul job: " + p.front());
  LulJobResult result;
  result.provenance = Provenance::start("lul", opt.command_line, opt.threads);
  const std::string case_path = detail::case_file_of(opt.case_path);
  const DynamicCaseFile cf = read_dynamic_case(case_path);
  const detail::CaseRef ref{cf, case_path, "hdi lul"};
  const DynamicCase& c = cf.dyn;
  if (!c.load_unload)
    throw InputError(case_path, 0, "Dynamic Load/Unload",
                     "expected the Dynamic Load/Unload section of the L/UL simulator 421.40 (a 4.21 file without it "
                     "is a dynamic flying case: hdi dynamic)");
  const auto& lul = *c.load_unload;
  detail::check_supported(ref, true);
  result.warnings = cf.warnings;
  for (const auto& w : cf.warnings)
    if (opt.on_warning) opt.on_warning(w);
  if (std::abs(c.load_x - c.cg_x) > 1e-9 * c.length || std::abs(c.load_y - c.cg_y) > 1e-9 * c.length)
    throw ref.error("xf0", "421.40 puts the load point at the gravity centre: xf0, yf0 must be xg, yg (its manual, "
                           "section 4.2)");

  const fs::path out = opt.output_dir.empty() ? fs::path(cf.folder.empty() ? "." : cf.folder) : fs::path(opt.output_dir);
  fs::create_directories(out);

  const auto rail = read_rail_file(cf.rail_path, {});
  const SliderGeometry& slider = rail.geometry;
  const SurfaceModel surface(slider);
  GasParams gas;
  if (c.has_air) gas = {c.p0, c.mean_free_path, c.viscosity};
  const FlowFactor flow = detail::flow_of(c.slip);
  const ConvectionScheme scheme = detail::scheme_of(ref);
  const DiskMotion motion{c.disk_speed, c.radius, c.skew, c.cg_x, c.cg_y};

  // The free-state suspension as the steady solver sees it (f0 at the load point, skp / skr about PSA / RSA).
  DynamicSuspensionParams sp;
  sp.mass = c.mass, sp.pitch_inertia = c.pitch_inertia, sp.roll_inertia = c.roll_inertia;
  sp.preload = c.load, sp.x = c.load_x, sp.y = c.load_y;
  sp.vertical_stiffness = c.vertical_stiffness, sp.pitch_stiffness = c.pitch_stiffness;
  sp.roll_stiffness = c.roll_stiffness;
  sp.vertical_damping = c.vertical_damping, sp.pitch_damping = c.pitch_damping, sp.roll_damping = c.roll_damping;
  sp.static_pitch = c.static_pitch, sp.static_roll = c.static_roll;
  if (auto p = sp.validate(); !p.empty()) throw ref.error("amz", p.front());
  suspension::MultiStateParams msp = multistate_params(c);
  if (lul.mode == LulMode::Settle) msp.ramp = suspension::RampMotion::None;
  if (auto p = msp.validate(); !p.empty()) throw ref.error("State_2 stiffness", p.front());

  DynamicOptions dopt;
  const double dt0 = opt.time_step > 0 ? opt.time_step : c.time_step;
  dopt.dt = dt0;
  dopt.reynolds.threads = opt.threads;
  if (c.reynolds_tolerance > 0 && c.reynolds_tolerance <= 1e-3) dopt.reynolds.tolerance = c.reynolds_tolerance;
  // 4.21's emax: the normalized change of the flying height in a step (hdi dynamic's reading); at least 1e-12 m,
  // the dynamic solver's own default
  if (c.coupling_measure == CouplingMeasure::AttitudeChange && c.coupling_tolerance > 0)
    dopt.coupling_tolerance = std::max(c.coupling_tolerance * std::max(std::abs(c.hm), 1e-9), 1e-12);
  const double end_time = opt.end_time > 0 ? opt.end_time : c.end_time;
  if (!(end_time >= dt0)) throw ref.error("tf", fmt::format("expected at least one step ({:g} s), found {:g} s", dt0, end_time));

  // Contact: the zone under the slider's radius, gated by its glide height over the slider's smallest clearance.
  std::unique_ptr<ContactLoads> contact;
  double glide = std::numeric_limits<double>::infinity();
  const Attitude file_attitude{c.hm, c.pitch + (lul.mode == LulMode::Load ? c.static_pitch : 0.0),
                               c.roll + (lul.mode == LulMode::Load ? c.static_roll : 0.0)};
  const bool from_steady = lul.mode != LulMode::Load;
  detail::RunGrid rg = detail::set_up_grid(ref, surface, slider, motion, gas, flow, scheme, file_attitude,
                                           sp.steady_load(), opt.grid_nodes, from_steady, opt.threads);
  result.nx = rg.grid.x.size(), result.ny = rg.grid.y.size();
  result.steady = rg.steady, result.has_steady = rg.has_steady;
  {
    auto& prov = result.provenance;
    prov.add_input(is_toml_name(case_path) ? "case" : "dynamics.def", case_path);
    prov.add_input("rail", cf.rail_path);
    if (c.old_grid && opt.grid_nodes == 0)
      for (const char* f : {"x.dat", "y.dat"}) prov.add_input(f, (fs::path(cf.folder) / f).string());
    prov.nx = result.nx, prov.ny = result.ny;
    prov.grid = fmt::format("{} x {}{}", result.nx, result.ny,
                            opt.grid_nodes > 0 ? " (uniform, --grid)"
                            : c.adaptive_grid  ? " (adapted by the steady solve at the start)"
                            : c.old_grid       ? " (x.dat / y.dat)"
                                               : " (the case's series)");
    prov.add_model("suspension", fmt::format("421.40 4-DOF multi-state, {} states", lul.states.size() + 1));
    prov.add_model("mode", to_string(lul.mode));
    prov.add_model("slip", to_string(flow.model()));
    prov.add_model("convection_scheme", to_string(scheme));
    prov.add_model("film_time_scheme", "BDF2 (backward Euler after each change of step)");
    prov.add_model("structure", "Newmark average acceleration");
    prov.add_model("time_step_s", fmt::format("{}", dt0));
  }
  if (c.contact_model > 0 && !c.contact_zones.empty()) {
    const auto all = asperity_contact_params(c);
    std::size_t k = 0;
    for (std::size_t i = 0; i < all.zones.size(); ++i)
      if (c.radius >= all.zones[i].start_radius && c.radius <= all.zones[i].end_radius) k = i;
    ContactLoadParams cp;
    cp.asperity = true;
    cp.asperity_params = all;
    cp.asperity_params.zones = {all.zones[k]};
    cp.asperity_params.zones[0].start_radius = 0, cp.asperity_params.zones[0].end_radius = std::numeric_limits<double>::infinity();
    glide = all.zones[k].glide_height;
    cp.asperity_params.zones[0].glide_height = std::numeric_limits<double>::infinity();
    cp.asperity_params.gating = contact::GlideGating::None;
    try {
      contact = std::make_unique<ContactLoads>(surface, rg.grid, cp);
    } catch (const ConfigError& e) {
      throw ref.error(fmt::format("contact zone {}", k + 1), e.what());
    }
    contact->set_disk_motion(motion);
  }

  // The start: the steady flying state (unload, settle) or the parked slider at the case's height (load).
  Attitude start = rg.has_steady && from_steady ? rg.steady : file_attitude;
  std::vector<double> P0 = from_steady ? rg.P0 : std::vector<double>{};
  const double z_ref = to_load_point(start, slider, sp.x, sp.y)[0];
  suspension::MultiStateInitial init;
  init.pitch = start.pitch, init.roll = start.roll;
  if (lul.mode == LulMode::Load) {
    // Parked: the slider in static balance with the air bearing at its height (E_s = F), the ramp carrying f0.
    DynamicSolver probe(*rg.geometry, slider, motion, gas, flow, scheme, sp, dopt);
    probe.start(start);
    const auto F = generalized(probe.state().loads);
    init.slider_force_given = true;
    init.slider_force = F, init.loads = F;
    // The ramp's force on the parked tab: f0 K11 / (-K21) of the state the parked slider force selects (K21 the
    // tab-slider entry), the force at which the tab leaves the ramp (F_L = 0) just as F_S reaches f0 with the
    // slider's z held, so that the free state takes over at its own preload. (The manual gives no parked force;
    // f0 itself would hand the free state F_S = f0 (1 - K21 / K11), 1.37 f0 with its sample's matrices.)
    init.tab_on_ramp = true;
    {
      const auto& Kp = msp.states[0].stiffness;  // state 2: the parked F_S is the air bearing's, about 0
      init.ramp_force = Kp(1, 0) < 0 ? c.load * Kp(0, 0) / -Kp(1, 0) : c.load;
    }
    init.vz = c.vz, init.vp = c.pitch_rate, init.vr = c.roll_rate;
    P0 = probe.pressure();
  } else {
    // The steady flying state: the free-state forces balance the air bearing's (the steady solver's equilibrium),
    // so the start is at rest with no acceleration.
    init.loads = {c.load, c.pitch_stiffness * (start.pitch - c.static_pitch),
                  c.roll_stiffness * (start.roll - c.static_roll)};
    if (lul.mode == LulMode::Unload) init.tab_on_ramp = true, init.ramp_force = 0.0;  // the ramp just touches the tab
  }
  MultiStateStructure structure(suspension::MultiStateSuspension(msp, init), z_ref);
  DynamicSolver solver(*rg.geometry, slider, motion, gas, flow, scheme, sp, dopt);
  solver.set_structure(&structure);
  // Impact (421.40: "calculated if the flying height is less than zero"): libcontact's elastic-plastic sphere with
  // I_ey, I_ydst, I_rad at the deepest point of the slider (SurfaceModel::min_spacing), its history (the deepest
  // interference of the current impact) committed after every accepted step.
  std::unique_ptr<contact::ImpactModel> impact;
  contact::ImpactState impact_state;
  if (lul.impact_modulus > 0 && lul.impact_yield > 0 && lul.impact_radius > 0) {
    contact::ImpactParams ip;
    ip.elastic_modulus = lul.impact_modulus, ip.yield_strength = lul.impact_yield, ip.impact_radius = lul.impact_radius;
    ip.poisson_ratio = c.poisson_ratio, ip.friction_coefficient = c.friction;
    try {
      impact = std::make_unique<contact::ImpactModel>(ip);
    } catch (const ConfigError& e) {
      throw ref.error("I_ey", e.what());
    }
  }
  if (contact || impact) {
    const ContactLoads* cl = contact.get();
    const contact::ImpactModel* im = impact.get();
    const contact::ImpactState* is = &impact_state;
    const SurfaceModel* sm = &surface;
    solver.set_extra_loads(
        [cl, im, is, sm, glide](const Attitude& a, const SuspensionLoad& l) {
          ExtraLoads e;
          const auto ms = sm->min_spacing(a);
          if (cl && ms.h < glide) e = cl->evaluate(a, l.x, l.y).loads;  // below the glide height only
          if (im && ms.h < 0) {  // the impact force at the deepest point, into the contact part
            const double f = im->point(-ms.h, *is).force;
            e.contact_force += f, e.contact_moment_x += f * (ms.x - l.x), e.contact_moment_y += f * (ms.y - l.y);
          }
          return e;
        },
        contact ? contact->settings() : ExtraLoadSettings{});
  }
  solver.start(start, {}, 0.0, P0);

  // Files
  detail::write_grid_files(out, surface, rg.grid, slider.length, result.written);
  write_pairs(out / "lduldpair.out", c, opt, dt0, result.nx, result.ny);
  result.written.push_back((out / "lduldpair.out").string());
  detail::History history(out, false, surface, slider);
  LulHistory lh(out);
  for (const auto& p : history.paths()) result.written.push_back(p);
  for (const auto& p : lh.paths()) result.written.push_back(p);

  auto& S = result.summary;
  S.min_clearance = std::numeric_limits<double>::infinity();
  auto observe = [&](long step, int iterations, bool write) {
    const auto& st = solver.state();
    const auto& m = structure.model();
    const auto ms = surface.min_spacing(st.attitude);
    const double W = st.loads.force;
    if (-W > S.lift_off_force) S.lift_off_force = -W, S.lift_off_time = st.time, S.lift_off_tab = m.motion().tab_z;
    if (m.ramp_force() > S.peak_ramp_force) S.peak_ramp_force = m.ramp_force(), S.peak_ramp_time = st.time;
    if (ms.h < S.min_clearance)
      S.min_clearance = ms.h, S.min_clearance_time = st.time, S.min_clearance_x = ms.x, S.min_clearance_y = ms.y;
    if (ms.h <= 0 || st.loads.contact_force > 0) S.contact = true;
    if (write) {
      history.row(step, st, nullptr);
      lh.row(step, solver.options().dt, st, m, force_centres(rg.grid, solver.pressure()), ms, slider.length,
             iterations);
    }
    return ms.h;
  };
  observe(0, 0, true);

  // The time loop
  int snapshot = 0;
  std::string stopped;
  int stop_signal = 0;
  long step = 0;
  int reduced_left = 0, retries = 0;
  bool failed = false;
  const auto t_start = std::chrono::steady_clock::now();
  const long steps_estimate = std::max(1L, std::lround(end_time / dt0));
  int state = structure.model().state();
  while (solver.state().time + 0.5 * solver.options().dt < end_time) {
    if (core::interrupt_requested()) {
      stop_signal = core::interrupt_signal();
      break;
    }
    DynamicStepReport rep;
    try {
      rep = solver.step();
    } catch (const core::Interrupted& e) {
      stop_signal = e.signal();
      break;
    }
    if (rep.status == DynamicStepReport::Status::Failed) {
      if (retries >= opt.max_retries) {
        failed = true;
        result.message = fmt::format("step {} failed at t = {:.9g} s with dt = {:g} s after {} retries: {}", step + 1,
                                     solver.state().time, solver.options().dt, retries, rep.message);
        break;
      }
      ++retries;
      solver.set_time_step(0.25 * solver.options().dt);
      reduced_left = std::max(reduced_left, opt.reduced_steps);
      continue;
    }
    retries = 0;
    ++step;
    const int now = structure.model().state();
    const bool switched = now != state || structure.last_report().substeps > 1;
    if (now != state) S.switches.emplace_back(solver.state().time, now);
    if (state >= 2 && now == 1 && !S.tab_left_ramp) S.tab_left_ramp = true, S.tab_leave_time = solver.state().time;
    state = now;
    const bool final_row = solver.state().time + 0.5 * solver.options().dt >= end_time;
    const double h = observe(step, rep.coupling_iterations, switched || final_row || step % opt.output_every == 0);
    if (impact) {
      const auto ip = impact->point(std::max(0.0, -h), impact_state);
      impact_state = ip.state;
      if (ip.force > S.peak_impact_force) S.peak_impact_force = ip.force, S.peak_impact_time = solver.state().time;
    }
    const bool in_impact = h < 0;
    // the step: reduced after a switch, restored after reduced_steps
    if ((switched || in_impact) && opt.reduced_steps > 0) {  // (while in impact the step stays reduced)
      reduced_left = opt.reduced_steps;
      solver.set_time_step(dt0 * opt.reduction);
    } else if (reduced_left > 0 && --reduced_left == 0) {
      solver.set_time_step(dt0);
    } else if (reduced_left == 0 && solver.options().dt != dt0) {
      solver.set_time_step(dt0);
    }
    // pressure profiles at p@t1..p@t4
    while (lul.pressure_output && snapshot < 4 && solver.state().time >= lul.pressure_times[static_cast<std::size_t>(snapshot)]) {
      ++snapshot;
      write_pressure(out / fmt::format("press{}.dat", snapshot), rg.grid, solver.pressure());
      const fs::path pp = out / fmt::format("presh{}.dat", snapshot);
      FILE* f = std::fopen(pp.string().c_str(), "w");
      if (!f) throw Error("cannot write " + pp.string());
      std::fprintf(f, "%17.9E %17.9E\n", solver.state().time, solver.state().loads.force / kGram);
      std::fclose(f);
      result.written.push_back((out / fmt::format("press{}.dat", snapshot)).string());
      result.written.push_back(pp.string());
    }
    if (opt.on_progress) {
      DynamicProgress pr;
      pr.step = step, pr.steps = steps_estimate, pr.time = solver.state().time, pr.end_time = end_time;
      pr.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      pr.steps_per_second = pr.wall_seconds > 0 ? static_cast<double>(step) / pr.wall_seconds : 0;
      pr.eta_seconds = pr.steps_per_second > 0 && pr.time > 0 ? pr.wall_seconds * (end_time - pr.time) / pr.time : 0;
      pr.state = &solver.state();
      try {
        opt.on_progress(pr);
      } catch (...) {  // the observer's trouble is not the job's
      }
    }
    if (lul.mode == LulMode::Unload && h > opt.clear_height) {
      S.lifted_off = true;
      result.stop_reason = "unload cleared";
      if (!switched && step % opt.output_every != 0) observe(step, rep.coupling_iterations, true);
      break;
    }
    if (lul.mode == LulMode::Load && S.tab_left_ramp && solver.state().time >= S.tab_leave_time + opt.settle_time) {
      result.stop_reason = "load settled";
      if (!switched && step % opt.output_every != 0) observe(step, rep.coupling_iterations, true);
      break;
    }
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  result.steps = step;
  result.time = solver.state().time;
  result.statistics = solver.statistics();
  if (failed) {
    result.status = LulJobResult::Status::Failed;
  } else if (stop_signal != 0) {
    result.status = LulJobResult::Status::Interrupted;
    if (step % opt.output_every != 0) observe(step, 0, true);
    result.message = fmt::format("{} at step {}, t = {:.9g} s: every file holds the steps up to there",
                                 core::Interrupted(stop_signal).what(), step, solver.state().time);
    stopped = result.message;
  } else {
    result.status = LulJobResult::Status::Completed;
    if (result.stop_reason.empty()) result.stop_reason = "end time";
  }
  if (!std::isfinite(S.min_clearance)) S.min_clearance = 0;

  // The last pressure and the summary
  write_pressure(out / "p2.dat", rg.grid, solver.pressure());
  result.written.push_back((out / "p2.dat").string());
  {
    const fs::path jp = out / "lul.json";
    using detail::Json, detail::number_or_null;
    Json j = Json::object();
    result.provenance.finish();
    j["program"] = result.provenance.program;
    j["case"] = case_path;
    j["status"] = to_string(result.status);
    j["stop_reason"] = result.stop_reason;
    j["message"] = result.message;
    j["mode"] = to_string(lul.mode);
    j["speed_m_per_s"] = lul.speed;
    j["dt_s"] = dt0;
    j["nx"] = result.nx;
    j["ny"] = result.ny;
    j["steps"] = result.steps;
    j["time_s"] = number_or_null(result.time);
    j["wall_seconds"] = number_or_null(result.wall_seconds);
    if (result.has_steady)
      j["steady_attitude"] = {{"hm_m", result.steady.hm}, {"pitch_rad", result.steady.pitch},
                              {"roll_rad", result.steady.roll}};
    j["lifted_off"] = S.lifted_off;
    j["lift_off"] = {{"time_s", S.lift_off_time}, {"tab_z_m", S.lift_off_tab}, {"suction_force_N", S.lift_off_force}};
    j["peak_ramp_force"] = {{"force_N", S.peak_ramp_force}, {"time_s", S.peak_ramp_time}};
    j["min_clearance"] = {{"clearance_m", S.min_clearance}, {"time_s", S.min_clearance_time},
                          {"x_m", S.min_clearance_x}, {"y_m", S.min_clearance_y}};
    j["impact_peak"] = {{"force_N", S.peak_impact_force}, {"time_s", S.peak_impact_time}};
    j["contact"] = S.contact;
    j["tab_left_ramp"] = S.tab_left_ramp;
    j["tab_leave_time_s"] = S.tab_leave_time;
    Json sw = Json::array();
    for (const auto& [t, entered] : S.switches) sw.push_back({{"time_s", t}, {"state", entered}});
    j["switches"] = sw;
    j["statistics"] = {{"steps", result.statistics.steps},
                       {"coupling_iterations", result.statistics.coupling_iterations},
                       {"not_converged", result.statistics.not_converged},
                       {"solver_seconds", number_or_null(result.statistics.seconds)}};
    j["provenance"] = detail::provenance_json(result.provenance, false);
    detail::write_json_file(jp, j);
    result.written.push_back(jp.string());
    const fs::path cp = out / "lul_summary.csv";
    std::ofstream s(cp);
    s << "status,stop_reason,lifted_off,lift_off_time_s,lift_off_tab_z_m,lift_off_suction_N,peak_ramp_force_N,"
         "peak_ramp_time_s,min_clearance_m,min_clearance_time_s,min_clearance_x_m,min_clearance_y_m,contact,"
         "tab_left_ramp,tab_leave_time_s\n";
    s << fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{:.17g}\n",
                     to_string(result.status), result.stop_reason, S.lifted_off ? 1 : 0, S.lift_off_time,
                     S.lift_off_tab, S.lift_off_force, S.peak_ramp_force, S.peak_ramp_time, S.min_clearance,
                     S.min_clearance_time, S.min_clearance_x, S.min_clearance_y, S.contact ? 1 : 0,
                     S.tab_left_ramp ? 1 : 0, S.tab_leave_time);
    result.written.push_back(cp.string());
    // provenance.json: the record with every file written (the 421.40 files have no room for it)
    result.provenance.outputs = result.written;
    result.provenance.outputs.push_back((out / "provenance.json").string());
    result.written.push_back(write_provenance(out, result.provenance));
  }
  if (!stopped.empty()) throw core::Interrupted(stop_signal, stopped);
  return result;
}

}  // namespace hdi::simulation
