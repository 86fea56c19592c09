// Benchmark: the 421.40 unload of the tfc3-lul example (hdi lul's job) during the unload.
//   bench_lul [--grid N] [--dt S] [--from S] [--time S] [--threads T]
// Defaults: a uniform 194^2 grid, dt 1e-7 s, 20 us simulated from the start of the unload (the steady state first,
// on the same grid; its cost is not counted), one thread. Prints the seconds per step and per simulated ms (wall and
// CPU), the steps, coupling iterations per step and the state at the end. The reference (the L/UL simulator
// 421.40, whose air bearing is CML Dyn 4.21's) takes about 700 s per simulated ms at 194^2 (bench_dynamic's
// figure of 4.21 on this machine).
#include <fmt/core.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "bench_args.hpp"
#include "hdi/simulation/lul_job.hpp"

namespace {
constexpr const char* usage =
    "usage: bench_lul [--grid N] [--dt S] [--time S] [--threads T]\n"
    "  N nodes a side of the uniform grid (default 194), S seconds (dt default 1e-7, simulated time default\n"
    "  2e-5), T Reynolds threads (default 1)\n";

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int bench_main(int argc, char** argv) {
  hdi::simulation::LulJobOptions o;
  o.case_path = std::string(HDI_SOURCE_DIR) + "/examples/tfc3-lul";
  o.grid_nodes = 194;
  o.time_step = 1e-7;
  o.end_time = 2e-5;
  o.threads = 1;
  o.output_every = 1000000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--grid")
      o.grid_nodes = static_cast<std::size_t>(bench::to_integer(bench::option_value(argc, argv, i), a, 9));
    else if (a == "--dt")
      o.time_step = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--time")
      o.end_time = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--threads")
      o.threads = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 0));
    else
      throw bench::UsageError("unknown argument " + a);
  }
  const auto out = std::filesystem::temp_directory_path() / fmt::format("bench_lul_{}", ::getpid());
  o.output_dir = out.string();
  double c_first = 0;
  bool first = true;
  o.on_progress = [&](const hdi::simulation::DynamicProgress&) {
    if (first) c_first = cpu_seconds(), first = false;  // from the end of the first step (set-up excluded)
  };
  const auto r = hdi::simulation::run_lul_job(o);
  const double cpu = cpu_seconds() - c_first;
  std::filesystem::remove_all(out);
  const double ms = r.time * 1e3;
  fmt::print("bench_lul: tfc3-lul unload, {} x {} uniform grid, dt {:g} s, {} steps to t = {:.4g} ms ({})\n", r.nx,
             r.ny, o.time_step, r.steps, ms, to_string(r.status));
  fmt::print("  wall {:.2f} s in the time loop: {:.1f} ms per step, {:.0f} s per simulated ms (reference ~700)\n",
             r.wall_seconds, 1e3 * r.wall_seconds / static_cast<double>(std::max(1L, r.steps)), r.wall_seconds / ms);
  fmt::print("  cpu {:.2f} s after the first step: {:.0f} s per simulated ms\n", cpu,
             cpu / std::max(1e-12, ms - o.time_step * 1e3));
  fmt::print("  coupling iterations per step {:.2f}, not converged {}\n",
             static_cast<double>(r.statistics.coupling_iterations) / static_cast<double>(std::max(1L, r.statistics.steps)),
             r.statistics.not_converged);
  fmt::print("  largest suction so far {1:.4f} g, the tab then at {0:.3f} um\n", r.summary.lift_off_tab * 1e6,
             r.summary.lift_off_force / 9.81e-3);
  return r.status == hdi::simulation::LulJobResult::Status::Completed ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) { return bench::run(argc, argv, usage, [&] { return bench_main(argc, argv); }); }
