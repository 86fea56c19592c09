#include "hdi/simulation/dynamic_solver.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::simulation {

using airbearing::Attitude;
using airbearing::BearingLoads;
using airbearing::ReynoldsOperator;
using airbearing::ReynoldsProblem;
using airbearing::SolveReport;
using Clock = std::chrono::steady_clock;

namespace {
constexpr double kFilmScale = 10e-9;  // h_ref of the normalization (as the steady solver's)

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : "; ") + e;
  return s;
}

// Generalized forces (Fz, F_pitch, F_roll) of the air bearing and extra loads, the signs of the header's
// equations.
Eigen::Vector3d generalized(const BearingLoads& b) {
  return {b.total_force(), -b.total_moment_x(), -b.total_moment_y()};
}
}  // namespace

const char* to_string(DynamicStepReport::Status s) {
  switch (s) {
    case DynamicStepReport::Status::Ok:
      return "ok";
    case DynamicStepReport::Status::NotConverged:
      return "not-converged";
    case DynamicStepReport::Status::Failed:
      return "failed";
  }
  return "?";
}

std::vector<std::string> DynamicSuspensionParams::validate() const {
  std::vector<std::string> e;
  auto need = [&](bool ok, const char* field, double v, const char* what) {
    if (!ok) e.push_back(fmt::format("{} = {:g}: must be {}", field, v, what));
  };
  need(mass > 0 && std::isfinite(mass), "mass", mass, "finite and > 0 [kg]");
  need(pitch_inertia > 0 && std::isfinite(pitch_inertia), "pitch_inertia", pitch_inertia,
       "finite and > 0 [kg m^2]");
  need(roll_inertia > 0 && std::isfinite(roll_inertia), "roll_inertia", roll_inertia,
       "finite and > 0 [kg m^2]");
  need(preload >= 0 && std::isfinite(preload), "preload", preload, "finite and >= 0 [N]");
  for (auto [v, name] : {std::pair{vertical_stiffness, "vertical_stiffness"},
                         {pitch_stiffness, "pitch_stiffness"},
                         {roll_stiffness, "roll_stiffness"},
                         {vertical_damping, "vertical_damping"},
                         {pitch_damping, "pitch_damping"},
                         {roll_damping, "roll_damping"}})
    need(v >= 0 && std::isfinite(v), name, v, "finite and >= 0");
  for (auto [v, name] : {std::pair{x, "x"},
                         {y, "y"},
                         {pitch_torque, "pitch_torque"},
                         {roll_torque, "roll_torque"},
                         {static_pitch, "static_pitch"},
                         {static_roll, "static_roll"},
                         {pivot_height, "pivot_height"}})
    need(std::isfinite(v), name, v, "finite");
  need(!std::isinf(reference_spacing), "reference_spacing", reference_spacing,
       "finite, or NaN for the initial state's");
  return e;
}

airbearing::SuspensionLoad DynamicSuspensionParams::steady_load() const {
  airbearing::SuspensionLoad l;
  l.force = preload, l.x = x, l.y = y, l.pivot_height = pivot_height;
  const bool kp = pitch_stiffness > 0, kr = roll_stiffness > 0;
  if (!kp && !kr) {
    l.pitch_torque = pitch_torque, l.roll_torque = roll_torque;
    return l;
  }
  if (kp != kr && ((!kp && pitch_torque != 0) || (!kr && roll_torque != 0)))
    throw ConfigError(
        fmt::format("steady load of the suspension: pitch stiffness {:g} and roll stiffness {:g} N m/rad "
                    "with a static torque on the one without stiffness cannot be given to the steady "
                    "solver (both stiffnesses 0, or both > 0)",
                    pitch_stiffness, roll_stiffness));
  // kp (psa' - p) = Tp + kp (psa - p): the static torque shifts the static angle.
  l.use_stiffness = true;
  l.pitch_stiffness = pitch_stiffness, l.roll_stiffness = roll_stiffness;
  l.pitch_static = static_pitch + (kp ? pitch_torque / pitch_stiffness : 0.0);
  l.roll_static = static_roll + (kr ? roll_torque / roll_stiffness : 0.0);
  return l;
}

std::vector<std::string> DynamicOptions::validate() const {
  std::vector<std::string> e;
  if (!(dt > 0) || !std::isfinite(dt)) e.push_back(fmt::format("dt = {:g} s: must be finite and > 0", dt));
  for (const auto& s : newmark.validate()) e.push_back("newmark." + s);
  if (!(coupling_tolerance > 0) || !std::isfinite(coupling_tolerance))
    e.push_back(fmt::format("coupling_tolerance = {:g} m: must be finite and > 0", coupling_tolerance));
  if (max_coupling_iterations < 1 || max_coupling_iterations > 1000)
    e.push_back(fmt::format("max_coupling_iterations = {}: must be in [1, 1000]", max_coupling_iterations));
  if (jacobian_interval < 0)
    e.push_back(fmt::format("jacobian_interval = {}: must be >= 0", jacobian_interval));
  if (fine_sweeps < 0 || fine_sweeps > 1000)
    e.push_back(fmt::format("fine_sweeps = {}: must be in [0, 1000]", fine_sweeps));
  if (!(sweep_stall > 0 && sweep_stall <= 1))
    e.push_back(fmt::format("sweep_stall = {:g}: must be in (0, 1]", sweep_stall));
  if (predictor_order < 0 || predictor_order > 2)
    e.push_back(fmt::format("predictor_order = {}: must be 0, 1 or 2", predictor_order));
  for (const auto& s : reynolds.validate()) e.push_back("reynolds." + s);
  return e;
}

std::array<double, 3> to_load_point(const Attitude& a, const airbearing::SliderGeometry& s, double xl,
                                    double yl) {
  return {a.hm + a.pitch * (s.length - xl) + a.roll * (0.5 * s.width - yl), a.pitch, a.roll};
}
Attitude from_load_point(const std::array<double, 3>& q, const airbearing::SliderGeometry& s, double xl,
                         double yl) {
  return {q[0] - q[1] * (s.length - xl) - q[2] * (0.5 * s.width - yl), q[1], q[2]};
}

