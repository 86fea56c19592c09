// hdi: the hdisim command-line tool. Subcommands are thin layers over the hdi::simulation facade.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <new>
#include <string_view>

#include "commands.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/memory.hpp"

int main(int argc, char** argv) {
  // OpenMP threads sleep at barriers, robust when cores are shared (only `hdi fly`, `hdi dynamic` and `hdi lul` solve; the re-execution is
  // skipped for the other commands)
  if (argc > 1 && (std::string_view(argv[1]) == "fly" || std::string_view(argv[1]) == "dynamic" ||
                   std::string_view(argv[1]) == "shock" || std::string_view(argv[1]) == "lul" ||
                   std::string_view(argv[1]) == "sweep"))
    hdi::core::prefer_passive_openmp_wait(argv);
  hdi::core::reuse_freed_memory();  // grid-sized arrays come and go at every attitude update
  hdi::app::command_line().assign(argv, argv + argc);
  CLI::App app{fmt::format("hdi - head-disk interface simulation ({})\n"
                           "Reads the CML tools' input files as they are (rail.dat in every layout) and writes their "
                           "outputs.\n"
                           "Example:  hdi geometry examples/tfc3/rail.dat --out out/tfc3",
                           hdi::core::program_name())};
  // hdi --version: the version and the commit the build was configured from (every result file records both)
  app.set_version_flag("--version", fmt::format("hdi ({}, commit {})", hdi::core::program_name(),
                                                 hdi::core::program_commit()));
  app.require_subcommand(1);
  auto geometry = hdi::app::add_geometry_command(app);
  auto fly = hdi::app::add_fly_command(app);
  auto convert = hdi::app::add_convert_command(app);
  auto dynamic = hdi::app::add_dynamic_command(app);
  auto sweep = hdi::app::add_sweep_command(app);
  auto plot = hdi::app::add_plot_command(app);
  auto shock = hdi::app::add_shock_command(app);
  auto lul = hdi::app::add_lul_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error is a usage error, exit status 2
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("geometry")) return geometry();
    if (app.got_subcommand("fly")) return fly();
    if (app.got_subcommand("convert")) return convert();
    if (app.got_subcommand("dynamic")) return dynamic();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("plot")) return plot();
    if (app.got_subcommand("shock")) return shock();
    if (app.got_subcommand("lul")) return lul();
  } catch (const hdi::core::Interrupted& e) {  // a requested stop (Ctrl-C): the job said where, in its files too
    fmt::print(stderr, "hdi: {}\n", e.what());
    hdi::core::end_by_signal(e.signal());  // killed by the signal, as a shell expects (a script's loop stops too)
    return e.exit_status();
  } catch (const hdi::Error& e) {
    fmt::print(stderr, "hdi: error: {}\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "hdi: error: out of memory: the case needs more memory than this machine gives (a smaller "
                       "grid needs less: about 0.7 kB per node)\n");
    return 5;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hdi: internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
