#pragma once
/// \file The JSON files of hdi::simulation (result.json, dynamic.json, provenance.json, ...), all written and read
/// through nlohmann-json: objects keep their keys in the order written; a double is printed in a short form
/// that reads back to the same double (a non-finite one as null); text that is not UTF-8 (run.dat's Latin-1
/// lines) is transcoded; a file that does not parse is an InputError naming its line.
#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "hdi/simulation/provenance.hpp"

namespace hdi::simulation::detail {

using Json = nlohmann::ordered_json;

/// The text of a JSON file: indented by 2, every string UTF-8, a line break at the end.
std::string dump_json(const Json& value);
/// Writes `path` (replacing it). Throws Error when it cannot be written.
void write_json_file(const std::filesystem::path& path, const Json& value);
/// Parses `path`. Throws InputError (the file, the line, "json") when it cannot be read or parsed.
Json read_json_file(const std::filesystem::path& path);
/// A number, or null when it is not finite (no estimate, no suction force).
inline Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// The provenance record as a JSON object, and back (InputError naming `file` and the missing field).
Json provenance_json(const Provenance& p, bool with_outputs = true);
Provenance provenance_from_json(const Json& j, const std::string& file);

}  // namespace hdi::simulation::detail