namespace {
// The film of the grid at an attitude, less the disk height at each control-volume and face centre (exact
// slider moments: mean (h - d)^3 = m3 - 3 d m2 + 3 d^2 m1 - d^3 with d constant over the face).
void fill_film(const airbearing::GridGeometry& g, const airbearing::SliderGeometry& s, const Attitude& att,
               const DiskHeight& disk, double t, airbearing::FilmField& f) {
  if (!disk) {  // the library's fill, threaded on fine grids
    f = airbearing::film_from_geometry(g, att, s.length, s.width, kFilmScale);
    return;
  }
  const double L = s.length, W = s.width, i1 = 1.0 / kFilmScale, i3 = i1 * i1 * i1;
  f.cell.resize(g.cells.size());
  for (std::size_t u = 0; u < g.cells.size(); ++u) {
    const auto& c = g.cells[u];
    f.cell[u] =
        (c.mean_h(1, att, L, W) - disk(0.5 * (c.rect.x0 + c.rect.x1), 0.5 * (c.rect.y0 + c.rect.y1), t)) * i1;
  }
  auto faces = [&](const core::BigBuffer<airbearing::FaceMoments>& src, std::vector<double>& h,
                   std::vector<double>& h3) {
    h.resize(src.size()), h3.resize(src.size());
    for (std::size_t u = 0; u < src.size(); ++u) {
      const auto& fm = src[u];
      const double m1 = fm.mean_h(1, att, L, W), m2 = fm.mean_h(2, att, L, W), m3 = fm.mean_h(3, att, L, W);
      const double d = disk(0.5 * (fm.x0 + fm.x1), 0.5 * (fm.y0 + fm.y1), t);
      h[u] = (m1 - d) * i1;
      h3[u] = (m3 - 3 * d * m2 + 3 * d * d * m1 - d * d * d) * i3;
    }
  };
  faces(g.east, f.east_h, f.east_h3);
  faces(g.north, f.north_h, f.north_h3);
}

// The bearing problem without its film: grid / L, bearing numbers, D0, flow, scheme.
ReynoldsProblem base_problem(const airbearing::GridGeometry& g, const airbearing::SliderGeometry& s,
                             const airbearing::DiskMotion& motion, const airbearing::GasParams& gas,
                             const airbearing::FlowFactor& flow, airbearing::ConvectionScheme scheme) {
  ReynoldsProblem p;
  std::vector<double> xs(g.grid.x.nodes()), ys(g.grid.y.nodes());
  for (auto& v : xs) v /= s.length;
  for (auto& v : ys) v /= s.length;
  p.grid = {core::Grid1D(xs), core::Grid1D(ys)};
  airbearing::set_bearing_numbers(p, g.grid, motion, gas, kFilmScale, s.length);
  p.flow = flow;
  p.scheme = scheme;
  p.D0 = 0.5 * std::sqrt(3.14159265358979323846) * kFilmScale / gas.mean_free_path;
  return p;
}

// 12 mu L^2 / (pa h_ref^2): the squeeze number with physical time [s].
double squeeze_seconds(const airbearing::SliderGeometry& s, const airbearing::GasParams& gas) {
  return 12.0 * gas.viscosity * s.length * s.length / (gas.pressure * kFilmScale * kFilmScale);
}

// Extrapolation weights of levels n, n-1, n-2 to n+1 (constant step) for order 0, 1, 2.
std::array<double, 3> extrapolation(int order) {
  if (order <= 0) return {1, 0, 0};
  if (order == 1) return {2, -1, 0};
  return {3, -3, 1};
}
}  // namespace

struct DynamicSolver::Impl {
  const airbearing::GridGeometry& grid;
  const airbearing::SliderGeometry& slider;
  airbearing::DiskMotion motion;
  airbearing::GasParams gas;
  airbearing::FlowFactor flow;
  airbearing::ConvectionScheme scheme;
  DynamicSuspensionParams susp;
  DynamicOptions opt;
  airbearing::SuspensionLoad
      load;  // load point and pivot height for set_air_bearing_loads (force, torques unused)
  airbearing::ExtraLoadModel extra;
  airbearing::ExtraLoadSettings extra_settings;
  DiskHeight disk;
  std::function<double(double)> base;  // base (shock) acceleration a(t) along +z [m/s^2]
  double base_acc = 0;                 // a at the level being solved
  StepStructure* ext = nullptr;  // the structure when not the built-in spring-damper
  bool euler_next = false;       // the next step's film is backward Euler (after a change of the time step)
  ReynoldsProblem problem;
  double sigma = 0;
  bool started = false;
  long level = 0;  // steps since start
  DynamicState st;
  double z_ref = 0;
  Eigen::Matrix3d M, C, K;  // structure: diagonal mass, damping, stiffness
  Eigen::Vector3d q, v, a;
  std::vector<double> mass_n, mass_nm1;           // P H of levels n and n-1
  std::array<std::vector<double>, 3> P_hist;      // pressure of levels n, n-1, n-2
  std::array<Eigen::Vector3d, 3> F_hist;          // generalized bearing forces of levels n, n-1, n-2
  std::array<Eigen::Vector3d, 3> q_hist;          // displacements of levels n, n-1, n-2
  int hist = 0;                                   // levels available in the histories (1..3)
  Eigen::Matrix3d Kab = Eigen::Matrix3d::Zero();  // -dF/dq of one step
  std::array<std::vector<double>, 3> dPdq;        // pressure change per unit q of one step (with Kab)
  bool have_K = false;
  long last_refresh = 0;
  DynamicStatistics stats;
  double residual_scale = 0;  // ||R(P = 1)|| of the first transient solve
  int sweeps = 0;             // fine-grid sweep pairs of the current step
  int sweep_skip = 0;         // solves left before the fine sweeps are tried again

