// hdi convert: a case from run.dat to a TOML case file with explicit units, or back (docs/formats.md).
#include <fmt/core.h>

#include <filesystem>

#include "commands.hpp"
#include "hdi/core/error.hpp"
#include "hdi/simulation/case_file.hpp"

namespace hdi::app {
namespace fs = std::filesystem;

namespace {
// The rail file as the output case should name it: relative to the output's folder when the two share a top
// folder (so that a case folder can be moved with its rail), otherwise absolute.
std::string rail_relative_to(const std::string& rail_path, const std::string& output) {
  const fs::path rail = fs::absolute(rail_path).lexically_normal();
  const fs::path out_dir = fs::absolute(output).parent_path().lexically_normal();
  const fs::path rel = rail.lexically_relative(out_dir);
  const auto top = [](const fs::path& p) {
    return std::next(p.begin()) == p.end() ? fs::path() : *std::next(p.begin());
  };
  if (rel.empty() || top(rail) != top(out_dir)) return rail.generic_string();
  return rel.generic_string();
}
}  // namespace

Action add_convert_command(CLI::App& app) {
  struct Options {
    std::string input, output, rail;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("convert",
                                 "Convert a case between CML Air's run.dat and hdisim's TOML case file "
                                 "(explicit units; docs/formats.md).\n"
                                 "The output's name decides its form: *.toml is a TOML case, *.dat (or "
                                 "run.dat) a run.dat. The input's form is\n"
                                 "recognized from its name and content.\n"
                                 "Examples: hdi convert examples/tfc3/run.dat out/tfc3/case.toml\n"
                                 "          hdi convert out/tfc3/case.toml out/tfc3/run.dat");
  cmd->add_option("input", opt->input, "run.dat or TOML case to read")->required()->check(CLI::ExistingFile);
  cmd->add_option("output", opt->output, "file to write: *.toml or *.dat")
      ->required()
      ->check(CLI::Validator(
          [](std::string& name) {
            if (simulation::is_toml_name(name) || simulation::is_run_dat_name(name)) return std::string();
            return fmt::format(
                "cannot tell the output form from '{}': name it *.toml (TOML case) or *.dat (run.dat)", name);
          },
          "*.toml|*.dat"));
  cmd->add_option(
      "--rail", opt->rail,
      "rail file the TOML case names (default: the input's rail, relative to the output's folder)");
  return [opt]() {
    auto c = simulation::read_case(opt->input);
    for (const auto& w : c.run.warnings) fmt::print(stderr, "hdi: warning: {}\n", w);
    // The output's folder is made if it is missing (as hdi fly --out does).
    if (const fs::path dir = fs::path(opt->output).parent_path(); !dir.empty()) {
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec)
        throw hdi::InputError(dir.string(), 0, "", fmt::format("cannot create the output folder: {}", ec.message()));
    }
    if (simulation::is_toml_name(opt->output)) {
      c.rail_file = opt->rail.empty() ? rail_relative_to(c.rail_path, opt->output) : opt->rail;
      simulation::write_case_toml(opt->output, c);
      fmt::print("wrote {} (TOML case, rail \"{}\")\n", opt->output, c.rail_file);
    } else {
      simulation::write_run_file(opt->output, c.run);
      fmt::print("wrote {} (run.dat)\n", opt->output);
      if (c.run.pivot_height >= 0)
        fmt::print(stderr,
                   "hdi: warning: {}: [load] pivot_height = {:g} um is an hdisim setting a run.dat cannot hold; "
                   "flown from the run.dat, the load point is at the slider thickness\n",
                   opt->input, c.run.pivot_height * 1e6);
      if (!(c.run.models == simulation::ModelChoices::reference()))
        fmt::print(stderr,
                   "hdi: warning: {}: [models] {} cannot be held by a run.dat; flown from the run.dat, the case takes "
                   "the reference's choices ({})\n",
                   opt->input, c.run.models.describe(), simulation::ModelChoices::reference().describe());
      // A run.dat cannot name its rail file: the CML tools read rail.dat beside it.
      const fs::path beside = fs::absolute(fs::path(opt->output)).parent_path() / "rail.dat";
      if (fs::absolute(c.rail_path).lexically_normal() != beside.lexically_normal())
        fmt::print("note: run.dat names no rail file; the CML tools read {} (this case's rail is {})\n",
                   beside.lexically_normal().string(), c.rail_path);
    }
    return 0;
  };
}

}  // namespace hdi::app
