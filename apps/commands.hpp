#pragma once
#include <CLI/CLI.hpp>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace hdi::app {
/// The process's command line (argv), set by main, for the provenance of the result files.
inline std::vector<std::string>& command_line() {
  static std::vector<std::string> args;
  return args;
}
/// Each subcommand registers itself on the parser and returns the action to run when it is selected.
using Action = std::function<int()>;
Action add_geometry_command(CLI::App& app);
Action add_fly_command(CLI::App& app);
Action add_convert_command(CLI::App& app);
Action add_dynamic_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_plot_command(CLI::App& app);
Action add_shock_command(CLI::App& app);
Action add_lul_command(CLI::App& app);

/// The check of a numeric option value: the whole text is a number for which `ok` holds, or the option is refused
/// with "expected <expected>, found '<text>'" (a usage error: exit status 2). `name` is the help's short form.
inline CLI::Validator number_check(std::function<bool(double)> ok, std::string expected, std::string name) {
  return CLI::Validator(
      [ok = std::move(ok), expected = std::move(expected)](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && ok(v)) return {};
        } catch (const std::exception&) {  // not a number, or out of double's range
        }
        return "expected " + expected + ", found '" + text + "'";
      },
      std::move(name));
}
}  // namespace hdi::app