  Impl(const airbearing::GridGeometry& g, const airbearing::SliderGeometry& s,
       const airbearing::DiskMotion& m, const airbearing::GasParams& ga, airbearing::FlowFactor f,
       airbearing::ConvectionScheme sc, DynamicSuspensionParams sp, DynamicOptions o)
      : grid(g), slider(s), motion(m), gas(ga), flow(std::move(f)), scheme(sc), susp(sp), opt(std::move(o)) {
    std::vector<std::string> problems;
    for (const auto& e : susp.validate()) problems.push_back("suspension." + e);
    for (const auto& e : opt.validate()) problems.push_back("options." + e);
    for (const auto& e : gas.validate()) problems.push_back("gas." + e);
    if (!problems.empty()) throw ConfigError("dynamic solver: " + join(problems));
    load.x = susp.x, load.y = susp.y, load.pivot_height = susp.pivot_height, load.force = susp.preload;
    problem = base_problem(grid, slider, motion, gas, flow, scheme);
    sigma = squeeze_seconds(slider, gas);
    M = Eigen::Vector3d(susp.mass, susp.pitch_inertia, susp.roll_inertia).asDiagonal();
    C = Eigen::Vector3d(susp.vertical_damping, susp.pitch_damping, susp.roll_damping).asDiagonal();
    K = Eigen::Vector3d(susp.vertical_stiffness, susp.pitch_stiffness, susp.roll_stiffness).asDiagonal();
  }

  Attitude attitude_of(const Eigen::Vector3d& x) const {
    return from_load_point({x[0], x[1], x[2]}, slider, susp.x, susp.y);
  }
  // Suspension's generalized forces at (x, xv): preload, springs, static torques, dampers; and the inertia of
  // a base acceleration in relative coordinates, -m a on z (the mass centre is at the load point: no moment).
  Eigen::Vector3d suspension_force(const Eigen::Vector3d& x, const Eigen::Vector3d& xv) const {
    return {
        -susp.preload - susp.vertical_stiffness * (x[0] - z_ref) - susp.vertical_damping * xv[0] -
            susp.mass * base_acc,
        susp.pitch_torque + susp.pitch_stiffness * (susp.static_pitch - x[1]) - susp.pitch_damping * xv[1],
        susp.roll_torque + susp.roll_stiffness * (susp.static_roll - x[2]) - susp.roll_damping * xv[2]};
  }

  // The Reynolds solve at an attitude and time with the problem's current time terms; loads into `out`.
  bool evaluate(const Attitude& att, double t, std::vector<double>& P, BearingLoads& out) {
    out = BearingLoads{};
    if (!att.finite()) {
      out.message = "the attitude is not finite (" + airbearing::to_string(att) + ")";
      return false;
    }
    fill_film(grid, slider, att, disk, t, problem.film);
    if (extra && extra_settings.allows_contact) {
      out.film_clamped = airbearing::clamp_film(problem.film, extra_settings.film_floor / kFilmScale);
    } else {
      for (double h : problem.film.cell)
        if (!(h > 0)) {
          out.message =
              fmt::format("the slider touches the disk at t = {:.9g} s ({})", t, airbearing::to_string(att));
          return false;
        }
    }
    std::unique_ptr<ReynoldsOperator> op;
    try {
      op = std::make_unique<ReynoldsOperator>(problem, ReynoldsOperator::Borrow{});
    } catch (const ConfigError& e) {
      out.message = e.what();
      return false;
    }
    out.reynolds = SolveReport{};
    bool done = false;
    if (sweep_skip > 0) --sweep_skip;
    if (problem.sigma > 0 && opt.fine_sweeps > 0 && sweep_skip == 0) {
      // Transient solves from a predicted pressure: at small steps the time term makes the equations nearly
      // local and a few alternating line sweeps on the fine grid converge them; otherwise the multigrid solve
      // goes on from where they stopped. The scale of the relative residual is the multigrid solve's, ||R(P =
      // 1)||, taken once per run (it changes little from step to step).
      if (!(residual_scale > 0)) {
        const std::vector<double> ones(P.size(), 1.0);
        residual_scale = std::max(op->residual_norm(ones, {}, 1), 1e-300);
      }
      for (std::size_t k = 0; k < P.size(); ++k)
        if (!(P[k] > 0)) P[k] = 1.0;
      double prev = std::numeric_limits<double>::infinity();
      for (int k = 0; k < opt.fine_sweeps; ++k) {
        const double rel = op->residual_norm(P, {}, 1) / residual_scale;
        out.reynolds.history.push_back(rel);
        if (rel <= opt.reynolds.tolerance) {
          done = true;
          break;
        }
        if (rel >
            opt.sweep_stall * prev) {  // the sweeps stall: multigrid takes over, alone for the next solves
          sweep_skip = 32;
          break;
        }
        prev = rel;
        op->relax_lines(P, 0, {}, 1, 1);
        op->relax_lines(P, 1, {}, 1, 1);
        ++sweeps;
      }
      if (done)
        out.reynolds.status = SolveReport::Status::Converged,
        out.reynolds.residual = out.reynolds.history.back();
    }
    if (!done) out.reynolds = airbearing::solve_reynolds(*op, P, opt.reynolds);
    if (!out.reynolds.converged()) {
      out.message = fmt::format("Reynolds solve {} at t = {:.9g} s: {}",
                                airbearing::to_string(out.reynolds.status), t, out.reynolds.message);
      return false;
    }
    airbearing::set_air_bearing_loads(*op, P, slider, gas, kFilmScale, load, out);
    if (extra) {
      const auto e = extra(att, load);
      out.contact_force = e.contact_force, out.contact_moment_x = e.contact_moment_x;
      out.contact_moment_y = e.contact_moment_y;
      out.imf_force = e.imf_force, out.imf_moment_x = e.imf_moment_x, out.imf_moment_y = e.imf_moment_y;
    }
    return true;
  }

  void set_transient(bool bdf2) {
    problem.sigma = sigma;
    problem.dt = opt.dt;
    problem.time_scheme = bdf2 ? airbearing::TimeScheme::Bdf2 : airbearing::TimeScheme::BackwardEuler;
    problem.mass_old = mass_n;
    if (bdf2)
      problem.mass_older = mass_nm1;
    else
      problem.mass_older.clear();
  }

