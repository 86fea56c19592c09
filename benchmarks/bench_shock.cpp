// Benchmark: hdi shock on examples/tfc3-shock (tfc3, 100 G half-sine, the FE disk of 10 x 36 elements) on a
// uniform N x N grid for a number of 0.1 us steps, with the FE disk and with a rigid disk: wall seconds per
// simulated millisecond (issue 22: the reference takes about 740 s per simulated ms at 194^2).
//   bench_shock [grid] [steps]     (default: 194 200)
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_args.hpp"
#include "hdi/simulation/shock_job.hpp"

namespace fs = std::filesystem;
using namespace hdi::simulation;

namespace {
int bench_main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) bench::no_unknown_option(argv[i]);
  if (argc > 3) throw bench::UsageError("expected at most two arguments");
  const auto n = argc > 1 ? static_cast<std::size_t>(bench::to_integer(argv[1], "grid", 5)) : 194;
  const long steps = argc > 2 ? bench::to_integer(argv[2], "steps", 1) : 200;
  const fs::path src = fs::path(HDI_SOURCE_DIR) / "examples" / "tfc3-shock";
  const fs::path work = fs::temp_directory_path() / fmt::format("hdisim_bench_shock_{}", n);
  fmt::print("tfc3-shock on {0} x {0}, {1} steps of 0.1 us (the pulse starts at 20 us)\n", n, steps);
  for (int disk = 1; disk >= 0; --disk) {
    const fs::path dir = work / (disk ? "fe" : "rigid");
    fs::create_directories(dir);
    for (const char* f : {"rail.dat", "dynamics.def"}) fs::copy_file(src / f, dir / f, fs::copy_options::overwrite_existing);
    std::ifstream in(src / "DynLULS.def");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    if (!disk) {
      const std::string on = "1          0          0";
      text.replace(text.find(on), on.size(), "0          0          0");
    }
    std::ofstream(dir / "DynLULS.def") << text;
    ShockJobOptions opt;
    opt.dynamic.case_path = dir.string();
    opt.dynamic.output_dir = (dir / "out").string();
    opt.dynamic.grid_nodes = n;
    opt.dynamic.end_time = static_cast<double>(steps) * 1e-7;
    opt.dynamic.from_steady = true;
    opt.dynamic.threads = 1;
    const ShockJobResult r = run_shock_job(opt);
    const double per_ms = r.dynamic.wall_seconds / (static_cast<double>(r.dynamic.steps) * 1e-7 * 1e3);
    fmt::print("{:12s} {}: {} steps in {:.2f} s ({:.2f} ms per step): {:.1f} s per simulated ms; peak disk z {:.3g} nm\n",
               disk ? "FE disk" : "rigid disk", to_string(r.dynamic.status), r.dynamic.steps, r.dynamic.wall_seconds,
               1e3 * r.dynamic.wall_seconds / static_cast<double>(r.dynamic.steps), per_ms,
               r.summary.max_disk_displacement * 1e9);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return bench::run(argc, argv, "usage: bench_shock [grid] [steps]     (default: 194 200)\n",
                    [&] { return bench_main(argc, argv); });
}
