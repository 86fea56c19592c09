// hdi geometry: summary of a rail.dat, geom.dat / x.dat / y.dat on a grid, and a picture of the rails.
#include <fmt/core.h>

#include <string>

#include "commands.hpp"
#include "hdi/simulation/geometry_job.hpp"

namespace hdi::app {

Action add_geometry_command(CLI::App& app) {
  auto opt = std::make_shared<simulation::GeometryJobOptions>();
  auto dims = std::make_shared<std::array<double, 3>>(std::array<double, 3>{0, 0, 0});
  auto no_files = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("geometry",
                                 "Read a rail.dat (quick300, quick400 or CML 7 layout), print a summary, and write "
                                 "geom.dat, x.dat, y.dat and rails.svg.\n"
                                 "Example: hdi geometry examples/tfc3/rail.dat --out out/tfc3 --grid 257 257");
  cmd->add_option("rail", opt->rail_path, "the rail.dat file")->required();
  cmd->add_option("-o,--out", opt->output_dir, "folder for the output files")->capture_default_str();
  cmd->add_option("--grid", [opt](const CLI::results_t& r) {
        // whole numbers of nodes in [2, 100000] a side, digits only (std::stoul took "-5" as 2^64 - 5)
        auto count = [](const std::string& t, std::size_t& n) {
          if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) return false;
          n = static_cast<std::size_t>(std::stoul(t));
          return n >= 2 && n <= 100000;
        };
        return r.size() == 2 && count(r[0], opt->nx) && count(r[1], opt->ny);
      }, "nodes in x and y of the geom.dat grid (uniform, 2 to 100000 a side; default 193 193)")
      ->expected(2)
      ->type_name("NX NY");
  auto size_mm = [](bool zero_ok) {
    return number_check([zero_ok](double v) { return (v > 0 || (zero_ok && v == 0)) && v <= 100; },
                        zero_ok ? "a size in mm, 0 to 100" : "a size in mm, above 0 to 100", "mm");
  };
  cmd->add_option("--length", (*dims)[0], "slider length [mm] (quick300 files only: they store none)")->check(size_mm(false));
  cmd->add_option("--width", (*dims)[1], "slider width [mm] (quick300 files only)")->check(size_mm(false));
  cmd->add_option("--thickness", (*dims)[2], "slider thickness [mm] (quick300 files only, optional)")
      ->check(size_mm(true));
  cmd->add_option("--convert", opt->convert_layout, "also write the geometry as rail_<layout>.dat")
      ->check(CLI::IsMember({"quick300", "quick400", "cml7"}));
  cmd->add_flag("--no-files", *no_files, "print the summary only");
  return [opt, dims, no_files]() {
    opt->read.length = (*dims)[0] * 1e-3;
    opt->read.width = (*dims)[1] * 1e-3;
    opt->read.thickness = (*dims)[2] * 1e-3;
    opt->write_files = !*no_files;
    opt->command_line = command_line();
    auto result = simulation::run_geometry_job(*opt);
    fmt::print("{}", result.report());
    return 0;
  };
}

}  // namespace hdi::app