  void start(const Attitude& att, std::array<double, 3> rates, double t0, std::vector<double> P) {
    if (!std::isfinite(t0)) throw ConfigError(fmt::format("dynamic start: t0 = {:g} s must be finite", t0));
    for (double r : rates)
      if (!std::isfinite(r)) throw ConfigError("dynamic start: the initial rates must be finite");
    problem.sigma = 0, problem.dt = 0, problem.mass_old.clear(), problem.mass_older.clear();
    const std::size_t n = grid.grid.nx() * grid.grid.ny();
    if (!P.empty() && P.size() != n)
      throw ConfigError(fmt::format("dynamic start: the pressure has {} values, the grid {}", P.size(), n));
    BearingLoads b;
    if (!evaluate(att, t0, P, b)) throw NumericalError("dynamic start: " + b.message);
    const auto ql = to_load_point(att, slider, susp.x, susp.y);
    q = Eigen::Vector3d(ql[0], ql[1], ql[2]);
    v = Eigen::Vector3d(rates[0], rates[1], rates[2]);
    z_ref = std::isnan(susp.reference_spacing) ? q[0] : susp.reference_spacing;
    const Eigen::Vector3d F = generalized(b);
    base_acc = base ? base(t0) : 0.0;
    a = M.ldlt().solve(F + suspension_force(q, v));
    if (ext) {
      const auto ev = ext->velocity(), ea = ext->acceleration();
      v = Eigen::Vector3d(ev[0], ev[1], ev[2]), a = Eigen::Vector3d(ea[0], ea[1], ea[2]);
    }
    euler_next = false;
    mass_n.resize(n);
    for (std::size_t k = 0; k < n; ++k) mass_n[k] = problem.film.cell[k] * P[k];
    mass_nm1 = mass_n;
    P_hist = {P, P, P};
    F_hist = {F, F, F};
    q_hist = {q, q, q};
    hist = 1;
    have_K = false;
    level = 0, last_refresh = 0;
    residual_scale = 0, sweep_skip = 0;
    stats = {};
    started = true;
    publish(t0, b, P);
  }

  void publish(double t, const BearingLoads& b, const std::vector<double>& P) {
    st.time = t;
    st.q = {q[0], q[1], q[2]};
    st.velocity = {v[0], v[1], v[2]};
    st.acceleration = {a[0], a[1], a[2]};
    st.attitude = attitude_of(q);
    st.loads = b;
    if (&P != &P_hist[0]) P_hist[0] = P;
  }

