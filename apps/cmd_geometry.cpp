// hdi geometry: summary of a rail.dat, geom.dat / x.dat / y.dat on a grid, and a picture of the rails.
#include <fmt/core.h>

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
        if (r.size() != 2) return false;
        opt->nx = std::stoul(r[0]), opt->ny = std::stoul(r[1]);
        return opt->nx >= 2 && opt->ny >= 2;
      }, "nodes in x and y of the geom.dat grid (uniform, default 193 193)")->expected(2)->type_name("NX NY");
  cmd->add_option("--length", (*dims)[0], "slider length [mm] (quick300 files only: they store none)");
  cmd->add_option("--width", (*dims)[1], "slider width [mm] (quick300 files only)");
  cmd->add_option("--thickness", (*dims)[2], "slider thickness [mm] (quick300 files only, optional)");
  cmd->add_option("--convert", opt->convert_layout, "also write the geometry as rail_<layout>.dat")
      ->check(CLI::IsMember({"quick300", "quick400", "cml7"}));
  cmd->add_flag("--no-files", *no_files, "print the summary only");
  return [opt, dims, no_files]() {
    opt->read.length = (*dims)[0] * 1e-3;
    opt->read.width = (*dims)[1] * 1e-3;
    opt->read.thickness = (*dims)[2] * 1e-3;
    opt->write_files = !*no_files;
    auto result = simulation::run_geometry_job(*opt);
    fmt::print("{}", result.report());
    return 0;
  };
}

}  // namespace hdi::app
