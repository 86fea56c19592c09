// Benchmark: the FE disk (CML Air's sample disk: ri 10.01 mm, ro 32.5 mm, 0.635 mm aluminium) on a mesh series:
// assembly, the lowest 24 modes at rest and at 7200 rpm, the critical speed of 3 nodal diameters, and the cost
// of a Newmark step with a slider load and a sampled point.
//   bench_fe_disk [steps]     (default: 2000)
#include <fmt/core.h>

#include <chrono>
#include <numbers>
#include <vector>

#include "bench_args.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/fe_disk.hpp"

using namespace hdi::disk;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int bench_main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) bench::no_unknown_option(argv[i]);
  if (argc > 2) throw bench::UsageError("expected at most one argument");
  const int steps = argc > 1 ? static_cast<int>(bench::to_integer(argv[1], "steps", 1)) : 2000;
  const double speed = 7200 * hdi::units::rpm;
  fmt::print("mesh      dofs  assemble[s]  modes[s]  f(n,0) at rest [Hz] n = 0..5                      "
             "crit n=3 [rpm]  step[ms]\n");
  struct Mesh {
    int nr, nt;
  };
  for (Mesh m : {Mesh{4, 24}, Mesh{6, 30}, Mesh{10, 36}, Mesh{12, 72}, Mesh{20, 120}}) {
    FeDiskParams p;
    p.radial_elements = m.nr, p.angular_elements = m.nt, p.angular_speed = speed;
    p.rayleigh_alpha = 25, p.rayleigh_beta = 1e-7;
    auto t0 = std::chrono::steady_clock::now();
    FeDisk disk(p);
    const double t_asm = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const DiskModalResult rest = disk.modes(24, 0.0);
    const double t_modes = seconds_since(t0);
    std::vector<double> f(6, -1.0);
    for (const DiskMode& md : rest.modes)
      if (md.nodal_circles == 0 && md.nodal_diameters <= 5 && f[md.nodal_diameters] < 0)
        f[md.nodal_diameters] = md.frequency;
    const double crit = disk.critical_speed(3) / hdi::units::rpm;
    // Newmark: a slider load of 25 mN at r = 22 mm, sampled under the slider each step
    disk.set_state(0, Eigen::VectorXd::Zero(disk.dof_count()), Eigen::VectorXd::Zero(disk.dof_count()), {}, 0);
    double dt = 1e-6, sum = 0;
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      const double theta = -disk.rotation_angle() - speed * dt;  // the stationary slider at angle 0
      disk.step(dt, {DiskLoad{22e-3, theta, -25e-3}}, 100 * 9.80665);
      sum += disk.sample_stationary(22e-3, 0.0).w;
    }
    const double t_step = seconds_since(t0) / steps;
    fmt::print("{:3d}x{:<4d} {:6d}  {:10.4f}  {:8.3f}  {:9.3f} {:9.3f} {:9.3f} {:9.3f} {:9.3f} {:9.3f}  {:10.0f}  {:8.4f}\n",
               m.nr, m.nt, disk.dof_count(), t_asm, t_modes, f[0], f[1], f[2], f[3], f[4], f[5], crit,
               1e3 * t_step);
    if (sum == 12345.0) fmt::print(" ");  // keep the samples alive
  }
  fmt::print("Bessel characteristic equation (tests/test_fe_disk.cpp): 1037.34 1023.60 1235.98 2035.68 3368.02 "
             "5113.55 Hz\n");
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return bench::run(argc, argv, "usage: bench_fe_disk [steps]     (default: 2000)\n",
                    [&] { return bench_main(argc, argv); });
}
