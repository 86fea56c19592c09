#include "hdi/simulation/sweep.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"
#include "hdi/simulation/dynamic_job.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "toml_detail.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string SweepValue::text() const {
  if (toml.size() >= 2 && toml.front() == '"' && toml.back() == '"') {
    // a basic string as toml_string writes it: undo its escapes
    std::string s;
    for (std::size_t i = 1; i + 1 < toml.size(); ++i) {
      if (toml[i] == '\\' && i + 2 < toml.size()) {
        const char c = toml[++i];
        s += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c;
      } else {
        s += toml[i];
      }
    }
    return s;
  }
  return toml;
}

namespace {

// -------------------- keys
// Aliases of the sweep file: a short name for a TOML key of the case, or a geometry value of the rail file.
enum class Target { CaseKey, Geometry };
struct KeyPath {
  Target target = Target::CaseKey;
  std::vector<std::string> parts;  // the case's TOML path; array indices as decimal numbers
  std::string truncate;            // an array of the case cut to its first entry (a single run per sweep run)
  std::string geometry;            // crown | camber | twist
};

KeyPath resolve_key(const std::string& key, bool dynamic) {
  KeyPath k;
  auto split = [](const std::string& s) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : s) {
      if (c == '.') {
        parts.push_back(cur), cur.clear();
      } else {
        cur += c;
      }
    }
    parts.push_back(cur);
    return parts;
  };
  if (key == "crown" || key == "camber" || key == "twist") {
    k.target = Target::Geometry, k.geometry = key;
  } else if (key == "load") {
    k.parts = {"load", "load"};
  } else if (dynamic && (key == "radius" || key == "rpm")) {  // a dynamic case flies one radius at one speed
    k.parts = {"disk", key};
  } else if (dynamic && key == "skew") {
    k.parts = {"actuator", "skew"};
  } else if (dynamic && key == "altitude") {
    k.parts = {"air", "altitude"};
  } else if (key == "radius" || key == "skew") {
    k.parts = {"runs", "positions", "0", key};
    k.truncate = "runs.positions";
  } else if (key == "rpm") {
    k.parts = {"runs", "rpms", "0"}, k.truncate = "runs.rpms";
  } else if (key == "altitude") {
    k.parts = {"runs", "altitudes", "0"}, k.truncate = "runs.altitudes";
  } else {
    k.parts = split(key);
  }
  return k;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The node at a path of the case table (nullptr: none).
toml::node* find_node(toml::table& root, const std::vector<std::string>& parts) {
  toml::node* n = &root;
  for (const auto& p : parts) {
    if (auto* t = n->as_table()) {
      n = t->get(p);
    } else if (auto* a = n->as_array()) {
      n = is_index(p) ? a->get(static_cast<std::size_t>(std::stoul(p))) : nullptr;
    } else {
      return nullptr;
    }
    if (!n) return nullptr;
  }
  return n;
}

// Replaces the node at `parts` by the value parsed from TOML text.
void assign(toml::table& root, const std::vector<std::string>& parts, const std::string& value_toml) {
  toml::table v = toml::parse("v = " + value_toml);
  std::vector<std::string> parent_parts(parts.begin(), parts.end() - 1);
  toml::node* parent = find_node(root, parent_parts);
  const std::string& last = parts.back();
  if (auto* t = parent ? parent->as_table() : nullptr) {
    t->insert_or_assign(last, *v.get("v"));
  } else if (auto* a = parent ? parent->as_array() : nullptr) {
    const auto i = static_cast<std::size_t>(std::stoul(last));
    a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(i), *v.get("v"));
  }
}

// -------------------- the base case
// The base case as the TOML text of its kind with every key written (so that any key can be varied) and its rail
// file as an absolute path.
struct BaseCase {
  bool dynamic = false;
  std::string toml;
  std::string rail_path;
};

bool is_dynamic_file(const fs::path& p) {
  if (detail::lower(p.extension().string()) == ".def") return true;
  if (!is_toml_name(p.string())) return false;
  return looks_like_dynamic_toml(detail::slurp(p.string(), "case file"));
}

BaseCase read_base(const std::string& base) {
  fs::path p(base);
  if (fs::is_directory(p)) {
    if (fs::exists(p / "run.dat")) {
      p /= "run.dat";
    } else if (fs::exists(p / "dynamics.def")) {
      p /= "dynamics.def";
    } else {
      throw InputError(base, 0, "sweep.base", "the folder holds neither run.dat nor dynamics.def (give a case file, or "
                                              "a folder holding rail.dat and run.dat or dynamics.def)");
    }
  } else if (!fs::exists(p)) {
    throw InputError(base, 0, "sweep.base", "no such case file or folder");
  }
  BaseCase b;
  if (is_dynamic_file(p)) {
    const DynamicCaseFile d = read_dynamic_case(p.string());
    b.dynamic = true;
    b.rail_path = fs::absolute(d.rail_path).lexically_normal().string();
    b.toml = format_dynamic_case_toml(d.dyn, b.rail_path);
  } else {
    CaseFile c = read_case(p.string());
    c.rail_file = fs::absolute(c.rail_path).lexically_normal().string();
    c.rail_path = c.rail_file;
    b.rail_path = c.rail_path;
    b.toml = format_case_toml(c);
  }
  return b;
}

toml::table base_table(const BaseCase& c) { return toml::parse(c.toml); }

// -------------------- values
// A quantity as written in the sweep: "20 nm" -> 20 and "nm"; a number -> itself and no unit.
struct Quantity {
  double value = 0;
  std::string unit;
  bool integer = false;
};

