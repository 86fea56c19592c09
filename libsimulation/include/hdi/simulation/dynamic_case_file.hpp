#pragma once
/// \file TOML dynamic cases (docs/formats.md "TOML dynamic cases"): a DynamicCase with an explicit unit on every
/// dimensional value, either complete or starting from a steady case (a TOML case or a run.dat, `[steady] case`)
/// plus what the steady case cannot hold (slider mass and inertias, the suspension, the time section). And
/// `read_dynamic_case`, which reads any of the forms (dynamics.def or TOML).
#include <string>

#include "hdi/simulation/dynamic_case.hpp"
#include "hdi/simulation/dynamics_file.hpp"

namespace hdi::simulation {

/// Reads a TOML dynamic case. Throws InputError naming the file, the line and the key.
DynamicCaseFile read_dynamic_case_toml(const std::string& path);
/// Parses TOML dynamic case text in memory; `name` is used in messages and to resolve the files it names.
DynamicCaseFile parse_dynamic_case_toml(const std::string& name, const std::string& text);
/// Formats a dynamic case as TOML (every key, with its dynamics.def name); the rail file as given.
std::string format_dynamic_case_toml(const DynamicCase& c, const std::string& rail_file = "rail.dat");
/// Writes format_dynamic_case_toml() to a path.
void write_dynamic_case_toml(const std::string& path, const DynamicCase& c, const std::string& rail_file = "rail.dat");
/// A dynamic case in either form: a dynamics.def (by its content) or a TOML dynamic case.
DynamicCaseFile read_dynamic_case(const std::string& path, const DynamicsReadOptions& options = {});
/// True when a file's text is a TOML dynamic case (its [case] says kind = "dynamic", or it has [time] / [steady]).
bool looks_like_dynamic_toml(const std::string& text);

}  // namespace hdi::simulation