  // Newmark kinematics of a trial end displacement x: acceleration and velocity at the new level.
  void kinematics(const Eigen::Vector3d& x, Eigen::Vector3d& xa, Eigen::Vector3d& xv) const {
    const double dt = opt.dt, b = opt.newmark.beta, g = opt.newmark.gamma;
    xa = (x - q - dt * v - dt * dt * (0.5 - b) * a) / (b * dt * dt);
    xv = v + dt * ((1 - g) * a + g * xa);
  }
  static std::array<double, 3> arr(const Eigen::Vector3d& x) { return {x[0], x[1], x[2]}; }
  static Eigen::Vector3d vec(const std::array<double, 3>& x) { return {x[0], x[1], x[2]}; }
  // Residual of the structure's equations at a trial end displacement with the bearing forces F.
  Eigen::Vector3d residual(const Eigen::Vector3d& x, const Eigen::Vector3d& F) const {
    if (ext) return structure_matrix() * (x - vec(ext->trial(arr(F), opt.dt)));  // S (x - x(F))
    Eigen::Vector3d xa, xv;
    kinematics(x, xa, xv);
    return M * xa - suspension_force(x, xv) - F;
  }
  // d residual / dx without the bearing: M / (beta dt^2) + gamma C / (beta dt) + K.
  Eigen::Matrix3d structure_matrix() const {
    if (ext) {
      const auto m = ext->step_matrix(opt.dt);
      Eigen::Matrix3d S;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) S(i, k) = m[static_cast<std::size_t>(3 * i + k)];
      return S;
    }
    const double dt = opt.dt, b = opt.newmark.beta, g = opt.newmark.gamma;
    return M / (b * dt * dt) + C * (g / (b * dt)) + K;
  }

  DynamicStepReport step() {
    const auto t0 = Clock::now();
    DynamicStepReport rep;
    if (!started) {
      rep.message = "the dynamic solver was not started (start or start_from_steady)";
      return rep;
    }
    const double t1 = st.time + opt.dt;
    base_acc = base ? base(t1) : 0.0;
    const bool bdf2 = opt.film_scheme == airbearing::TimeScheme::Bdf2 && level >= 1 && !euler_next;
    set_transient(bdf2);
    // Predictor: the structure stepped with the bearing forces extrapolated from the last levels; the
    // pressure extrapolated likewise (kept > 0).
    const int order = std::min(opt.predictor_order, hist - 1);
    const auto w = extrapolation(order);
    Eigen::Vector3d Fp = Eigen::Vector3d::Zero();
    for (int k = 0; k <= order; ++k)
      Fp += w[static_cast<std::size_t>(k)] * F_hist[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d S = structure_matrix();
    // With the step Jacobian known, the forces also follow the trial's departure from the extrapolated path:
    // F(x) = Fp - Kab (x - x_p), x_p the extrapolated displacement (the residual stays linear in x).
    Eigen::Vector3d xp = Eigen::Vector3d::Zero();
    for (int k = 0; k <= order; ++k)
      xp += w[static_cast<std::size_t>(k)] * q_hist[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d Kp = have_K ? Kab : Eigen::Matrix3d::Zero();
    Eigen::Vector3d x = q - (S + Kp).partialPivLu().solve(residual(q, Fp - Kp * (q - xp)));
    std::vector<double> P = P_hist[0];
    if (order > 0)
      for (std::size_t k = 0; k < P.size(); ++k) {
        double p = 0;
        for (int l = 0; l <= order; ++l)
          p += w[static_cast<std::size_t>(l)] * P_hist[static_cast<std::size_t>(l)][k];
        P[k] = std::max(p, 0.5 * P_hist[0][k]);
      }
    // ... and the pressure follows the trial's departure from the extrapolated path through the step's
    // sensitivity.
    auto follow = [&](const Eigen::Vector3d& d) {
      if (!have_K || !opt.pressure_sensitivity) return;
      for (std::size_t k = 0; k < P.size(); ++k) {
        const double p = P[k] + dPdq[0][k] * d[0] + dPdq[1][k] * d[1] + dPdq[2][k] * d[2];
        P[k] = std::max(p, 0.5 * P[k]);
      }
    };
    follow(x - xp);
    sweeps = 0;
    BearingLoads b;
    std::vector<double> film_cell;
    Eigen::Vector3d F, dx_last = Eigen::Vector3d::Zero();
    bool refreshed = false;
    for (int it = 0;; ++it) {
      if (!evaluate(attitude_of(x), t1, P, b)) {
        rep.status = DynamicStepReport::Status::Failed;
        rep.message = b.message;
        rep.cycles += b.reynolds.iterations;
        break;
      }
      ++rep.coupling_iterations;
      rep.cycles += b.reynolds.iterations;
      F = generalized(b);
      film_cell = problem.film.cell;
      const bool refresh = !have_K ||
                           (opt.jacobian_interval > 0 && level - last_refresh >= opt.jacobian_interval) ||
                           (it >= 3 && !refreshed);
      if (refresh) {  // forward differences at x, each solve warm from P, the history held
        const double hz = 1e-3 * kFilmScale;
        const double steps[3] = {hz, hz / slider.length, hz / slider.width};
        bool ok = true;
        Eigen::Matrix3d Kn;
        for (int k = 0; k < 3 && ok; ++k) {
          Eigen::Vector3d xk = x;
          xk[k] += steps[k];
          std::vector<double> Pk = P;
          BearingLoads bk;
          ok = evaluate(attitude_of(xk), t1, Pk, bk);
          ++rep.jacobian_solves;
          rep.cycles += bk.reynolds.iterations;
          if (ok) {
            Kn.col(k) = -(generalized(bk) - F) / steps[k];
            auto& s = dPdq[static_cast<std::size_t>(k)];
            s.resize(P.size());
            for (std::size_t i = 0; i < P.size(); ++i) s[i] = (Pk[i] - P[i]) / steps[k];
          } else {
            rep.message = "step Jacobian: " + bk.message;
          }
        }
        if (!ok) {
          rep.status = DynamicStepReport::Status::Failed;
          break;
        }
        Kab = Kn, have_K = true, refreshed = true, last_refresh = level;
      }
      const Eigen::Vector3d dx = -(S + Kab).partialPivLu().solve(residual(x, F));
      rep.attitude_change =
          std::max({std::abs(dx[0]), std::abs(dx[1]) * slider.length, std::abs(dx[2]) * slider.width});
      dx_last = dx;
      if (rep.attitude_change <= opt.coupling_tolerance) {
        rep.status = DynamicStepReport::Status::Ok;
        break;
      }
      if (it + 1 >= opt.max_coupling_iterations) {
        rep.status = DynamicStepReport::Status::NotConverged;
        rep.message =
            fmt::format("coupling: the attitude still moved {:.3e} m after {} iterations (tolerance {:.1e})",
                        rep.attitude_change, it + 1, opt.coupling_tolerance);
        break;
      }
      x += dx;
      follow(dx);
    }
    if (rep.status != DynamicStepReport::Status::Failed) {
      // Accept the last update as well (accept_update): the attitude x + dx, whose structure equations hold
      // to second order, with the pressure, film and loads carried along linearly (pressure sensitivity and
      // step Jacobian; the film from the moments at x + dx), so that state and stored mass stay consistent to
      // O(dx^2). Otherwise the last solved attitude with its own pressure, which leaves (S + K) dx of
      // imbalance.
      if (opt.accept_update && have_K && dx_last.allFinite()) {
        x += dx_last;
        if (opt.pressure_sensitivity) follow(dx_last);
        fill_film(grid, slider, attitude_of(x), disk, t1, problem.film);
        if (extra && extra_settings.allows_contact)
          airbearing::clamp_film(problem.film, extra_settings.film_floor / kFilmScale);
        film_cell = problem.film.cell;
        const Eigen::Vector3d dF = -Kab * dx_last;
        F += dF;
        b.force += dF[0], b.moment_x -= dF[1], b.moment_y -= dF[2];
      }
      Eigen::Vector3d xa, xv;
      if (ext) {  // the structure takes the step under the accepted forces; x(F) = x to the coupling tolerance
        ext->commit(arr(F), opt.dt);
        x = vec(ext->displacement()), xv = vec(ext->velocity()), xa = vec(ext->acceleration());
      } else {
        kinematics(x, xa, xv);
      }
      q = x, v = xv, a = xa;
      euler_next = false;
      mass_nm1.swap(mass_n);
      mass_n.resize(P.size());
      for (std::size_t k = 0; k < P.size(); ++k) mass_n[k] = film_cell[k] * P[k];
      P_hist[2].swap(P_hist[1]);
      P_hist[1].swap(P_hist[0]);
      P_hist[0] = P;
      F_hist[2] = F_hist[1], F_hist[1] = F_hist[0], F_hist[0] = F;
      q_hist[2] = q_hist[1], q_hist[1] = q_hist[0], q_hist[0] = q;
      hist = std::min(hist + 1, 3);
      ++level;
      publish(t1, b, P_hist[0]);
      ++stats.steps;
      if (rep.status == DynamicStepReport::Status::NotConverged) ++stats.not_converged;
    }
    rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    rep.sweeps = sweeps;
    stats.sweeps += sweeps;
    stats.coupling_iterations += rep.coupling_iterations;
    stats.cycles += rep.cycles;
    stats.jacobian_solves += rep.jacobian_solves;
    stats.seconds += rep.seconds;
    return rep;
  }
};

DynamicSolver::DynamicSolver(const airbearing::GridGeometry& grid, const airbearing::SliderGeometry& slider,
                             const airbearing::DiskMotion& motion, const airbearing::GasParams& gas,
                             airbearing::FlowFactor flow, airbearing::ConvectionScheme scheme,
                             DynamicSuspensionParams suspension, DynamicOptions options)
    : impl_(std::make_unique<Impl>(grid, slider, motion, gas, std::move(flow), scheme, suspension,
                                   std::move(options))) {}
DynamicSolver::~DynamicSolver() = default;
DynamicSolver::DynamicSolver(DynamicSolver&&) noexcept = default;
DynamicSolver& DynamicSolver::operator=(DynamicSolver&&) noexcept = default;

void DynamicSolver::set_extra_loads(airbearing::ExtraLoadModel model,
                                    airbearing::ExtraLoadSettings settings) {
  if (!(settings.film_floor > 0) || !std::isfinite(settings.film_floor))
    throw ConfigError(
        fmt::format("ExtraLoadSettings.film_floor = {:g} m: must be finite and > 0", settings.film_floor));
  impl_->extra = std::move(model);
  impl_->extra_settings = settings;
}
void DynamicSolver::set_disk_height(DiskHeight height) {
  impl_->disk = std::move(height);
}
void DynamicSolver::set_base_acceleration(std::function<double(double)> acceleration) {
  if (acceleration && impl_->ext)
    throw ConfigError("set_base_acceleration: a shock on an external structure (set_structure) is not supported; "
                      "only the built-in spring-damper takes the base acceleration");
  impl_->base = std::move(acceleration);
}
void DynamicSolver::set_structure(StepStructure* structure) {
  if (structure && impl_->base)
    throw ConfigError("set_structure: a base acceleration is set; a shock on an external structure is not supported");
  impl_->ext = structure;
}
void DynamicSolver::set_time_step(double dt) {
  auto& m = *impl_;
  if (!(dt > 0) || !std::isfinite(dt))
    throw ConfigError(fmt::format("set_time_step: dt = {:g} s must be finite and > 0", dt));
  if (dt == m.opt.dt) return;
  m.opt.dt = dt;
  m.euler_next = true;  // BDF2 needs two equal steps behind it
  m.hist = 1;           // the predictor's extrapolation assumes equal steps too
  m.have_K = false;     // the step Jacobian holds the squeeze term sigma / dt
}

void DynamicSolver::start(const Attitude& attitude, std::array<double, 3> rates, double t0,
                          std::vector<double> P) {
  impl_->start(attitude, rates, t0, std::move(P));
}

airbearing::SteadyReport DynamicSolver::start_from_steady(const Attitude& guess, std::array<double, 3> rates,
                                                          const airbearing::SteadyOptions& steady,
                                                          double t0) {
  auto& m = *impl_;
  if (m.disk)  // the steady solver knows no disk height: the start would not be an equilibrium
    throw ConfigError(
        "start_from_steady: the steady solver has no disk height; start() from an attitude instead");
  airbearing::SteadySolver solver(m.grid, m.slider, m.motion, m.gas, m.flow, m.scheme);
  if (m.extra) solver.set_extra_loads(m.extra, m.extra_settings);
  auto rep = solver.solve(guess, m.susp.steady_load(), steady);
  if (!rep.converged()) throw NumericalError("start_from_steady: the steady solve failed: " + rep.message);
  m.start(rep.attitude, rates, t0, solver.last_pressure());
  return rep;
}

DynamicStepReport DynamicSolver::step() {
  return impl_->step();
}

DynamicStepReport DynamicSolver::run_until(
    double t_end, const std::function<bool(const DynamicState&, const DynamicStepReport&)>& observer) {
  DynamicStepReport rep;
  rep.status = DynamicStepReport::Status::Ok;
  // Steps whose end lies within a thousandth of a step beyond t_end count as reaching it (round-off of the
  // sum).
  while (impl_->st.time + 0.999 * impl_->opt.dt <= t_end) {
    rep = step();
    if (rep.status == DynamicStepReport::Status::Failed) break;
    if (observer && !observer(impl_->st, rep)) break;
  }
  return rep;
}

const DynamicState& DynamicSolver::state() const {
  return impl_->st;
}
const std::vector<double>& DynamicSolver::pressure() const {
  return impl_->P_hist[0];
}
const DynamicStatistics& DynamicSolver::statistics() const {
  return impl_->stats;
}
const DynamicSuspensionParams& DynamicSolver::suspension() const {
  return impl_->susp;
}
const DynamicOptions& DynamicSolver::options() const {
  return impl_->opt;
}
std::array<double, 9> DynamicSolver::step_jacobian() const {
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(3 * i + k)] = impl_->Kab(i, k);
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// Frequency-domain linearization

struct BearingLinearization::Impl {
  using Cplx = std::complex<double>;
  const airbearing::SliderGeometry& slider;
  airbearing::GasParams gas;
  DynamicSuspensionParams susp;
  double sigma = 0, z0 = 0;
  std::size_t n = 0;
  std::vector<unsigned char> fixed;
  std::vector<double> P0, H0, area;
  std::unique_ptr<ReynoldsProblem> problem0;
  std::unique_ptr<ReynoldsOperator> op0;
  Eigen::SparseMatrix<double> JP;
  std::array<std::vector<double>, 3> dRdq, dHdq;  // per generalized coordinate
  std::array<Eigen::Vector2d, 3> ddrag_dq;        // drag (normalized) change per unit q at fixed P
  Impl(const airbearing::SliderGeometry& s, const airbearing::GasParams& g, const DynamicSuspensionParams& sp)
      : slider(s), gas(g), susp(sp) {}

  // Normalized pressure integrals (total, first moments) of a pressure change: linear in dP.
  Eigen::Vector3d pressure_integrals(const std::vector<double>& dP) const {
    double mx = 0;
    for (double v : dP) mx = std::max(mx, std::abs(v));
    if (mx == 0) return Eigen::Vector3d::Zero();
    const double eps = 1e-3 / mx;
    std::vector<double> P = P0;
    for (std::size_t k = 0; k < n; ++k) P[k] += eps * dP[k];
    const auto f1 = airbearing::pressure_forces(*op0, P), f0 = airbearing::pressure_forces(*op0, P0);
    return Eigen::Vector3d(f1.total - f0.total, f1.first_x - f0.first_x, f1.first_y - f0.first_y) / eps;
  }
  Eigen::Vector2d drag_change(const std::vector<double>& dP) const {
    double mx = 0;
    for (double v : dP) mx = std::max(mx, std::abs(v));
    if (mx == 0 || z0 == 0) return Eigen::Vector2d::Zero();
    const double eps = 1e-6 / mx;
    std::vector<double> Pp = P0, Pm = P0;
    for (std::size_t k = 0; k < n; ++k) Pp[k] += eps * dP[k], Pm[k] -= eps * dP[k];
    const auto dp = airbearing::slider_drag(*op0, Pp), dm = airbearing::slider_drag(*op0, Pm);
    return Eigen::Vector2d(dp.x - dm.x, dp.y - dm.y) / (2 * eps);
  }
  // Generalized forces (SI) of a normalized pressure-integral and drag change.
  Eigen::Vector3d forces(const Eigen::Vector3d& pi, const Eigen::Vector2d& drag) const {
    const double L = slider.length, s = gas.pressure * L * L;
    const double W = pi[0] * s;
    const double Mx = (pi[1] - pi[0] * susp.x / L) * s * L, My = (pi[2] - pi[0] * susp.y / L) * s * L;
    const double dscale = gas.pressure * kFilmScale * L;
    return {W, -(Mx + z0 * drag[0] * dscale), -(My + z0 * drag[1] * dscale)};
  }
};

BearingLinearization::BearingLinearization(const airbearing::GridGeometry& grid,
                                           const airbearing::SliderGeometry& slider,
                                           const airbearing::DiskMotion& motion,
                                           const airbearing::GasParams& gas, airbearing::FlowFactor flow,
                                           airbearing::ConvectionScheme scheme,
                                           const DynamicSuspensionParams& suspension,
                                           const Attitude& attitude, std::vector<double> P0)
    : impl_(std::make_unique<Impl>(slider, gas, suspension)) {
  auto& m = *impl_;
  if (auto e = suspension.validate(); !e.empty()) throw ConfigError("linearization: suspension." + join(e));
  require_finite(attitude, "linearization");
  m.sigma = squeeze_seconds(slider, gas);
  m.z0 = suspension.pivot_height < 0 ? slider.thickness : suspension.pivot_height;
  const ReynoldsProblem base = base_problem(grid, slider, motion, gas, flow, scheme);
  m.problem0 = std::make_unique<ReynoldsProblem>(base);
  fill_film(grid, slider, attitude, {}, 0.0, m.problem0->film);
  m.op0 = std::make_unique<ReynoldsOperator>(*m.problem0, ReynoldsOperator::Borrow{});
  const auto& op = *m.op0;
  m.n = op.nx() * op.ny();
  airbearing::SolverOptions so;
  so.tolerance = 1e-12;
  so.max_iterations = 100;
  if (!P0.empty() && P0.size() != m.n)
    throw ConfigError(fmt::format("linearization: the pressure has {} values, the grid {}", P0.size(), m.n));
  const auto rep = airbearing::solve_reynolds(op, P0, so);
  if (!rep.converged())
    throw NumericalError("linearization: the steady Reynolds solve failed: " + rep.message);
  m.P0 = P0;
  m.H0 = m.problem0->film.cell;
  m.fixed.resize(m.n);
  m.area.resize(m.n);
  for (std::size_t j = 0; j < op.ny(); ++j)
    for (std::size_t i = 0; i < op.nx(); ++i) {
      const std::size_t k = i + op.nx() * j;
      m.fixed[k] = op.fixed(i, j) ? 1 : 0;
      m.area[k] = op.area(k);
    }
  std::vector<int> rows, cols;
  std::vector<double> vals;
  op.jacobian(m.P0, rows, cols, vals);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(vals.size());
  for (std::size_t k = 0; k < vals.size(); ++k) trip.emplace_back(rows[k], cols[k], vals[k]);
  m.JP.resize(static_cast<Eigen::Index>(m.n), static_cast<Eigen::Index>(m.n));
  m.JP.setFromTriplets(trip.begin(), trip.end());
  // Central differences in q of the residual at P0 and of the drag (the film is linear in q for the cell
  // means, cubic for face H^3: the central difference's error is eps^2 relative).
  const auto q0 = to_load_point(attitude, slider, suspension.x, suspension.y);
  const double hz = 1e-3 * kFilmScale;
  const double steps[3] = {hz, hz / slider.length, hz / slider.width};
  for (int k = 0; k < 3; ++k) {
    std::vector<double> R[2], H[2];
    airbearing::SliderDrag d[2];
    for (int side = 0; side < 2; ++side) {
      auto q = q0;
      q[static_cast<std::size_t>(k)] += side == 0 ? steps[k] : -steps[k];
      ReynoldsProblem p = base;
      fill_film(grid, slider, from_load_point(q, slider, suspension.x, suspension.y), {}, 0.0, p.film);
      ReynoldsOperator opk(p, ReynoldsOperator::Borrow{});
      opk.residual(m.P0, R[side]);
      H[side] = p.film.cell;
      d[side] = airbearing::slider_drag(opk, m.P0);
    }
    auto& r = m.dRdq[static_cast<std::size_t>(k)];
    auto& h = m.dHdq[static_cast<std::size_t>(k)];
    r.resize(m.n), h.resize(m.n);
    for (std::size_t i = 0; i < m.n; ++i) {
      r[i] = m.fixed[i] ? 0.0 : (R[0][i] - R[1][i]) / (2 * steps[k]);
      h[i] = (H[0][i] - H[1][i]) / (2 * steps[k]);
    }
    m.ddrag_dq[static_cast<std::size_t>(k)] =
        Eigen::Vector2d(d[0].x - d[1].x, d[0].y - d[1].y) / (2 * steps[k]);
  }
}
BearingLinearization::~BearingLinearization() = default;

std::array<std::array<std::complex<double>, 3>, 3> BearingLinearization::dynamic_stiffness(
    std::complex<double> s) const {
  using Cplx = std::complex<double>;
  const auto& m = *impl_;
  Eigen::SparseMatrix<Cplx> A = m.JP.cast<Cplx>();
  for (std::size_t k = 0; k < m.n; ++k)
    if (!m.fixed[k]) {
      const auto i = static_cast<Eigen::Index>(k);
      A.coeffRef(i, i) += s * m.sigma * m.area[k] * m.H0[k];
    }
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<Cplx>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw NumericalError("linearization: the complex factorization failed at s = " +
                         fmt::format("{:g}{:+g}i", s.real(), s.imag()));
  std::array<std::array<Cplx, 3>, 3> K{};
  for (int k = 0; k < 3; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    Eigen::VectorXcd b(static_cast<Eigen::Index>(m.n));
    for (std::size_t i = 0; i < m.n; ++i)
      b[static_cast<Eigen::Index>(i)] =
          m.fixed[i] ? Cplx(0) : -(m.dRdq[ku][i] + s * m.sigma * m.area[i] * m.P0[i] * m.dHdq[ku][i]);
    const Eigen::VectorXcd dP = lu.solve(b);
    std::vector<double> re(m.n), im(m.n);
    for (std::size_t i = 0; i < m.n; ++i)
      re[i] = dP[static_cast<Eigen::Index>(i)].real(), im[i] = dP[static_cast<Eigen::Index>(i)].imag();
    const Eigen::Vector3d fr = m.forces(m.pressure_integrals(re), m.drag_change(re) + m.ddrag_dq[ku]);
    const Eigen::Vector3d fi = m.forces(m.pressure_integrals(im), m.drag_change(im));
    for (int r = 0; r < 3; ++r) K[static_cast<std::size_t>(r)][ku] = -Cplx(fr[r], fi[r]);
  }
  return K;
}

std::array<std::array<std::complex<double>, 3>, 3> airbearing_dynamic_stiffness(
    const BearingLinearization& lin, double omega) {
  return lin.dynamic_stiffness(std::complex<double>(0.0, omega));
}

std::vector<PredictedMode> predict_modes(const BearingLinearization& lin, const DynamicSuspensionParams& sp,
                                         double tolerance, int max_iterations) {
  using Cplx = std::complex<double>;
  // Companion form in mass-normalized coordinates y = M^(1/2) q, which puts all three DOFs on the scale
  // omega^2.
  const Eigen::Vector3d mass(sp.mass, sp.pitch_inertia, sp.roll_inertia);
  const Eigen::Vector3d damp(sp.vertical_damping, sp.pitch_damping, sp.roll_damping);
  const Eigen::Vector3d stiff(sp.vertical_stiffness, sp.pitch_stiffness, sp.roll_stiffness);
  // Companion form in the mass-normalized coordinates y = M^(1/2) q and w = y' / w0, w0 the largest static
  // frequency: every entry is then of the order of the eigenvalues (with y' itself the matrix mixed 1 and
  // w0^2, and the eigenvalues came out with 1e-5 of noise).
  const auto K0 = lin.dynamic_stiffness(0.0);
  double w0 = 0;
  for (int i = 0; i < 3; ++i)
    w0 = std::max(
        w0,
        std::sqrt(std::abs(stiff[i] + K0[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)].real()) /
                  mass[i]));
  if (!(w0 > 0)) w0 = 1.0;
  auto roots = [&](Cplx s) {
    const auto Kab = lin.dynamic_stiffness(s);
    Eigen::Matrix<Cplx, 6, 6> A = Eigen::Matrix<Cplx, 6, 6>::Zero();
    for (int i = 0; i < 3; ++i) {
      A(i, 3 + i) = w0;
      for (int k = 0; k < 3; ++k) {
        const Cplx kk =
            (i == k ? stiff[i] : 0.0) + Kab[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
        A(3 + i, k) = -kk / (std::sqrt(mass[i] * mass[k]) * w0);
      }
      A(3 + i, 3 + i) = -damp[i] / mass[i];
    }
    Eigen::ComplexEigenSolver<Eigen::Matrix<Cplx, 6, 6>> es(A);
    return std::pair{es.eigenvalues(), es.eigenvectors()};
  };
  // K(s) changes strongly between s = 0 and the modes' frequencies (tfc3's roll stiffness by half), so the
  // modes of K(0) are poor starts: every root with Im s >= 0 of K(0) and of K at each of those roots seeds a
  // fixed-point iteration (s <- the root of K(s) nearest to s); the distinct fixed points are the modes.
  std::vector<Cplx> seeds;
  {
    const auto ev0 = roots(0.0).first;
    for (int r = 0; r < 6; ++r)
      if (ev0[r].imag() >= 0) {
        seeds.push_back(ev0[r]);
        const auto ev1 = roots(ev0[r]).first;
        for (int c = 0; c < 6; ++c)
          if (ev1[c].imag() >= 0) seeds.push_back(ev1[c]);
      }
  }
  std::vector<PredictedMode> out;
  for (Cplx s : seeds) {
    PredictedMode pm;
    Eigen::Matrix<Cplx, 6, 1> vec = Eigen::Matrix<Cplx, 6, 1>::Zero();
    for (int it = 0; it < max_iterations; ++it) {
      const auto [ev, vecs] = roots(s);
      int best = 0;
      for (int c = 1; c < 6; ++c)
        if (std::abs(ev[c] - s) < std::abs(ev[best] - s)) best = c;
      const Cplx next = ev[best];
      vec = vecs.col(best);
      ++pm.iterations;
      const bool done = std::abs(next - s) <= tolerance * std::abs(next);
      s = next;
      if (done) {
        pm.converged = true;
        break;
      }
    }
    if (!pm.converged) continue;
    bool known = false;
    for (const auto& o : out) known = known || std::abs(o.s - s) <= 1e-6 * std::abs(s);
    if (known) continue;
    pm.s = s;
    pm.frequency = s.imag() / (2 * 3.14159265358979323846);
    pm.damping_ratio = -s.real() / std::abs(s);
    const double norm = vec.head<3>().norm();  // q = M^(-1/2) y, scaled to q^H M q = 1
    for (int i = 0; i < 3; ++i) pm.shape[static_cast<std::size_t>(i)] = vec[i] / (std::sqrt(mass[i]) * norm);
    out.push_back(pm);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.frequency < b.frequency; });
  return out;
}

}  // namespace hdi::simulation