InputError value_error(const std::string& file, const toml::node& n, const std::string& key, const std::string& what) {
  return InputError(file, detail::line_of(n.source()), key, what);
}

Quantity quantity(const std::string& file, const toml::node& n, const std::string& key) {
  Quantity q;
  if (auto* i = n.as_integer()) {
    q.value = static_cast<double>(i->get()), q.integer = true;
    return q;
  }
  if (auto* f = n.as_floating_point()) {
    q.value = f->get();
    if (!std::isfinite(q.value)) throw value_error(file, n, key, "expected a finite number");
    return q;
  }
  if (auto* s = n.as_string()) {
    const std::string& t = s->get();
    std::size_t used = 0;
    const auto d = detail::parse_decimal(t, used);
    std::optional<double> v = d ? detail::decimal_value(*d, 0) : std::nullopt;
    if (!v) throw value_error(file, n, key, fmt::format("expected a number with a unit such as \"20 nm\", found \"{}\"", t));
    q.value = *v;
    const auto a = t.find_first_not_of(" \t", used);
    q.unit = a == std::string::npos ? std::string() : t.substr(a);
    return q;
  }
  throw value_error(file, n, key, fmt::format("expected a number or a string with a unit, found {}", detail::type_name(n)));
}

std::string quantity_toml(double v, const std::string& unit, bool integer) {
  if (integer && unit.empty()) return fmt::format("{}", static_cast<long long>(std::llround(v)));
  std::string num = detail::render(v, 0);
  if (unit.empty()) {
    if (num.find_first_of(".e") == std::string::npos) num += ".0";
    return num;
  }
  return detail::toml_string(num + " " + unit);
}

std::string node_toml(const std::string& file, const toml::node& n, const std::string& key) {
  if (auto* s = n.as_string()) return detail::toml_string(s->get());
  if (auto* i = n.as_integer()) return std::to_string(i->get());
  if (auto* f = n.as_floating_point()) return quantity_toml(f->get(), "", false);
  if (auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  throw value_error(file, n, key,
                    fmt::format("expected a value (a string with its unit, a number, a boolean), found {}",
                                detail::type_name(n)));
}

// Keys of a table in the order of the file (toml++ keeps them sorted).
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> kv;
  for (const auto& [k, v] : t) kv.emplace_back(std::string(k.str()), &v);
  std::sort(kv.begin(), kv.end(), [](const auto& a, const auto& b) {
    const auto& ra = a.second->source().begin;
    const auto& rb = b.second->source().begin;
    return ra.line != rb.line ? ra.line < rb.line : ra.column < rb.column;
  });
  return kv;
}

// Uniform double in [0, 1) from the top 53 bits of a 64-bit Mersenne Twister draw (std::mt19937_64's sequence is
// fixed by the standard; std's distributions are not, so they are written out here).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// One axis' values for one key: a list, a range, or random samples.
std::vector<std::string> axis_values(const std::string& file, const std::string& key, const toml::node& n,
                                     std::optional<std::int64_t> samples, std::mt19937_64* rng) {
  std::vector<std::string> out;
  if (auto* a = n.as_array()) {
    if (a->empty()) throw value_error(file, n, key, "an empty list");
    for (const auto& e : *a) out.push_back(node_toml(file, e, key));
    return out;
  }
  const auto* t = n.as_table();
  if (!t)
    throw value_error(file, n, key,
                      "expected a list, a range { from, to, count | step } or a distribution { distribution = "
                      "\"uniform\", low, high | \"normal\", mean, std } (a single value belongs in [set])");
  auto need = [&](const char* k) -> const toml::node& {
    const toml::node* v = t->get(k);
    if (!v) throw value_error(file, n, key, fmt::format("the range or distribution needs '{}'", k));
    return *v;
  };
  for (const auto& [k, v] : *t) {
    static const char* known[] = {"from", "to", "count", "step", "distribution", "low", "high", "mean", "std"};
    if (std::none_of(std::begin(known), std::end(known), [&](const char* s) { return k.str() == s; }))
      throw value_error(file, v, key + "." + std::string(k.str()),
                        "unknown key (a range has from, to, count or step; a distribution has distribution, low, "
                        "high or mean, std)");
  }
  if (const toml::node* dist = t->get("distribution")) {
    const auto* name = dist->as_string();
    if (!name || (name->get() != "uniform" && name->get() != "normal"))
      throw value_error(file, *dist, key + ".distribution", "expected \"uniform\" or \"normal\"");
    if (!samples || !rng)
      throw value_error(file, n, key, "a distribution needs 'samples' and 'seed' in its [[vary]] table");
    const bool uniform = name->get() == "uniform";
    const Quantity a = quantity(file, need(uniform ? "low" : "mean"), key);
    const Quantity b = quantity(file, need(uniform ? "high" : "std"), key);
    if (a.unit != b.unit)
      throw value_error(file, n, key, fmt::format("give both in the same unit (found \"{}\" and \"{}\")", a.unit, b.unit));
    if (uniform && !(b.value > a.value)) throw value_error(file, n, key, "expected high > low");
    if (!uniform && !(b.value > 0)) throw value_error(file, n, key, "expected std > 0");
    for (std::int64_t i = 0; i < *samples; ++i) {
      double v;
      if (uniform) {
        v = a.value + (b.value - a.value) * uniform01(*rng);
      } else {  // Box-Muller, the cosine branch: one standard normal from two uniforms
        const double u1 = 1.0 - uniform01(*rng), u2 = uniform01(*rng);
        v = a.value + b.value * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      }
      out.push_back(quantity_toml(v, a.unit, false));
    }
    return out;
  }
  const Quantity from = quantity(file, need("from"), key), to = quantity(file, need("to"), key);
  if (from.unit != to.unit)
    throw value_error(file, n, key, fmt::format("give from and to in the same unit (found \"{}\" and \"{}\")", from.unit, to.unit));
  const toml::node* count = t->get("count");
  const toml::node* step = t->get("step");
  if ((count != nullptr) == (step != nullptr)) throw value_error(file, n, key, "a range needs either 'count' or 'step'");
  if (count) {
    const auto* c = count->as_integer();
    if (!c || c->get() < 1 || c->get() > 1000000)
      throw value_error(file, *count, key + ".count", "expected a whole number of values from 1 to 1000000");
    const std::int64_t m = c->get();
    if (m == 1 && from.value != to.value) throw value_error(file, *count, key + ".count", "one value needs from = to");
    const bool integer = from.integer && to.integer && (m == 1 || std::llround(to.value - from.value) % (m - 1) == 0);
    for (std::int64_t i = 0; i < m; ++i) {
      const double v = i == m - 1 ? to.value
                                  : from.value + (to.value - from.value) * static_cast<double>(i) /
                                                     static_cast<double>(m - 1);
      out.push_back(quantity_toml(v, from.unit, integer));
    }
    return out;
  }
  const Quantity s = quantity(file, *step, key + ".step");
  if (s.unit != from.unit)
    throw value_error(file, *step, key + ".step", fmt::format("give the step in the unit of from (\"{}\")", from.unit));
  if (!(s.value != 0) || (to.value - from.value) / s.value < 0)
    throw value_error(file, *step, key + ".step", "expected a step that goes from 'from' towards 'to'");
  // the values from + i step up to `to`, which a step that divides the interval reaches despite rounding
  const double steps = (to.value - from.value) / s.value;
  const auto m = static_cast<std::int64_t>(std::floor(steps + 1e-9)) + 1;
  if (m > 1000000) throw value_error(file, *step, key + ".step", "more than 1000000 values");
  const bool integer = from.integer && to.integer && s.integer;
  for (std::int64_t i = 0; i < m; ++i)
    out.push_back(quantity_toml(from.value + static_cast<double>(i) * s.value, from.unit, integer));
  return out;
}

