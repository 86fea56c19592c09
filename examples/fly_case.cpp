// Example: solve a CML case folder through the hdi::simulation facade and print the flying attitude.
//   example_fly_case examples/tfc3 [output folder]
// Reads rail.dat and run.dat in the folder, finds the attitude that carries the load (run.dat isolv = 1), and
// writes result.dat, result.csv, result.json and the field files to the output folder.
#include <fmt/core.h>

#include <hdi/core/error.hpp>
#include <hdi/simulation/fly_job.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} case-folder [output-folder]\n", argv[0]);
    return 2;
  }
  hdi::simulation::FlyJobOptions options;
  options.folder = argv[1];
  options.output_dir = argc > 2 ? argv[2] : "example_fly_out";
  try {
    const auto result = hdi::simulation::run_fly_job(options);
    for (const auto& run : result.cases)
      fmt::print("run {}: {} hm {:.3f} nm, pitch {:.2f} urad, roll {:.2f} urad, load {:.3f} mN\n", run.index,
                 run.status, run.attitude.hm * 1e9, run.attitude.pitch * 1e6, run.attitude.roll * 1e6,
                 run.force * 1e3);
    return result.cases.empty() || !result.cases[0].ok ? 1 : 0;
  } catch (const hdi::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
