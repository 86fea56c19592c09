// hdi convert: a case from run.dat to a TOML case file with explicit units, or back (docs/formats.md).
#include <fmt/core.h>

#include <cctype>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"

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
bool is_def_name(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".def";
}
// The folder of an output file is made if it is missing (as hdi fly --out does).
void make_parent(const std::string& output) {
  if (const fs::path dir = fs::path(output).parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
      throw hdi::InputError(dir.string(), 0, "", fmt::format("cannot create the output folder: {}", ec.message()));
  }
}
// A dynamic case (dynamics.def or TOML dynamic case) to the other form.
int convert_dynamic(const std::string& input, const std::string& output, const std::string& rail,
                    const std::string& layout) {
  auto c = simulation::read_dynamic_case(input);
  for (const auto& w : c.warnings) fmt::print(stderr, "hdi: warning: {}\n", w);
  make_parent(output);
  if (simulation::is_toml_name(output)) {
    const std::string rail_file = rail.empty() ? rail_relative_to(c.rail_path, output) : rail;
    simulation::write_dynamic_case_toml(output, c.dyn, rail_file);
    fmt::print("wrote {} (TOML dynamic case, rail \"{}\")\n", output, rail_file);
    return 0;
  }
  if (!is_def_name(output))
    throw hdi::InputError(output, 0, "output",
                          "a dynamic case is written as a TOML dynamic case (*.toml) or a dynamics.def (*.def), "
                          "not as a run.dat");
  std::optional<simulation::DynamicsLayout> l;
  if (layout == "4.21") l = simulation::DynamicsLayout::Dyn421;
  if (layout == "4.039") l = simulation::DynamicsLayout::CmlAir4039;
  try {
    simulation::write_dynamics_file(output, c.dyn, l);
  } catch (const hdi::ConfigError& e) {
    const bool to_421 = l.value_or(c.dyn.layout) == simulation::DynamicsLayout::Dyn421;
    throw hdi::InputError(input, 0, "layout",
                          fmt::format("{}{}", e.what(),
                                      to_421 ? " (hdi convert --layout 4.039 writes it)"
                                             : " (say in the TOML case which emax is meant: [solution] "
                                               "coupling_measure = \"load_error\")"));
  }
  fmt::print("wrote {} (dynamics.def, layout {})\n", output, simulation::to_string(l.value_or(c.dyn.layout)));
  const fs::path beside = fs::absolute(fs::path(output)).parent_path() / "rail.dat";
  if (fs::absolute(c.rail_path).lexically_normal() != beside.lexically_normal())
    fmt::print("note: dynamics.def names no rail file; the CML tools read {} (this case's rail is {})\n",
               beside.lexically_normal().string(), c.rail_path);
  return 0;
}
}  // namespace

Action add_convert_command(CLI::App& app) {
  struct Options {
    std::string input, output, rail, layout;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("convert",
                                 "Convert a case between CML Air's run.dat and hdisim's TOML case file, or a "
                                 "dynamic case between dynamics.def\n"
                                 "(4.21 or CML Air 4.039) and a TOML dynamic case (explicit units; "
                                 "docs/formats.md).\n"
                                 "The output's name decides its form: *.toml is a TOML case, *.dat (or "
                                 "run.dat) a run.dat, *.def a dynamics.def.\n"
                                 "The input's form is recognized from its name and content.\n"
                                 "Examples: hdi convert examples/tfc3/run.dat out/tfc3/case.toml\n"
                                 "          hdi convert out/tfc3/case.toml out/tfc3/run.dat\n"
                                 "          hdi convert examples/tfc3-dynamic/dynamics.def out/dyn/case.toml\n"
                                 "          hdi convert examples/tfc3-dynamic/dynamic.toml out/dyn/dynamics.def");
  cmd->add_option("input", opt->input, "run.dat, dynamics.def or TOML case to read")->required()->check(CLI::ExistingFile);
  cmd->add_option("output", opt->output, "file to write: *.toml, *.dat or *.def")
      ->required()
      ->check(CLI::Validator(
          [](std::string& name) {
            if (simulation::is_toml_name(name) || simulation::is_run_dat_name(name) || is_def_name(name))
              return std::string();
            return fmt::format("cannot tell the output form from '{}': name it *.toml (TOML case), *.dat (run.dat) "
                               "or *.def (dynamics.def)",
                               name);
          },
          "*.toml|*.dat|*.def"));
  cmd->add_option(
      "--rail", opt->rail,
      "rail file the TOML case names (default: the input's rail, relative to the output's folder)");
  cmd->add_option("--layout", opt->layout,
                  "dynamics.def layout to write: 4.21 or 4.039 (default: the dynamic case's own)")
      ->check(CLI::IsMember({"4.21", "4.039"}));
  return [opt]() {
    const std::string text = core::read_text_file(opt->input, "case");
    if (simulation::looks_like_dynamics_file(text) || simulation::looks_like_dynamic_toml(text))
      return convert_dynamic(opt->input, opt->output, opt->rail, opt->layout);
    if (is_def_name(opt->output))
      throw hdi::InputError(opt->input, 0, "output",
                            "a steady case is written as a TOML case (*.toml) or a run.dat (*.dat); a dynamics.def "
                            "needs a dynamic case (a TOML case with [steady] and [time] starts one from it)");
    auto c = simulation::read_case(opt->input);
    for (const auto& w : c.run.warnings) fmt::print(stderr, "hdi: warning: {}\n", w);
    make_parent(opt->output);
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
      if (c.run.accuracy > 0)
        fmt::print(stderr,
                   "hdi: warning: {}: [solution] accuracy = {:g} is an hdisim setting a run.dat cannot hold; use hdi "
                   "fly --accuracy with the run.dat\n",
                   opt->input, c.run.accuracy);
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