// Checks that a key addresses a value of the base case (or the rail's geometry); throws naming the sweep's line.
void check_key(const std::string& file, int line, const std::string& key, toml::table& base, bool dynamic) {
  const KeyPath k = resolve_key(key, dynamic);
  if (k.target == Target::Geometry) return;
  const toml::node* n = find_node(base, k.parts);
  if (!n)
    throw InputError(file, line, key,
                     "not a key of the base case: use a TOML key of the case as `hdi convert` writes it (e.g. "
                     "\"load.pitch_torque\", \"grid.x.nodes\", \"runs.positions.0.radius\") or an alias: radius, "
                     "skew, rpm, altitude, load, crown, camber, twist");
  if (n->is_table() || n->is_array())
    throw InputError(file, line, key, "names a table or a list of the case, not a value");
}

std::string run_folder_name(int index, std::size_t runs) {
  const int width = std::max(4, static_cast<int>(std::to_string(runs).size()));
  return fmt::format("{:0{}}", index, width);
}

// -------------------- rows as JSON
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number(const json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

json to_json(const SweepRow& r) {
  json j;
  j["run"] = r.run;
  json values = json::array();
  for (const auto& v : r.values) values.push_back({{"key", v.key}, {"toml", v.toml}});
  j["values"] = values;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["wall_s"] = r.wall_seconds;
  json cases = json::array();
  for (const auto& c : r.cases) {
    cases.push_back({{"case", c.case_no},
                     {"variant", c.variant},
                     {"status", c.status},
                     {"ok", c.ok},
                     {"radius_m", number(c.radius)},
                     {"skew_deg", number(c.skew_deg)},
                     {"rpm", number(c.rpm)},
                     {"altitude_m", number(c.altitude)},
                     {"hm_m", number(c.hm)},
                     {"pitch_rad", number(c.pitch)},
                     {"roll_rad", number(c.roll)},
                     {"min_spacing_m", number(c.min_spacing)},
                     {"min_x_m", number(c.min_x)},
                     {"min_y_m", number(c.min_y)},
                     {"force_N", number(c.force)},
                     {"contact_force_N", number(c.contact_force)},
                     {"p_max_Pa", number(c.p_max)},
                     {"imbalance", number(c.imbalance)},
                     {"err_hm_m", number(c.err_hm)},
                     {"err_pitch_rad", number(c.err_pitch)},
                     {"err_roll_rad", number(c.err_roll)},
                     {"grid_nx", c.grid_nx},
                     {"grid_ny", c.grid_ny},
                     {"attitude_iterations", c.attitude_iterations},
                     {"reynolds_solves", c.reynolds_solves},
                     {"time_s", number(c.time)},
                     {"hm_min_m", number(c.hm_min)}});
  }
  j["cases"] = cases;
  j["program"] = core::program_name();
  j["commit"] = r.commit;
  return j;
}

SweepRow row_from_json(const json& j) {
  SweepRow r;
  r.run = j.at("run").get<int>();
  for (const auto& v : j.at("values")) r.values.push_back({v.at("key").get<std::string>(), v.at("toml").get<std::string>(), 0});
  r.ok = j.at("ok").get<bool>();
  r.message = j.at("message").get<std::string>();
  r.wall_seconds = j.at("wall_s").get<double>();
  r.commit = j.value("commit", std::string());
  for (const auto& c : j.at("cases")) {
    SweepCaseRow k;
    k.case_no = c.at("case").get<int>();
    k.variant = c.at("variant").get<std::string>();
    k.status = c.at("status").get<std::string>();
    k.ok = c.at("ok").get<bool>();
    k.radius = number(c.at("radius_m")), k.skew_deg = number(c.at("skew_deg")), k.rpm = number(c.at("rpm"));
    k.altitude = number(c.at("altitude_m"));
    k.hm = number(c.at("hm_m")), k.pitch = number(c.at("pitch_rad")), k.roll = number(c.at("roll_rad"));
    k.min_spacing = number(c.at("min_spacing_m")), k.min_x = number(c.at("min_x_m")), k.min_y = number(c.at("min_y_m"));
    k.force = number(c.at("force_N")), k.contact_force = number(c.at("contact_force_N"));
    k.p_max = number(c.at("p_max_Pa")), k.imbalance = number(c.at("imbalance"));
    k.err_hm = number(c.at("err_hm_m")), k.err_pitch = number(c.at("err_pitch_rad"));
    k.err_roll = number(c.at("err_roll_rad"));
    k.grid_nx = c.at("grid_nx").get<int>(), k.grid_ny = c.at("grid_ny").get<int>();
    k.attitude_iterations = c.at("attitude_iterations").get<int>();
    k.reynolds_solves = c.at("reynolds_solves").get<int>();
    k.time = number(c.at("time_s")), k.hm_min = number(c.at("hm_min_m"));
    r.cases.push_back(k);
  }
  return r;
}

SweepCaseRow case_row(const FlyCaseResult& c) {
  SweepCaseRow k;
  k.case_no = c.index, k.variant = c.variant, k.status = c.status, k.ok = c.ok;
  k.radius = c.radius, k.skew_deg = c.skew_deg, k.rpm = c.rpm, k.altitude = c.altitude;
  k.hm = c.attitude.hm, k.pitch = c.attitude.pitch, k.roll = c.attitude.roll;
  k.min_spacing = c.min_fh, k.min_x = c.min_x, k.min_y = c.min_y;
  k.force = c.force, k.contact_force = c.contact_force, k.p_max = c.p_max, k.imbalance = c.imbalance;
  k.err_hm = c.err_hm, k.err_pitch = c.err_pitch, k.err_roll = c.err_roll;
  k.grid_nx = static_cast<int>(c.grid_nx), k.grid_ny = static_cast<int>(c.grid_ny);
  k.attitude_iterations = c.attitude_iterations, k.reynolds_solves = c.reynolds_solves;
  return k;
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// A dynamic run's row: the final state, and the smallest hm of its history (dynamic.csv, SI, hm_m its third column).
SweepCaseRow dynamic_case_row(const DynamicJobResult& r, const std::string& case_path, const fs::path& history) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SweepCaseRow k;
  k.case_no = 1, k.variant = "dynamic", k.ok = r.ok();
  k.status = r.ok() ? std::string("completed") : one_line(fmt::format("{}: {}", to_string(r.status), r.message));
  const DynamicCase c = read_dynamic_case(case_path).dyn;
  k.radius = c.radius, k.skew_deg = c.skew / units::deg, k.rpm = c.disk_speed / units::rpm, k.altitude = c.altitude;
  const auto& s = r.final_state;
  k.hm = s.attitude.hm, k.pitch = s.attitude.pitch, k.roll = s.attitude.roll, k.force = s.loads.force;
  k.min_spacing = k.min_x = k.min_y = k.contact_force = k.p_max = k.imbalance = nan;
  k.err_hm = k.err_pitch = k.err_roll = nan;
  k.grid_nx = static_cast<int>(r.nx), k.grid_ny = static_cast<int>(r.ny);
  k.reynolds_solves = static_cast<int>(r.statistics.coupling_iterations);
  k.time = s.time;
  std::ifstream f(history);
  std::string line;
  std::getline(f, line);  // the header
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string cell;
    for (int col = 0; col < 3 && std::getline(in, cell, ','); ++col)
      if (col == 2) {
        const double hm = std::strtod(cell.c_str(), nullptr);
        if (!(hm >= k.hm_min)) k.hm_min = hm;  // NaN at first
      }
  }
  return k;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw InputError(p.string(), 0, "file", "cannot be written");
}

