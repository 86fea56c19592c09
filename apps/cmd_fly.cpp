// hdi fly: solve a case (a CML folder with rail.dat + run.dat, a run.dat, or a TOML case) and write its results.
#include <fmt/core.h>

#include <chrono>
#include <cmath>

#include "commands.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/fly_job.hpp"

namespace hdi::app {

Action add_fly_command(CLI::App& app) {
  auto opt = std::make_shared<simulation::FlyJobOptions>();
  auto att = std::make_shared<std::vector<double>>();
  auto direct = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand(
      "fly",
      "Solve the air bearing of a case (a CML folder with rail.dat + run.dat, a run.dat, or a TOML case, see hdi\n"
      "convert): the flying attitude that carries the load (isolv = 1) or the pressure at a fixed attitude (isolv 0)\n"
      "for every radius/rpm/altitude run and sensitivity case, on the grid adapted to each run (iadpt = 1), and\n"
      "write result.dat, result.csv, result.json, x.dat, y.dat, geom.dat, a picture pressNN.svg per run (and\n"
      "pressNN.dat, cprssNN.dat, imfNN.dat, mflowNN.dat with isave = 1; CShear/PShear files with output_shear = 1)\n"
      "there. Asperity contact (icmodel) and intermolecular forces (use_imf) of run.dat's Partial Contact section\n"
      "enter the load balance. Exit status: 0 all runs converged, 1 input error, 2 command-line error, 4 a run failed,\n"
      "5 out of memory, 130 interrupted (Ctrl-C; the finished runs are kept, the files say where it stopped).\n"
      "Run in the folder (like the reference solver) or give it.\n"
      "Examples: hdi fly examples/tfc3 --out out/fly\n"
      "          hdi fly examples/tfc3/case.toml --out out/toml\n"
      "          hdi fly examples/tfc3 --fixed-attitude --attitude 6.8718 117.281 -2.175 --out out/fixed");
  cmd->add_option("case", opt->folder, "case folder holding rail.dat and run.dat, a run.dat, or a .toml case")
      ->capture_default_str();
  cmd->add_option("-o,--out", opt->output_dir, "folder for the outputs (default: the case folder)");
  cmd->add_option("--rail", opt->rail_path, "rail.dat to use instead of <folder>/rail.dat");
  cmd->add_option("--run", opt->run_path, "run.dat or .toml case to use instead of <folder>/run.dat (the rail stays <folder>/rail.dat "
                  "unless --rail or the TOML case names another)");
  cmd->add_option("--adapt-passes", opt->adapt_passes,
                  "with run.dat iadpt = 1: grid adaptations per run after the first solve (0: keep the initial grid)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10));
  cmd->add_option("--accuracy", opt->accuracy,
                  "fly-height runs: refine the grid (a node between every two) until the estimated discretization "
                  "error of hm, pitch and roll is at most this fraction of hm and of the pitch (e.g. 0.005)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--accuracy-max-nodes", opt->accuracy_max_nodes,
                  "the largest grid side --accuracy refines to (default 2049)")
      ->check(CLI::Range(17, 100000));
  cmd->add_flag("--fixed-attitude", opt->force_fixed_attitude, "solve at the attitude even if run.dat says isolv != 0");
  cmd->add_flag("--fly-height", opt->fly_height, "solve for the flying attitude even if run.dat says isolv != 1");
  cmd->add_option("--attitude", *att, "attitude instead of run.dat's: hm [nm] pitch [urad] roll [urad]")
      ->expected(3)
      ->check(number_check([](double v) { return std::abs(v) < 1e6; },
                           "three finite numbers (hm nm, pitch urad, roll urad)", "finite"));
  cmd->add_flag("--vtk", opt->vtk,
                "also write fieldsNN.vtr per run for ParaView (pressure, spacing, recess, shear, contact and "
                "intermolecular pressure at the nodes, SI) and fields.pvd listing them");
  cmd->add_flag("--direct", *direct, "use Newton with the sparse direct solver instead of multigrid");
  auto* tol = cmd->add_option("--tolerance", opt->solver.tolerance,
                               "relative residual of the Reynolds solve (default: run.dat's akmax)")
                  ->check(number_check([](double v) { return v > 0 && v < 1; }, "a relative residual in (0, 1)",
                                       "in (0, 1)"));
  return [opt, att, direct, tol]() {
    if (tol->count() > 0) opt->tolerance_from_run = false;
    if (att->size() == 3) {
      opt->override_attitude = true;
      opt->attitude = {(*att)[0] * 1e-9, (*att)[1] * 1e-6, (*att)[2] * 1e-6};
    }
    if (*direct) opt->solver.method = airbearing::SolverOptions::Method::Direct;
    // A job of several runs says on stderr as it goes which one is done (its row is in result.dat by then).
    opt->on_run = [last = std::chrono::steady_clock::now()](const simulation::FlyCaseResult& c, int runs) mutable {
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - last).count();
      last = now;
      if (runs > 1)
        fmt::print(stderr, "hdi: run {} of {} done: {} ({:.2f} s)\n", c.index, runs,
                   c.ok ? fmt::format("hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad", c.attitude.hm * 1e9,
                                      c.attitude.pitch * 1e6, c.attitude.roll * 1e6)
                        : c.status,
                   wall);
    };
    opt->on_warning = [](const std::string& w) { fmt::print(stderr, "hdi: warning: {}\n", w); };
    core::install_interrupt_handlers();  // Ctrl-C stops between V-cycles and says where (a second one at once)
    opt->command_line = command_line();
    auto result = simulation::run_fly_job(*opt);
    fmt::print("{}", result.report());
    if (core::interrupt_requested()) {  // a signal after the last poll: the job finished, and then stops
      fmt::print(stderr, "hdi: {} after the job's last run: every result is written\n",
                 core::Interrupted(core::interrupt_signal()).what());
      core::end_by_signal(core::interrupt_signal());
    }
    for (const auto& c : result.cases)
      if (!c.ok) return 4;  // a failed run: the rows say why
    return 0;
  };
}

}  // namespace hdi::app
