// hdi shock: a dynamic flying case under a base acceleration of the drive, with the FE spinning disk coupled to the
// film (the Shock Menu and Disk Modeling sections of a DynLULS.def).
#include <fmt/core.h>

#include <chrono>
#include <memory>

#include "commands.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/shock_job.hpp"

namespace hdi::app {

Action add_shock_command(CLI::App& app) {
  auto opt = std::make_shared<simulation::ShockJobOptions>();
  auto* cmd = app.add_subcommand(
      "shock",
      "Run a shock case: the dynamic flying case of the folder (rail.dat + dynamics.def, spring-damper suspension,\n"
      "as hdi dynamic) under the drive's base acceleration of the Shock Menu of a DynLULS.def in CML Air 8.01's\n"
      "layout (shmod 1-5, sttime, pulsewid, magnitude in G, tconst; shock_data.dat for 5), with the FE spinning disk\n"
      "of its Disk Modeling section (disk_opt 1; ri ro th, E nu den, rad_elem ang_elem, Newmark, Rayleigh) coupled\n"
      "both ways, or a rigid disk (disk_opt 0). Writes the files of hdi dynamic and shock.dat (5.1's columns: time,\n"
      "acceleration [G], disk z [mm], disk roll and pitch [rad] under the slider), shock.csv (SI) and shock.json\n"
      "(peak spacing loss, minimum clearance and when, lift-off and strike); with data_opt 1 the whole disk at every\n"
      "output step, disk_history/disk_NNNNNNN.vtk and disk.vtk.series for ParaView. Not yet: FE / modal suspensions,\n"
      "contact, disk-ramp contact (ramp_opt), restart.\n"
      "Example: hdi shock examples/tfc3-shock --grid 49 --end-time 2e-4 --out out/shock");
  cmd->add_option("case", opt->dynamic.case_path, "case folder holding dynamics.def, rail.dat and DynLULS.def")
      ->capture_default_str();
  cmd->add_option("--shock-file", opt->shock_file, "the DynLULS.def with the sections (default: the case folder's)");
  cmd->add_option("-o,--out", opt->dynamic.output_dir, "folder for the outputs (default: the case folder)");
  cmd->add_option("--grid", opt->dynamic.grid_nodes, "a uniform N x N grid instead of the case's (no adaptation)")
      ->check(CLI::Range(5, 100000));
  cmd->add_option("--dt", opt->dynamic.time_step, "time step [s] instead of the case's dt")
      ->check(number_check([](double v) { return v > 0 && v < 1; }, "a time step in (0, 1) s", "in (0, 1)"));
  cmd->add_option("--end-time", opt->dynamic.end_time, "end time [s] instead of the case's tf")
      ->check(number_check([](double v) { return v > 0 && v < 1e3; }, "an end time in (0, 1000) s", "> 0"));
  cmd->add_flag("--from-steady", opt->dynamic.from_steady, "start at the steady attitude (with the case's rates)");
  cmd->add_option("--output-every", opt->dynamic.output_every, "a history row every N steps (default 1)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--threads", opt->dynamic.threads, "Reynolds solve threads (0: OpenMP's default)")
      ->check(CLI::Range(0, 1024));
  return [opt]() {
    opt->dynamic.on_progress = [last = std::chrono::steady_clock::time_point{}](
                                   const simulation::DynamicProgress& p) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (p.step != p.steps && now - last < std::chrono::seconds(2)) return;
      last = now;
      fmt::print(stderr, "hdi: t = {:.4f} of {:.4f} ms, step {} of {}, {:.1f} steps/s, ETA {:.0f} s, hm {:.4f} nm\n",
                 p.time * 1e3, p.end_time * 1e3, p.step, p.steps, p.steps_per_second, p.eta_seconds,
                 p.state ? p.state->attitude.hm * 1e9 : 0.0);
    };
    opt->dynamic.on_warning = [](const std::string& w) { fmt::print(stderr, "hdi: warning: {}\n", w); };
    opt->dynamic.command_line = command_line();
    core::install_interrupt_handlers();
    auto result = simulation::run_shock_job(*opt);
    fmt::print("{}", result.report());
    if (core::interrupt_requested()) core::end_by_signal(core::interrupt_signal());
    return result.ok() ? 0 : 4;
  };
}

}  // namespace hdi::app