// Writes a file next to its place and renames it there (readers see the old file or the whole new one).
void write_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + fmt::format(".tmp.{}", ::getpid());
  write_file(tmp, text);
  fs::rename(tmp, p);
}

std::optional<SweepRow> read_row(const fs::path& folder) {
  const fs::path p = folder / "row.json";
  std::ifstream f(p, std::ios::binary);
  if (!f) return std::nullopt;
  try {
    return row_from_json(json::parse(f));
  } catch (const json::exception& e) {
    throw InputError(p.string(), 0, "row", fmt::format("not a sweep row file ({})", e.what()));
  }
}

bool same_values(const std::vector<SweepValue>& a, const std::vector<SweepValue>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].key != b[i].key || a[i].toml != b[i].toml) return false;
  return true;
}

// The row of a finished run, checked to be this plan's run.
std::optional<SweepRow> finished_row(const SweepPlan& plan, const fs::path& folder, int index) {
  auto row = read_row(folder);
  if (row && (row->run != index || !same_values(row->values, plan.runs[static_cast<std::size_t>(index - 1)].values)))
    throw InputError((folder / "row.json").string(), 0, "values",
                     fmt::format("this folder's run {} is not run {} of {} (another plan's output: give another "
                                 "--out, or remove it)",
                                 row->run, index, plan.path));
  return row;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }


}  // namespace

