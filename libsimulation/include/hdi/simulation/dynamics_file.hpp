#pragma once
/// \file dynamics.def of the CML Air Bearing Dynamic Simulator 4.21 (its manual, section 3) and of CML Air 8.01's
/// Dyn 4.039 (CML Air manual 4.3), every section, read into a DynamicCase (SI, hdisim's signs) and written back in
/// either layout. Where the manuals disagree, each file is read by its own manual (docs/formats.md "dynamics.def");
/// DynamicsReadOptions overrides that. Errors are InputError naming file, line and field.
#include <functional>
#include <optional>
#include <string>

#include "hdi/simulation/dynamic_case.hpp"

namespace hdi::simulation {

/// How to read the points where the two manuals disagree. Unset: the reading of the file's own manual.
struct DynamicsReadOptions {
  /// Whose roll and skew signs, ipmax coding and emax meaning the file follows (4.21: roll + outer rail higher,
  /// skew + air from the inner to the outer rail, ipmax 0 = averaged gradient, emax an attitude change; 4.039:
  /// CML Air static's signs (IDEMA), ipmax 0 = maximum gradient, emax a load error).
  std::optional<DynamicsLayout> conventions;
  /// yf0 normalized by the slider width yl xl (true) or by its length xl (false). Unset: by the width when the
  /// label line says "yf0(/yl)" (the 4.039 sample), else by the length (both manuals' variable lists).
  std::optional<bool> yf0_over_width;
};

/// Reads a dynamics.def; the case's folder is the file's, its rail "rail.dat" beside it.
DynamicCaseFile read_dynamics_file(const std::string& path, const DynamicsReadOptions& options = {});
/// Parses dynamics.def text already in memory (`name` in messages; folder: name's folder).
DynamicCaseFile parse_dynamics_file(const std::string& name, const std::string& text,
                                    const DynamicsReadOptions& options = {});
/// True when the text is a dynamics.def (its first lines: the 4.039 header or the Problem Definition section).
bool looks_like_dynamics_file(const std::string& text);
/// Formats a case as dynamics.def in a layout (default: the case's own), in that layout's conventions (yf0 over
/// xl). Throws ConfigError naming what the layout cannot hold (4.21: psa / rsa, x / y / yaw, the FE suspension,
/// intermolecular forces, glide heights, shock, air properties, a 2-D track profile, a load-error emax).
std::string format_dynamics_file(const DynamicCase& c, std::optional<DynamicsLayout> layout = {});
/// Writes format_dynamics_file() to a path.
void write_dynamics_file(const std::string& path, const DynamicCase& c, std::optional<DynamicsLayout> layout = {});

/// Checks a case's values (DynamicCase::validate) and throws InputError(path, line_of(field), field, problem) for
/// the first problem; `line_of` names the line of a field (no function or 0: unknown).
void check_dynamic_case(const DynamicCase& c, const std::string& path,
                        const std::function<int(const std::string&)>& line_of = {});

}  // namespace hdi::simulation
