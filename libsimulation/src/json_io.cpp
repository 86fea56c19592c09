#include "json_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "hdi/core/error.hpp"
#include "hdi/simulation/case_file.hpp"

namespace hdi::simulation::detail {
namespace {
// Every string of a value as UTF-8 (a message may quote a Latin-1 line of run.dat).
Json as_utf8(const Json& v) {
  if (v.is_string()) return text_as_utf8(v.get_ref<const std::string&>());
  if (v.is_array()) {
    Json a = Json::array();
    for (const auto& e : v) a.push_back(as_utf8(e));
    return a;
  }
  if (v.is_object()) {
    Json o = Json::object();
    for (const auto& [k, e] : v.items()) o[text_as_utf8(k)] = as_utf8(e);
    return o;
  }
  return v;
}
}  // namespace

std::string dump_json(const Json& value) {
  return as_utf8(value).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_json_file(const std::filesystem::path& path, const Json& value) {
  const std::string text = dump_json(value);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot write " + path.string());
  out << text;
  out.flush();
  if (!out) throw Error("write failed: " + path.string());
}

Json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open the JSON file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto at = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    throw InputError(path.string(), line, "json", fmt::format("not valid JSON: {}", e.what()));
  }
}

Json provenance_json(const Provenance& p, bool with_outputs) {
  Json j = Json::object();
  j["program"] = p.program;
  j["version"] = p.version;
  j["commit"] = p.commit;
  j["job"] = p.job;
  j["command_line"] = p.command_line;
  j["working_directory"] = p.working_directory;
  Json inputs = Json::array();
  for (const auto& f : p.inputs)
    inputs.push_back(Json{{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}, {"bytes", f.bytes}});
  j["inputs"] = inputs;
  Json models = Json::object();
  for (const auto& [k, v] : p.models) models[k] = v;
  j["models"] = models;
  j["grid"] = Json{{"description", p.grid}, {"nx", p.nx}, {"ny", p.ny}};
  j["threads"] = Json{{"requested", p.threads_requested}, {"used", p.threads}};
  j["host"] = p.host;
  j["start_time_utc"] = p.start_time;
  j["end_time_utc"] = p.end_time;
  if (with_outputs) j["outputs"] = p.outputs;
  return j;
}

Provenance provenance_from_json(const Json& j, const std::string& file) {
  auto need = [&](const Json& o, const char* key, const std::string& where) -> const Json& {
    if (!o.is_object() || !o.contains(key))
      throw InputError(file, 0, where.empty() ? key : where + "." + key, "missing in the provenance record");
    return o.at(key);
  };
  Provenance p;
  try {
    p.program = need(j, "program", "").get<std::string>();
    p.version = need(j, "version", "").get<std::string>();
    p.commit = need(j, "commit", "").get<std::string>();
    p.job = need(j, "job", "").get<std::string>();
    p.command_line = need(j, "command_line", "").get<std::vector<std::string>>();
    p.working_directory = need(j, "working_directory", "").get<std::string>();
    for (const auto& f : need(j, "inputs", ""))
      p.inputs.push_back({need(f, "role", "inputs").get<std::string>(), need(f, "path", "inputs").get<std::string>(),
                          need(f, "sha256", "inputs").get<std::string>(),
                          need(f, "bytes", "inputs").get<std::uintmax_t>()});
    for (const auto& [k, v] : need(j, "models", "").items()) p.models.emplace_back(k, v.get<std::string>());
    const auto& g = need(j, "grid", "");
    p.grid = need(g, "description", "grid").get<std::string>();
    p.nx = need(g, "nx", "grid").get<std::size_t>(), p.ny = need(g, "ny", "grid").get<std::size_t>();
    const auto& t = need(j, "threads", "");
    p.threads_requested = need(t, "requested", "threads").get<int>(), p.threads = need(t, "used", "threads").get<int>();
    p.host = need(j, "host", "").get<std::string>();
    p.start_time = need(j, "start_time_utc", "").get<std::string>();
    p.end_time = need(j, "end_time_utc", "").get<std::string>();
    if (j.contains("outputs")) p.outputs = j.at("outputs").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, "provenance", fmt::format("a field has the wrong type: {}", e.what()));
  }
  return p;
}

}  // namespace hdi::simulation::detail
