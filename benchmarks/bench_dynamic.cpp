// Benchmark: dynamic flying of tfc3 (examples/tfc3 conditions) from the steady attitude with a small impulse.
//   bench_dynamic [--grid N] [--uniform] [--dt S] [--time S] [--euler] [--vz M/S] [--ref-factor R] [--tolerance E]
//                 [--coupling M] [--no-reference]
// Defaults: 193^2 adaptive (one adaptation, as hdi fly), FK slip, standard air 25 C, dt 1e-7 s, 20 us simulated,
// an impulse of vz = 1 mm/s at the load point. Prints ms per step, coupling iterations and V-cycles per step,
// seconds per simulated ms, peak memory, and the error of the run against a step-converged one (dt / R, R = 8
// by default, same grid, Reynolds residual 1e-10, coupling 1e-14 m): the largest differences of hm, pitch and roll
// over the common times.
// The reference (CML 4.21) takes 72 ms per step at this grid and dt on this machine, about 700 s per simulated ms.
#include <fmt/core.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/memory.hpp"
#include "hdi/simulation/dynamic_solver.hpp"

using namespace hdi::airbearing;
using hdi::simulation::DynamicOptions;
using hdi::simulation::DynamicSolver;
using hdi::simulation::DynamicSuspensionParams;

namespace {
constexpr const char* usage =
    "usage: bench_dynamic [--grid N] [--uniform] [--dt S] [--time S] [--euler] [--vz M/S] [--ref-factor R]\n"
    "                     [--tolerance E] [--coupling M] [--sweeps K] [--stall F] [--no-reference]\n"
    "  N nodes a side (default 193, adapted once as hdi fly does; --uniform: the uniform grid), S seconds (dt\n"
    "  default 1e-7, simulated time default 2e-5), --euler: backward Euler instead of BDF2, vz the impulse (default\n"
    "  1e-3 m/s), R the reference run's step divisor (default 8), E the Reynolds relative residual and M the\n"
    "  coupling tolerance in m (defaults: DynamicOptions'), K and F DynamicOptions::fine_sweeps and sweep_stall\n";

struct Sample {
  double t, hm, pitch, roll;
};

struct Run {
  std::vector<Sample> samples;
  double seconds = 0, cpu = 0;
  long steps = 0, iterations = 0, cycles = 0, sweeps = 0, jacobian_solves = 0, not_converged = 0;
  bool failed = false;
  std::string message;
};

// User + system time of the process [s] (the wall time of a loaded machine says little).
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Run run(const GridGeometry& gg, const SliderGeometry& g, const DiskMotion& motion, const DynamicSuspensionParams& sp,
        DynamicOptions opt, const Attitude& steady, const std::vector<double>& P0, double vz, double t_end) {
  DynamicSolver solver(gg, g, motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                       sp, opt);
  solver.start(steady, {vz, 0.0, 0.0}, 0.0, P0);
  Run r;
  auto rec = [&](const hdi::simulation::DynamicState& s) {
    r.samples.push_back({s.time, s.attitude.hm, s.attitude.pitch, s.attitude.roll});
  };
  rec(solver.state());
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  auto last = solver.run_until(t_end, [&](const auto& s, const auto&) {
    rec(s);
    return true;
  });
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = cpu_seconds() - c0;
  const auto& st = solver.statistics();
  r.steps = st.steps, r.iterations = st.coupling_iterations, r.cycles = st.cycles, r.sweeps = st.sweeps;
  r.jacobian_solves = st.jacobian_solves, r.not_converged = st.not_converged;
  r.failed = last.status == hdi::simulation::DynamicStepReport::Status::Failed;
  r.message = last.message;
  return r;
}

int bench_main(int argc, char** argv) {
  std::size_t n = 193;
  bool adaptive = true, reference = true;
  double dt = 1e-7, t_end = 2e-5, vz = 1e-3, tol = DynamicOptions{}.reynolds.tolerance,
         coupling = DynamicOptions{}.coupling_tolerance;
  int ref_factor = 8, sweeps = DynamicOptions{}.fine_sweeps;
  double stall = DynamicOptions{}.sweep_stall;
  auto scheme = TimeScheme::Bdf2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--grid") n = static_cast<std::size_t>(bench::to_integer(bench::option_value(argc, argv, i), a, 9));
    else if (a == "--uniform") adaptive = false;
    else if (a == "--dt") dt = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--time") t_end = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--euler") scheme = TimeScheme::BackwardEuler;
    else if (a == "--vz") vz = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--ref-factor") ref_factor = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 2));
    else if (a == "--tolerance") tol = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--coupling") coupling = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--no-reference") reference = false;
    else if (a == "--sweeps") sweeps = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a));
    else if (a == "--stall") stall = bench::to_number(bench::option_value(argc, argv, i), a);
    else throw bench::UsageError("unknown argument " + a);
  }
  const auto g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  SurfaceModel surface(g);
  const double pi = std::numbers::pi;
  const DiskMotion motion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, g.length / 2, g.width / 2};
  DynamicSuspensionParams sp;
  sp.preload = 0.8 * 9.80665e-3;
  sp.x = g.length / 2 + 63e-6, sp.y = g.width / 2;
  sp.pitch_torque = 0.32e-6;
  sp.vertical_stiffness = 19.4, sp.pitch_stiffness = 0, sp.roll_stiffness = 0;  // kz of the example suspension
  SteadyOptions steady;
  steady.load_tolerance = 1e-7;
  steady.reynolds.tolerance = 1e-10;
  AdaptiveSteadyOptions ao;
  ao.passes = adaptive ? 1 : 0;
  const hdi::core::Grid2D initial{hdi::core::make_uniform_grid(0, g.length, n), hdi::core::make_uniform_grid(0, g.width, n)};
  auto res = solve_steady_adaptive(surface, g, initial, motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko),
                                   ConvectionScheme::PowerLaw, {5e-9, 100e-6, 0.0}, sp.steady_load(), steady, ao);
  if (!res.report.converged()) {
    fmt::print(stderr, "bench_dynamic: the steady solve failed: {}\n", res.report.message);
    return 1;
  }
  const Attitude att = res.report.attitude;
  const std::vector<double> P0 = res.solver->last_pressure();
  DynamicOptions opt;
  opt.dt = dt;
  opt.film_scheme = scheme;
  opt.reynolds.tolerance = tol;
  opt.coupling_tolerance = coupling;
  opt.fine_sweeps = sweeps;
  opt.sweep_stall = stall;
  fmt::print("tfc3 dynamic, {}^2 {}, FK slip, {} dt {:g} s, {:g} us simulated, impulse vz {:g} m/s; Reynolds residual "
             "{:g}, coupling tolerance {:g} m\nsteady start: hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad\n",
             n, adaptive ? "adaptive" : "uniform", scheme == TimeScheme::Bdf2 ? "BDF2" : "backward Euler", dt,
             t_end * 1e6, vz, tol, coupling, att.hm * 1e9, att.pitch * 1e6, att.roll * 1e6);
  std::fflush(stdout);
  const Run r = run(*res.geometry, g, motion, sp, opt, att, P0, vz, t_end);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double steps = static_cast<double>(std::max(r.steps, 1L));
  fmt::print("{} steps in {:.3f} s ({:.3f} s CPU): {:.3f} ms/step, {:.2f} coupling iterations/step, {:.2f} V-cycles/step, "
             "{:.2f} sweep pairs/step, {} Jacobian solves, {} steps not converged; {:.1f} s per simulated ms; peak {:.0f} MB{}\n",
             r.steps, r.seconds, r.cpu, 1e3 * r.seconds / steps, static_cast<double>(r.iterations) / steps,
             static_cast<double>(r.cycles) / steps, static_cast<double>(r.sweeps) / steps, r.jacobian_solves, r.not_converged, r.seconds / (steps * dt) * 1e-3,
             static_cast<double>(u.ru_maxrss) / 1024.0, r.failed ? " FAILED: " + r.message : "");
  const auto& e = r.samples.back();
  double amp = 0;
  for (const auto& s : r.samples) amp = std::max(amp, std::abs(s.hm - att.hm));
  fmt::print("end: t {:.3f} us, hm {:.6f} nm, pitch {:.4f} urad, roll {:.4f} urad; largest |hm - steady| {:.4f} nm\n",
             e.t * 1e6, e.hm * 1e9, e.pitch * 1e6, e.roll * 1e6, amp * 1e9);
  std::fflush(stdout);
  if (!reference) return r.failed ? 1 : 0;
  opt.dt = dt / ref_factor;  // and solved tightly: the reference's own solver error must not enter the comparison
  opt.reynolds.tolerance = std::min(tol, 1e-10);
  opt.coupling_tolerance = std::min(coupling, 1e-14);
  opt.fine_sweeps = 0;
  const Run ref = run(*res.geometry, g, motion, sp, opt, att, P0, vz, t_end);
  double eh = 0, ep = 0, er = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const std::size_t kr = k * static_cast<std::size_t>(ref_factor);
    if (kr >= ref.samples.size()) break;
    eh = std::max(eh, std::abs(r.samples[k].hm - ref.samples[kr].hm));
    ep = std::max(ep, std::abs(r.samples[k].pitch - ref.samples[kr].pitch));
    er = std::max(er, std::abs(r.samples[k].roll - ref.samples[kr].roll));
  }
  fmt::print("reference dt {:g} s: {} steps in {:.1f} s ({:.1f} s CPU, {:.2f} iterations/step); error of the run: hm {:.3e} nm, pitch "
             "{:.3e} urad, roll {:.3e} urad (max over {} common times; hm error / largest excursion {:.2e})\n",
             opt.dt, ref.steps, ref.seconds, ref.cpu, static_cast<double>(ref.iterations) / static_cast<double>(std::max(ref.steps, 1L)), eh * 1e9,
             ep * 1e6, er * 1e6, r.samples.size(), amp > 0 ? eh / amp : 0.0);
  return r.failed || ref.failed ? 1 : 0;
}
}  // namespace

int main(int argc, char** argv) {
  hdi::core::prefer_passive_openmp_wait(argv);  // as the hdi tool does
  hdi::core::reuse_freed_memory();
  return bench::run(argc, argv, usage, [&] { return bench_main(argc, argv); });
}
