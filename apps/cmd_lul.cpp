// hdi lul: run a load / unload case of the L/UL simulator 421.40 (a folder with rail.dat + dynamics.def, or the
// dynamics.def) and write its history as it goes.
#include <fmt/core.h>

#include <chrono>
#include <memory>

#include "commands.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/lul_job.hpp"

namespace hdi::app {

Action add_lul_command(CLI::App& app) {
  auto opt = std::make_shared<simulation::LulJobOptions>();
  auto* cmd = app.add_subcommand(
      "lul",
      "Run a load / unload case of the CML L/UL simulator 421.40 (a folder with rail.dat + dynamics.def holding the\n"
      "Dynamic Load/Unload section, or the dynamics.def): the 4-DOF multi-state suspension (tab z, slider z, pitch,\n"
      "roll; the State_i blocks) with its tab on a ramp moving at AccL/UL then v, coupled to the transient air\n"
      "bearing. Unload (L/UL = 2) starts from the steady flying state (PSA / RSA) and stops when the clearance\n"
      "passes --clear-height; load (L/UL = 1) starts parked at hm and stops --settle-time after the tab left the\n"
      "ramp; both stop at tf at the latest. Writes nload.dat (421.40's 13 columns), lduldpair.out, fhhist.dat,\n"
      "hpoint.dat, load.dat, pressN.dat / preshN.dat (OutPr5 = 1), x.dat, y.dat, lul.csv (SI), lul.json and\n"
      "lul_summary.csv (lift-off, suction peak, ramp force peak, minimum clearance, contact), flushed row by row.\n"
      "Exit status: 0 done, 1 input error, 2 command-line error, 4 a step failed, 130 / 143 interrupted.\n"
      "Examples: hdi lul examples/tfc3-lul --grid 34 --out out/lul\n"
      "          hdi lul examples/tfc3-lul --dt 2e-7 --output-every 10 --out out/lul");
  cmd->add_option("case", opt->case_path, "case folder holding dynamics.def and rail.dat, or a dynamics.def")
      ->capture_default_str();
  cmd->add_option("-o,--out", opt->output_dir, "folder for the outputs (default: the case folder)");
  cmd->add_option("--grid", opt->grid_nodes, "a uniform N x N grid instead of the case's (no adaptation)")
      ->check(CLI::Range(5, 100000));
  cmd->add_option("--dt", opt->time_step, "time step [s] instead of the case's dt")
      ->check(number_check([](double v) { return v > 0 && v < 1; }, "a time step in (0, 1) s", "in (0, 1)"));
  cmd->add_option("--end-time", opt->end_time, "end time [s] instead of the case's tf")
      ->check(number_check([](double v) { return v > 0 && v < 1e3; }, "an end time in (0, 1000) s", "> 0"));
  cmd->add_option("--clear-height", opt->clear_height, "unload cleared above this clearance [m] (default 5e-6)")
      ->check(number_check([](double v) { return v > 0 && v < 1e-2; }, "a height in (0, 1 cm)", "> 0"));
  cmd->add_option("--settle-time", opt->settle_time, "load settled this long after the tab left the ramp [s]")
      ->check(number_check([](double v) { return v >= 0 && v < 1; }, "a time in [0, 1) s", ">= 0"));
  cmd->add_option("--output-every", opt->output_every, "a history row every N steps (default 1)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--threads", opt->threads, "Reynolds solve threads (0: OpenMP's default)")->check(CLI::Range(0, 1024));
  return [opt]() {
    opt->on_progress = [last = std::chrono::steady_clock::time_point{}](const simulation::DynamicProgress& p) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(2)) return;
      last = now;
      fmt::print(stderr, "hdi: t = {:.5f} of {:.4f} ms, step {}, {:.1f} steps/s, hm {:.4f} nm\n", p.time * 1e3,
                 p.end_time * 1e3, p.step, p.steps_per_second, p.state ? p.state->attitude.hm * 1e9 : 0.0);
    };
    opt->on_warning = [](const std::string& w) { fmt::print(stderr, "hdi: warning: {}\n", w); };
    core::install_interrupt_handlers();
    opt->command_line = command_line();
    auto result = simulation::run_lul_job(*opt);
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