// -------------------- the plan
SweepPlan parse_sweep(const std::string& name, const std::string& text) {
  toml::table doc = detail::parse_toml_document(name, text);
  SweepPlan plan;
  plan.path = name;
  for (const auto& [k, v] : doc) {
    const std::string key(k.str());
    if (key != "sweep" && key != "set" && key != "vary")
      throw InputError(name, detail::line_of(v.source()), key, "unknown table (a sweep has [sweep], [set] and [[vary]])");
  }
  const toml::table* sweep = doc["sweep"].as_table();
  if (!sweep) throw InputError(name, 1, "sweep", "required table [sweep] missing (it names the base case: base = \"...\")");
  for (const auto& [k, v] : *sweep) {
    const std::string key(k.str());
    const int line = detail::line_of(v.source());
    if (key == "base") {
      if (!v.is_string() || v.as_string()->get().empty())
        throw InputError(name, line, "sweep.base", "expected the base case's path as a string");
      plan.base = fs::path(detail::resolve_beside(name, v.as_string()->get())).lexically_normal().string();
    } else if (key == "threads_per_run") {
      if (!v.is_integer() || v.as_integer()->get() < 1 || v.as_integer()->get() > 1024)
        throw InputError(name, line, "sweep.threads_per_run", "expected a whole number from 1 to 1024");
      plan.threads_per_run = static_cast<int>(v.as_integer()->get());
    } else if (key == "keep_outputs") {
      if (!v.is_boolean()) throw InputError(name, line, "sweep.keep_outputs", "expected true or false");
      plan.keep_outputs = v.as_boolean()->get();
    } else {
      throw InputError(name, line, "sweep." + key, "unknown key (known: base, threads_per_run, keep_outputs)");
    }
  }
  if (plan.base.empty()) throw InputError(name, detail::line_of(sweep->source()), "sweep.base", "required key missing: the base case");
  BaseCase base_case;
  try {
    base_case = read_base(plan.base);
  } catch (const InputError& e) {
    throw InputError(name, detail::line_of((*sweep)["base"].node()->source()), "sweep.base",
                     fmt::format("the base case cannot be read: {}", e.what()));
  }
  toml::table base = base_table(base_case);
  plan.dynamic = base_case.dynamic;

  if (const toml::node* set = doc.get("set")) {
    const auto* t = set->as_table();
    if (!t) throw InputError(name, detail::line_of(set->source()), "set", "expected a table of key = value");
    for (const auto& [key, node] : in_file_order(*t)) {
      const int line = detail::line_of(node->source());
      check_key(name, line, key, base, plan.dynamic);
      plan.set.push_back({key, node_toml(name, *node, key), line});
    }
  }

  // Axes: each [[vary]] table zips its keys; the axes multiply, the first varying slowest.
  std::vector<std::vector<std::vector<SweepValue>>> axes;  // axis -> position -> values
  if (const toml::node* vary = doc.get("vary")) {
    const auto* arr = vary->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw InputError(name, detail::line_of(vary->source()), "vary", "expected [[vary]] tables");
    int axis_no = 0;
    for (const auto& an : *arr) {
      ++axis_no;
      const auto& at = *an.as_table();
      std::optional<std::int64_t> samples;
      std::optional<std::mt19937_64> rng;
      if (const toml::node* s = at.get("samples")) {
        if (!s->is_integer() || s->as_integer()->get() < 1 || s->as_integer()->get() > 1000000)
          throw InputError(name, detail::line_of(s->source()), "vary.samples", "expected a whole number from 1 to 1000000");
        samples = s->as_integer()->get();
      }
      if (const toml::node* s = at.get("seed")) {
        if (!s->is_integer() || s->as_integer()->get() < 0)
          throw InputError(name, detail::line_of(s->source()), "vary.seed", "expected a whole number >= 0");
        rng.emplace(static_cast<std::uint64_t>(s->as_integer()->get()));
      }
      std::vector<std::vector<SweepValue>> positions;
      std::string first_key;
      for (const auto& [key, node] : in_file_order(at)) {
        if (key == "samples" || key == "seed") continue;
        const int line = detail::line_of(node->source());
        check_key(name, line, key, base, plan.dynamic);
        if (std::find(plan.keys.begin(), plan.keys.end(), key) != plan.keys.end())
          throw InputError(name, line, key, "varied twice (a key belongs to one [[vary]] table)");
        for (const auto& s : plan.set)
          if (s.key == key) throw InputError(name, line, key, fmt::format("also in [set] (line {})", s.line));
        auto values = axis_values(name, key, *node, samples, rng ? &*rng : nullptr);
        if (samples && values.size() != static_cast<std::size_t>(*samples))
          throw InputError(name, line, key,
                           fmt::format("{} values in a [[vary]] table of samples = {} (its keys are zipped)",
                                       values.size(), *samples));
        if (positions.empty()) {
          positions.resize(values.size());
          first_key = key;
        } else if (values.size() != positions.size()) {
          throw InputError(name, line, key,
                           fmt::format("{} values, but '{}' of the same [[vary]] table has {}: the keys of one "
                                       "table are zipped (put a key in a [[vary]] table of its own to multiply)",
                                       values.size(), first_key, positions.size()));
        }
        for (std::size_t i = 0; i < values.size(); ++i) positions[i].push_back({key, values[i], line});
        plan.keys.push_back(key);
      }
      if (positions.empty())
        throw InputError(name, detail::line_of(at.source()), "vary", fmt::format("[[vary]] table {} varies no key", axis_no));
      axes.push_back(std::move(positions));
    }
  }
  std::size_t total = 1;
  for (const auto& a : axes) {
    total *= a.size();
    if (total > 10000000) throw InputError(name, 0, "vary", "more than 10 million runs");
  }
  for (std::size_t r = 0; r < total; ++r) {
    SweepRun run;
    run.index = static_cast<int>(r) + 1;
    std::size_t rest = r, stride = total;
    for (const auto& a : axes) {
      stride /= a.size();
      const auto& pos = a[rest / stride];
      rest %= stride;
      run.values.insert(run.values.end(), pos.begin(), pos.end());
    }
    plan.runs.push_back(std::move(run));
  }
  return plan;
}

