// hdi dynamic: run a dynamic flying case (a folder with rail.dat + dynamics.def, a dynamics.def, or a TOML dynamic
// case) and write its history as it goes.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/dynamic_job.hpp"

namespace hdi::app {

Action add_dynamic_command(CLI::App& app) {
  auto opt = std::make_shared<simulation::DynamicJobOptions>();
  auto* cmd = app.add_subcommand(
      "dynamic",
      "Run a dynamic flying case (a folder with rail.dat + dynamics.def of CML Dyn 4.21 or CML Air's 4.039, a\n"
      "dynamics.def, or a TOML dynamic case, see hdi convert): the slider on its spring-damper suspension (isusp 0)\n"
      "stepped from its initial attitude and rates (or the steady attitude, --from-steady) to tf with dt, on the\n"
      "case's grid (adapted by a first steady solve with iadpt = 1). Writes fhhist.dat, hpoint.dat, load.dat,\n"
      "x.dat, y.dat, geom.dat (4.21's columns and units), dynamic.csv (SI) and dynamic.json, row by row, flushed,\n"
      "and at the end p2.dat (the last pressure) and press01.svg.\n"
      "Inputs it cannot run yet (modal / FE suspension, topography, seek, speed profile, flutter, contact zones,\n"
      "shock) are refused naming their line. Exit status: 0 done, 1 input error, 2 command-line error, 4 a step\n"
      "failed, 130 / 143 interrupted (Ctrl-C / SIGTERM, between steps; the files hold every finished step).\n"
      "Examples: hdi dynamic examples/tfc3-dynamic --grid 49 --end-time 1e-5 --out out/dyn\n"
      "          hdi dynamic examples/tfc3-dynamic --checkpoint-every 100 --out out/dyn\n"
      "          hdi dynamic examples/tfc3-dynamic --restart out/dyn/checkpoint.txt --out out/dyn");
  cmd->add_option("case", opt->case_path, "case folder holding dynamics.def and rail.dat, a dynamics.def, or a .toml")
      ->capture_default_str();
  cmd->add_option("-o,--out", opt->output_dir, "folder for the outputs (default: the case folder)");
  cmd->add_option("--grid", opt->grid_nodes, "a uniform N x N grid instead of the case's (no adaptation)")
      ->check(CLI::Range(5, 100000));
  cmd->add_option("--dt", opt->time_step, "time step [s] instead of the case's dt")
      ->check(number_check([](double v) { return v > 0 && v < 1; }, "a time step in (0, 1) s", "in (0, 1)"));
  cmd->add_option("--end-time", opt->end_time, "end time [s] instead of the case's tf")
      ->check(number_check([](double v) { return v > 0 && v < 1e3; }, "an end time in (0, 1000) s", "> 0"));
  cmd->add_flag("--from-steady", opt->from_steady, "start at the steady attitude (with the case's rates)");
  cmd->add_option("--output-every", opt->output_every, "a history row every N steps (default 1)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--checkpoint-every", opt->checkpoint_every,
                  "write checkpoint.txt every N steps (--restart continues from it, see docs/formats.md)")
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--restart", opt->restart, "continue from a checkpoint.txt (same case and options)");
  cmd->add_option("--vtk", opt->vtk_every,
                  "write the fields for ParaView every N steps (vtk/dynamicNNNNNN.vtr: pressure, spacing; dynamic.pvd)")
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--threads", opt->threads, "Reynolds solve threads (0: OpenMP's default)")->check(CLI::Range(0, 1024));
  return [opt]() {
    // Progress on stderr at most every 2 s: simulated time, steps per second, the wall time still needed.
    opt->on_progress = [last = std::chrono::steady_clock::time_point{}](const simulation::DynamicProgress& p) mutable {
      if (p.start) return;  // the state before the first step
      const auto now = std::chrono::steady_clock::now();
      if (p.step != p.steps && now - last < std::chrono::seconds(2)) return;
      last = now;
      fmt::print(stderr, "hdi: t = {:.4f} of {:.4f} ms, step {} of {}, {:.1f} steps/s, ETA {:.0f} s, hm {:.4f} nm\n",
                 p.time * 1e3, p.end_time * 1e3, p.step, p.steps, p.steps_per_second, p.eta_seconds,
                 p.state ? p.state->attitude.hm * 1e9 : 0.0);
    };
    opt->on_warning = [](const std::string& w) { fmt::print(stderr, "hdi: warning: {}\n", w); };
    core::install_interrupt_handlers();  // Ctrl-C / SIGTERM stops between steps and says where
    opt->command_line = command_line();
    auto result = simulation::run_dynamic_job(*opt);
    fmt::print("{}", result.report());
    if (core::interrupt_requested()) {
      fmt::print(stderr, "hdi: {} after the last step: every result is written\n",
                 core::Interrupted(core::interrupt_signal()).what());
      core::end_by_signal(core::interrupt_signal());
    }
    return result.ok() ? 0 : 4;
  };
}

}  // namespace hdi::app
