#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace hdi::app {
/// Each subcommand registers itself on the parser and returns the action to run when it is selected.
using Action = std::function<int()>;
Action add_geometry_command(CLI::App& app);
Action add_fly_command(CLI::App& app);
Action add_convert_command(CLI::App& app);
}  // namespace hdi::app