SweepPlan read_sweep(const std::string& path) {
  return parse_sweep(path, detail::slurp(path, "sweep file"));
}

std::string format_plan(const SweepPlan& plan) {
  std::string s = fmt::format("sweep {}: base case {}, {} run(s), {} thread(s) per run\n", plan.path, plan.base,
                              plan.runs.size(), plan.threads_per_run);
  for (const auto& v : plan.set) s += fmt::format("  set {} = {}\n", v.key, v.toml);
  std::vector<std::size_t> width;
  for (const auto& k : plan.keys) width.push_back(k.size());
  for (const auto& r : plan.runs)
    for (std::size_t i = 0; i < r.values.size(); ++i) width[i] = std::max(width[i], r.values[i].text().size());
  s += fmt::format("{:>6}", "run");
  for (std::size_t i = 0; i < plan.keys.size(); ++i) s += fmt::format("  {:>{}}", plan.keys[i], width[i]);
  s += "\n";
  for (const auto& r : plan.runs) {
    s += fmt::format("{:>6}", r.index);
    for (std::size_t i = 0; i < r.values.size(); ++i) s += fmt::format("  {:>{}}", r.values[i].text(), width[i]);
    s += "\n";
  }
  return s;
}

SweepCase make_sweep_case(const SweepPlan& plan, int index) {
  if (index < 1 || static_cast<std::size_t>(index) > plan.runs.size())
    throw ConfigError(fmt::format("sweep run {} out of range 1..{}", index, plan.runs.size()));
  const BaseCase base = read_base(plan.base);
  if (base.dynamic != plan.dynamic)
    throw InputError(plan.base, 0, "sweep.base", "the base case changed its kind since the sweep was read");
  toml::table t = base_table(base);
  std::optional<airbearing::RailFile> rail;
  std::vector<SweepValue> values = plan.set;
  const auto& rv = plan.runs[static_cast<std::size_t>(index) - 1].values;
  values.insert(values.end(), rv.begin(), rv.end());
  for (const auto& v : values) {
    const KeyPath k = resolve_key(v.key, plan.dynamic);
    if (k.target == Target::Geometry) {
      if (!rail) rail = airbearing::read_rail_file(base.rail_path);
      // the rail's crown / camber / twist [m] from a length with its unit
      toml::table one = toml::parse("v = " + v.toml);
      const toml::node& n = *one.get("v");
      double m = 0;
      bool ok = false;
      if (const auto* s = n.as_string()) {
        std::size_t used = 0;
        const std::string& txt = s->get();
        if (auto d = detail::parse_decimal(txt, used)) {
          const auto a = txt.find_first_not_of(" \t", used);
          const std::string u = a == std::string::npos ? std::string() : detail::normalize_unit(txt.substr(a));
          if (const detail::Unit* unit = detail::find_unit(u, detail::Kind::Length);
              unit && unit->kind == detail::Kind::Length) {
            if (auto x = detail::decimal_value(*d, unit->pow10)) m = *x * unit->factor, ok = true;
          }
        }
      }
      if (!ok)
        throw InputError(plan.path, v.line, v.key,
                         fmt::format("run {}: expected a length such as \"20 nm\", found {}", index, v.toml));
      auto& g = rail->geometry;
      (k.geometry == "crown" ? g.crown : k.geometry == "camber" ? g.camber : g.twist) = m;
      continue;
    }
    if (!k.truncate.empty()) {
      if (auto* a = find_node(t, resolve_key(k.truncate, false).parts); a && a->as_array())
        while (a->as_array()->size() > 1) a->as_array()->pop_back();
    }
    assign(t, k.parts, v.toml);
  }
  SweepCase c;
  if (rail) {
    const auto problems = rail->geometry.validate();
    if (!problems.empty())
      throw InputError(plan.path, 0, "crown/camber/twist", fmt::format("run {}: {}", index, problems.front()));
    c.rail_text = airbearing::format_rail_file(rail->geometry, rail->layout, rail->header1, rail->header2);
    t["slider"].as_table()->insert_or_assign("rail", "rail.dat");
  }
  std::ostringstream os;
  os << "# hdisim sweep run " << index << " of " << plan.path << "\n" << t << "\n";
  c.toml = os.str();
  return c;
}

// -------------------- running
int available_cores() {
  int n = 0;
#if defined(__linux__)
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
#endif
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  if (const char* s = std::getenv("SLURM_CPUS_PER_TASK")) {
    const int k = std::atoi(s);
    if (k > 0 && (n <= 0 || k < n)) n = k;
  }
  return std::max(1, n);
}

