// Benchmark: sweep throughput. 100 tfc3 runs (radius 15-31 mm with a linear skew profile, the case's 193 x 193
// adaptive grid and stiffness, no pressure files) one at a time and with the local executor's pool (a worker per
// core), in runs per minute; checks that both give the same table.
//   bench_sweep [--runs N] [--grid N] [--workers W] [--serial-runs M] [--threads T]
// MPI scaling: benchmarks/bench_sweep_mpi.sh (mpirun -n 1, 2, ... on the same sweep).
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "bench_args.hpp"
#include "hdi/simulation/sweep.hpp"

namespace fs = std::filesystem;
using namespace hdi::simulation;

namespace {
constexpr const char* usage =
    "usage: bench_sweep [--runs N] [--grid N] [--workers W] [--serial-runs M] [--threads T]\n"
    "  N runs of tfc3 (default 100) on an N x N adaptive grid (default 193, the case's); W workers of the pool\n"
    "  (default: the cores / T); M runs timed one at a time (default: all N); T Reynolds threads per run (default 1)\n";

struct Timing {
  double seconds = 0;
  int runs = 0;
};

Timing time_sweep(const SweepPlan& plan, const fs::path& out, int workers, int first_runs) {
  SweepPlan p = plan;
  if (first_runs > 0 && static_cast<std::size_t>(first_runs) < p.runs.size()) p.runs.resize(static_cast<std::size_t>(first_runs));
  fs::remove_all(out);
  SweepRunOptions o;
  o.out = out.string();
  o.workers = workers;
  const auto t0 = std::chrono::steady_clock::now();
  const auto sum = run_sweep(p, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {s, sum.ran};
}

int bench_main(int argc, char** argv) {
  int runs = 100, grid = 193, workers = 0, serial_runs = 0, threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--runs") {
      runs = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 1));
    } else if (a == "--grid") {
      grid = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 17));
    } else if (a == "--workers") {
      workers = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 1));
    } else if (a == "--serial-runs") {
      serial_runs = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 1));
    } else if (a == "--threads") {
      threads = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, 1));
    } else {
      bench::no_unknown_option(a);
      throw bench::UsageError(fmt::format("unexpected argument \"{}\"", a));
    }
  }
  const fs::path dir = fs::temp_directory_path() / fmt::format("hdisim_bench_sweep_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path sweep = dir / "sweep.toml";
  std::ofstream(sweep) << fmt::format(R"([sweep]
base = "{}/examples/tfc3/case.toml"
threads_per_run = {}
[set]
"grid.x.nodes" = {}
"grid.y.nodes" = {}
"solution.save_pressure" = false
[[vary]]
radius = {{ from = "15 mm", to = "31 mm", count = {} }}
skew = {{ from = "-7.6 deg", to = "10.8 deg", count = {} }}
)",
                                      HDI_SOURCE_DIR, threads, grid, grid, runs, runs);
  const SweepPlan plan = read_sweep(sweep.string());
  const int pool = workers > 0 ? workers : std::max(1, available_cores() / threads);
  fmt::print("bench_sweep: {} tfc3 runs at {} x {} (adaptive, stiffness), {} Reynolds thread(s) per run, {} core(s)\n",
             runs, grid, grid, threads, available_cores());

  const Timing one = time_sweep(plan, dir / "serial", 1, serial_runs);
  fmt::print("one at a time : {:4d} runs in {:7.1f} s  {:6.1f} runs/min  ({:.2f} s per run)\n", one.runs, one.seconds,
             60.0 * one.runs / one.seconds, one.seconds / one.runs);
  const Timing par = time_sweep(plan, dir / "pool", pool, 0);
  fmt::print("local pool    : {:4d} runs in {:7.1f} s  {:6.1f} runs/min  ({} workers, speed-up {:.2f})\n", par.runs,
             par.seconds, 60.0 * par.runs / par.seconds, pool,
             (60.0 * par.runs / par.seconds) / (60.0 * one.runs / one.seconds));
  // the same rows: the serial runs' table against the pool's first rows
  const auto a = collect_sweep(plan, (dir / "serial").string()), b = collect_sweep(plan, (dir / "pool").string());
  bool same = true;
  for (std::size_t i = 0; i < a.rows.size() && i < b.rows.size(); ++i) {
    SweepTable ta, tb;
    ta.rows = {a.rows[i]}, tb.rows = {b.rows[i]};
    same = same && ta.csv(false) == tb.csv(false);
  }
  fmt::print("same rows one at a time and in the pool: {}\n", same ? "yes" : "NO");
  fs::remove_all(dir);
  return same ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) { return bench::run(argc, argv, usage, [&] { return bench_main(argc, argv); }); }