namespace {
// An exclusive lock on runs/NNNN.lock (flock: released by the kernel when its holder dies, so a killed executor
// leaves no stale lock).
class RunLock {
 public:
  explicit RunLock(const fs::path& p) {
    fd_ = ::open(p.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(p.string(), 0, "lock", "cannot be created (is the output folder writable?)");
    held_ = ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
  }
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "host";
  return h;
}
std::atomic<int> scratch_counter{0};
}  // namespace

std::pair<std::optional<SweepRow>, bool> run_sweep_run(const SweepPlan& plan, const std::string& out, int index,
                                                       bool* busy) {
  if (busy) *busy = false;
  const fs::path runs = fs::path(out) / "runs";
  const std::string name = run_folder_name(index, plan.runs.size());
  const fs::path folder = runs / name;
  if (auto row = finished_row(plan, folder, index)) return {row, false};
  fs::create_directories(runs);
  RunLock lock(runs / (name + ".lock"));
  if (!lock.held()) {
    if (busy) *busy = true;
    return {std::nullopt, false};
  }
  if (auto row = finished_row(plan, folder, index)) return {row, false};  // finished while we waited for the lock
  // Scratch folders of this run left by a killed executor: nobody else holds the lock, they are dead.
  for (const auto& e : fs::directory_iterator(runs))
    if (e.path().filename().string().rfind("." + name + ".", 0) == 0) fs::remove_all(e.path());
  const fs::path scratch =
      runs / fmt::format(".{}.{}.{}.{}", name, host_name(), ::getpid(), scratch_counter.fetch_add(1));
  fs::create_directories(scratch);

  SweepRow row;
  row.run = index;
  row.values = plan.runs[static_cast<std::size_t>(index) - 1].values;
  row.commit = core::program_commit();
  const auto start = std::chrono::steady_clock::now();
  try {
    try {
      const SweepCase c = make_sweep_case(plan, index);
      write_file(scratch / "case.toml", c.toml);
      if (!c.rail_text.empty()) write_file(scratch / "rail.dat", c.rail_text);
      const fs::path job_out = plan.keep_outputs ? scratch : scratch / "job";
      if (plan.dynamic) {
        DynamicJobOptions o;
        o.case_path = (scratch / "case.toml").string();
        o.output_dir = job_out.string();
        o.threads = plan.threads_per_run;
        const DynamicJobResult r = run_dynamic_job(o);
        row.cases.push_back(dynamic_case_row(r, o.case_path, job_out / "dynamic.csv"));
        row.ok = r.ok();
        row.message = row.cases.back().status;
      } else {
        FlyJobOptions o;
        o.folder = (scratch / "case.toml").string();
        o.output_dir = job_out.string();
        o.solver.threads = plan.threads_per_run;
        const FlyJobResult r = run_fly_job(o);
        row.ok = !r.cases.empty();
        row.message = r.cases.empty() ? "no run in the case" : "converged";
        for (const auto& fc : r.cases) {
          row.cases.push_back(case_row(fc));
          if (!fc.ok && row.ok) row.ok = false, row.message = one_line(fc.status);
        }
      }
      if (!plan.keep_outputs) fs::remove_all(job_out);
    } catch (const Error& e) {
      row.ok = false, row.message = one_line(fmt::format("failed: {}", e.what()));
    } catch (const std::bad_alloc&) {
      row.ok = false, row.message = "failed: out of memory";
    }
    row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file(scratch / "row.json", to_json(row).dump(1) + "\n");
  } catch (...) {  // interrupted (or the disk failed): the run stays unfinished, its scratch goes
    std::error_code ec;
    fs::remove_all(scratch, ec);
    throw;
  }
  // Publish: a directory rename is atomic; the lock makes a second publisher impossible (if the file system's
  // locks do not work, the first rename wins and this copy is dropped).
  std::error_code ec;
  fs::rename(scratch, folder, ec);
  if (ec) {
    fs::remove_all(scratch, ec);
    if (auto other = finished_row(plan, folder, index)) return {other, false};
    throw InputError(folder.string(), 0, "run", "cannot publish the run's folder");
  }
  return {row, true};
}

SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options) {
  if (options.tasks < 1 || options.task < 0 || options.task >= options.tasks)
    throw ConfigError(fmt::format("sweep task {} of {}: expected 0 <= task < tasks", options.task, options.tasks));
  std::vector<int> mine;
  for (const auto& r : plan.runs)
    if ((r.index - 1) % options.tasks == options.task) mine.push_back(r.index);
  const int workers = std::max(
      1, std::min(static_cast<int>(std::max<std::size_t>(mine.size(), 1)),
                  options.workers > 0 ? options.workers : available_cores() / plan.threads_per_run));
  fs::create_directories(fs::path(options.out) / "runs");
  SweepRunSummary sum;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex m;
  std::exception_ptr first_error;
  auto work = [&]() {
    while (!stop) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size()) return;
      try {
        bool busy = false;
        auto [row, ran] = run_sweep_run(plan, options.out, mine[i], &busy);
        std::lock_guard<std::mutex> g(m);
        if (busy) ++sum.busy;
        if (row) {
          ran ? ++sum.ran : ++sum.skipped;
          if (ran && !row->ok) ++sum.failed;
          if (options.on_row) options.on_row(*row, ran);
        }
      } catch (...) {
        std::lock_guard<std::mutex> g(m);
        if (!first_error) first_error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return sum;
}

// -------------------- the table
SweepTable collect_sweep(const SweepPlan& plan, const std::string& out) {
  SweepTable t;
  t.keys = plan.keys;
  for (const auto& r : plan.runs) {
    auto row = finished_row(plan, fs::path(out) / "runs" / run_folder_name(r.index, plan.runs.size()), r.index);
    if (row)
      t.rows.push_back(std::move(*row));
    else
      ++t.missing;
  }
  std::map<std::string, std::vector<int>> others;  // commit -> runs
  for (const auto& r : t.rows)
    if (r.commit != core::program_commit()) others[r.commit.empty() ? "unknown" : r.commit].push_back(r.run);
  for (const auto& [commit, runs] : others) {
    std::string list;
    for (std::size_t i = 0; i < runs.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(runs[i]);
    if (runs.size() > 10) list += fmt::format(" and {} more", runs.size() - 10);
    t.warnings.push_back(fmt::format("run(s) {} were run by another build (commit {}, this is {}): builds may differ "
                                     "in the last digits",
                                     list, commit, core::program_commit()));
  }
  return t;
}

namespace {
const char* kCaseColumns[] = {"case",          "variant",         "radius_m",  "skew_deg",     "rpm",
                              "altitude_m",    "hm_m",            "pitch_rad", "roll_rad",     "min_spacing_m",
                              "min_x_m",       "min_y_m",         "force_N",   "contact_force_N", "p_max_Pa",
                              "imbalance",     "err_hm_m",        "err_pitch_rad", "err_roll_rad", "grid_nx",
                              "grid_ny",       "attitude_iterations", "reynolds_solves", "time_s", "hm_min_m"};
}

std::string SweepTable::csv(bool with_wall_time) const {
  std::string s = "run";
  for (const auto& k : keys) s += "," + csv_field(k);
  s += ",status,message";
  for (const char* c : kCaseColumns) s += std::string(",") + c;
  if (with_wall_time) s += ",wall_s";
  s += "\n";
  for (const auto& r : rows) {
    std::string head = std::to_string(r.run);
    for (const auto& v : r.values) head += "," + csv_field(v.text());
    auto tail = [&](std::string& line) {
      if (with_wall_time) line += "," + csv_number(r.wall_seconds);
      s += line + "\n";
    };
    if (r.cases.empty()) {
      std::string line = head + ",failed," + csv_field(r.message);
      for (std::size_t i = 0; i < std::size(kCaseColumns); ++i) line += ",";
      tail(line);
    }
    for (const auto& c : r.cases) {
      std::string line = head + "," + (c.ok ? "ok" : "failed") + "," + csv_field(c.status);
      line += fmt::format(",{},{}", c.case_no, csv_field(c.variant));
      for (double v : {c.radius, c.skew_deg, c.rpm, c.altitude, c.hm, c.pitch, c.roll, c.min_spacing, c.min_x,
                       c.min_y, c.force, c.contact_force, c.p_max, c.imbalance, c.err_hm, c.err_pitch, c.err_roll})
        line += "," + csv_number(v);
      line += fmt::format(",{},{},{},{}", c.grid_nx, c.grid_ny, c.attitude_iterations, c.reynolds_solves);
      line += "," + csv_number(c.time) + "," + csv_number(c.hm_min);
      tail(line);
    }
  }
  return s;
}

std::string SweepTable::json(bool with_wall_time) const {
  nlohmann::json rows_j = nlohmann::json::array();
  for (const auto& r : rows) {
    auto base = nlohmann::json::object();
    base["run"] = r.run;
    auto params = nlohmann::json::object();
    for (const auto& v : r.values) params[v.key] = v.text();
    base["parameters"] = params;
    if (with_wall_time) base["wall_s"] = r.wall_seconds;
    if (r.cases.empty()) {
      auto j = base;
      j["status"] = "failed", j["message"] = r.message;
      rows_j.push_back(j);
    }
    for (const auto& c : r.cases) {
      auto j = base;
      SweepRow one;
      one.cases = {c};
      auto full = to_json(one)["cases"][0];
      j["status"] = c.ok ? "ok" : "failed";
      j["message"] = c.status;
      for (auto it = full.begin(); it != full.end(); ++it)
        if (it.key() != "status" && it.key() != "ok") j[it.key()] = it.value();
      rows_j.push_back(j);
    }
  }
  nlohmann::json doc;
  doc["program"] = core::program_name();
  doc["commit"] = core::program_commit();
  doc["warnings"] = warnings;
  doc["keys"] = keys;
  doc["runs_finished"] = rows.size();
  doc["runs_missing"] = missing;
  doc["rows"] = rows_j;
  return doc.dump(1) + "\n";
}

std::vector<std::string> write_sweep_table(const SweepTable& table, const std::string& out, bool with_wall_time) {
  fs::create_directories(out);
  const fs::path csv = fs::path(out) / "results.csv", js = fs::path(out) / "results.json";
  write_atomically(csv, table.csv(with_wall_time));
  write_atomically(js, table.json(with_wall_time));
  return {csv.string(), js.string()};
}

std::string format_slurm_script(const SweepPlan& plan, const SlurmScriptOptions& o) {
  if (o.tasks < 1) throw ConfigError("slurm script: expected at least one array task");
  std::string s = "#!/bin/bash\n";
  s += fmt::format("# hdisim sweep {} ({} runs) as a Slurm job array: task t runs the runs i with (i - 1) % {} = t,\n"
                   "# each writes its own runs/NNNN folders; afterwards: hdi sweep collect {} --out {}\n",
                   plan.path, plan.runs.size(), o.tasks, o.sweep, o.out);
  s += fmt::format("#SBATCH --job-name={}\n", o.job_name);
  s += fmt::format("#SBATCH --array=0-{}\n", o.tasks - 1);
  s += "#SBATCH --ntasks=1\n";
  s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  s += fmt::format("#SBATCH --output={}/slurm/task-%a.out\n", o.out);
  for (const auto& l : o.sbatch_lines) s += fmt::format("#SBATCH {}\n", l);
  s += "set -eu\n";
  auto quoted = [](const std::string& p) {  // a shell word: single quotes, a ' inside as '\''
    std::string q = "'";
    for (char c : p) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  s += fmt::format("exec {} sweep run {} --out {} --executor local --task \"$SLURM_ARRAY_TASK_ID\" --tasks {} "
                   "--workers {}\n",
                   quoted(o.hdi), quoted(o.sweep), quoted(o.out), o.tasks,
                   std::max(1, o.cpus_per_task / plan.threads_per_run));
  return s;
}

}  // namespace hdi::simulation
