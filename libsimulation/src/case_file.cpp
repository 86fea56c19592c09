#include "hdi/simulation/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;

namespace {

// -------------------- units
// Quantity kinds of the case file; every dimensional key has one, and its value must carry a unit of that
// kind.
enum class Kind {
  Length,
  Angle,
  Force,
  Torque,
  Pressure,
  Viscosity,
  Speed,
  AngularStiffness,
  PerArea,
  Energy,
  EnergyLength6,
  Voltage,
  Temperature,
  Percent
};

// How messages name a kind, and an example value of it (in the order of Kind).
struct KindText {
  const char* name;
  const char* example;
};
const KindText& kind_text(Kind k) {
  static constexpr KindText text[] = {
      {"a length", "5 nm"},
      {"an angle", "100 urad"},
      {"a force", "0.8 g"},
      {"a torque", "0.32 uN*m"},
      {"a pressure", "101325 Pa"},
      {"a viscosity", "1.806e-5 Pa*s"},
      {"a rotational speed", "10000 rpm"},
      {"an angular stiffness", "17.45 uN*m/rad"},
      {"a number per area", "1e12 m^-2"},
      {"an energy", "1e-19 J"},
      {"an energy times length^6", "1e-76 J*m^6"},
      {"a voltage", "0 V"},
      {"a temperature", "25 degC"},
      {"a percentage", "50 %"},
  };
  static_assert(std::size(text) == static_cast<std::size_t>(Kind::Percent) + 1);
  return text[static_cast<std::size_t>(k)];
}
const char* kind_name(Kind k) {
  return kind_text(k).name;
}
const char* kind_example(Kind k) {
  return kind_text(k).example;
}

// A unit: a value written in it is number * 10^pow10 * factor in its kind's reference unit. Units of one kind
// that share the factor differ by a power of ten only, and converting between them is done on the decimal
// digits, so "27 mm" gives exactly the double that "0.027" gives.
struct Unit {
  std::string_view name;
  Kind kind;
  int pow10;
  double factor;
};

// Force reference: N; gram- and kilogram-force as engineers quote loads (run.dat's f0 is in kilogram-force).
constexpr double kgf = units::kg_force;
// clang-format off
const Unit kUnits[] = {
    {"m", Kind::Length, 0, 1.0}, {"km", Kind::Length, 3, 1.0}, {"mm", Kind::Length, -3, 1.0},
    {"um", Kind::Length, -6, 1.0}, {"nm", Kind::Length, -9, 1.0},
    {"rad", Kind::Angle, 0, 1.0}, {"mrad", Kind::Angle, -3, 1.0}, {"urad", Kind::Angle, -6, 1.0},
    {"deg", Kind::Angle, 0, units::deg},
    {"N", Kind::Force, 0, 1.0}, {"mN", Kind::Force, -3, 1.0}, {"uN", Kind::Force, -6, 1.0},
    {"g", Kind::Force, -3, kgf}, {"gf", Kind::Force, -3, kgf}, {"kg", Kind::Force, 0, kgf},
    {"kgf", Kind::Force, 0, kgf},
    {"N*m", Kind::Torque, 0, 1.0}, {"Nm", Kind::Torque, 0, 1.0}, {"mN*m", Kind::Torque, -3, 1.0},
    {"uN*m", Kind::Torque, -6, 1.0}, {"uNm", Kind::Torque, -6, 1.0},
    {"Pa", Kind::Pressure, 0, 1.0}, {"kPa", Kind::Pressure, 3, 1.0}, {"MPa", Kind::Pressure, 6, 1.0},
    {"GPa", Kind::Pressure, 9, 1.0}, {"atm", Kind::Pressure, 0, 101325.0},
    {"Pa*s", Kind::Viscosity, 0, 1.0}, {"mPa*s", Kind::Viscosity, -3, 1.0},
    {"uPa*s", Kind::Viscosity, -6, 1.0}, {"N*s/m^2", Kind::Viscosity, 0, 1.0},
    {"rpm", Kind::Speed, 0, 1.0},
    {"N*m/rad", Kind::AngularStiffness, 0, 1.0}, {"mN*m/rad", Kind::AngularStiffness, -3, 1.0},
    {"uN*m/rad", Kind::AngularStiffness, -6, 1.0}, {"uNm/rad", Kind::AngularStiffness, -6, 1.0},
    {"N*m/deg", Kind::AngularStiffness, 0, 1.0 / units::deg},
    {"uN*m/deg", Kind::AngularStiffness, -6, 1.0 / units::deg},
    {"m^-2", Kind::PerArea, 0, 1.0}, {"1/m^2", Kind::PerArea, 0, 1.0}, {"mm^-2", Kind::PerArea, 6, 1.0},
    {"1/mm^2", Kind::PerArea, 6, 1.0}, {"um^-2", Kind::PerArea, 12, 1.0}, {"1/um^2", Kind::PerArea, 12, 1.0},
    {"J", Kind::Energy, 0, 1.0}, {"J*m^6", Kind::EnergyLength6, 0, 1.0},
    {"V", Kind::Voltage, 0, 1.0}, {"mV", Kind::Voltage, -3, 1.0},
    {"degC", Kind::Temperature, 0, 1.0}, {"%", Kind::Percent, 0, 1.0},
};
// clang-format on

const Unit* find_unit(std::string_view name) {
  for (const auto& u : kUnits)
    if (u.name == name) return &u;
  return nullptr;
}
const Unit& unit(std::string_view name) {
  const Unit* u = find_unit(name);
  if (!u) throw std::logic_error(fmt::format("case_file: unit '{}' is not in the table", name));
  return *u;
}
std::string unit_list(Kind k) {
  std::string s;
  for (const auto& u : kUnits)
    if (u.kind == k) s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

// Spelling variants: micro sign or Greek mu for 'u', degree sign for "degC", middle dot or spaces for '*'.
std::string normalize_unit(std::string_view raw) {
  std::string s;
  for (std::size_t i = 0; i < raw.size();) {
    const auto rest = raw.substr(i);
    if (rest.starts_with("\u00B5") || rest.starts_with("\u03BC")) {
      s += 'u', i += 2;
    } else if (rest.starts_with("\u00B0C")) {
      s += "degC", i += 3;
    } else if (rest.starts_with("\u00B7")) {
      s += '*', i += 2;
    } else if (rest[0] == ' ' || rest[0] == '\t') {
      while (i < raw.size() && (raw[i] == ' ' || raw[i] == '\t')) ++i;
      s += '*';
    } else {
      s += rest[0], ++i;
    }
  }
  return s;
}

// -------------------- decimals
// A decimal number as written: value = (-1)^negative * digits * 10^exponent.
struct Decimal {
  bool negative = false;
  std::string digits;
  long exponent = 0;
};

// Parses the longest decimal number at the start of s ([+-] digits [. digits] [e [+-] digits]); `used` is its
// length.
std::optional<Decimal> parse_decimal(std::string_view s, std::size_t& used) {
  Decimal d;
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) d.negative = s[i] == '-', ++i;
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) d.digits += s[i++], ++int_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) d.digits += s[i++], ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return std::nullopt;
  d.exponent = -static_cast<long>(frac_digits);
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    bool neg = false;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) neg = s[j] == '-', ++j;
    long e = 0;
    std::size_t ndig = 0;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) {
      if (e < 100000) e = e * 10 + (s[j] - '0');  // saturates: anything this large is out of range anyway
      ++j, ++ndig;
    }
    if (ndig == 0) return std::nullopt;
    d.exponent += neg ? -e : e;
    i = j;
  }
  used = i;
  return d;
}

// The double nearest to d * 10^shift (correctly rounded), or nullopt if it is out of the double range.
std::optional<double> decimal_value(const Decimal& d, long shift) {
  const std::string s = d.digits + "e" + std::to_string(d.exponent + shift);
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    // from_chars reports underflow as out of range too: a value below the smallest double is zero.
    bool all_zero = std::all_of(d.digits.begin(), d.digits.end(), [](char c) { return c == '0'; });
    if (all_zero || (r.ec == std::errc::result_out_of_range && d.exponent + shift < 0))
      v = 0;
    else
      return std::nullopt;
  }
  return d.negative ? -v : v;
}

// Shortest decimal text of v * 10^shift that reads back as v when shifted back: positional from 1e-4 to below
// 1e6 (like %g), otherwise scientific with an "e" exponent. Valid as a TOML number too (positional integers
// stay far inside TOML's 64-bit integers).
std::string render(double v, int shift) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string_view t(buf, static_cast<std::size_t>(r.ptr - buf));
  std::string sign;
  if (!t.empty() && t[0] == '-') sign = "-", t.remove_prefix(1);
  const auto epos = t.find('e');
  std::string digits;
  for (char c : t.substr(0, epos))
    if (c != '.') digits += c;
  long e10 = std::stol(std::string(t.substr(epos + 1))) + shift;  // scientific exponent of the first digit
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  if (digits == "0") return sign + "0";
  const long n = static_cast<long>(digits.size());
  if (e10 >= -4 && e10 < 6) {
    const long p = e10 + 1;  // digits before the decimal point
    if (p <= 0) return sign + "0." + std::string(static_cast<std::size_t>(-p), '0') + digits;
    if (p >= n) return sign + digits + std::string(static_cast<std::size_t>(p - n), '0');
    return sign + digits.substr(0, static_cast<std::size_t>(p)) + "." +
           digits.substr(static_cast<std::size_t>(p));
  }
  return sign + digits.substr(0, 1) + (n > 1 ? "." + digits.substr(1) : std::string()) + "e" +
         std::to_string(e10);
}

// -------------------- text helpers
bool valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size() || (n == 2 && c < 0xC2) || (n == 4 && c > 0xF4)) return false;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    if (n == 3) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0)) return false;  // overlong, surrogates
    }
    if (n == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      if ((c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90)) return false;
    }
    i += n;
  }
  return true;
}
// TOML text is UTF-8; run.dat text (headers, comments) is often Latin-1 (the reference files are), so text
// that is not valid UTF-8 is taken as Latin-1 and transcoded.
std::string to_utf8(std::string_view s) {
  if (valid_utf8(s)) return std::string(s);
  std::string out;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80)
      out += ch;
    else
      out += static_cast<char>(0xC0 | (c >> 6)), out += static_cast<char>(0x80 | (c & 0x3F));
  }
  return out;
}
// The other way, for text going into a run.dat: the reference's files are Latin-1, so UTF-8 text whose characters
// all lie in Latin-1 is written in it (a µ becomes the one byte 0xB5 the CML tools show as µ); text with other
// characters stays UTF-8.
std::string to_latin1(const std::string& s) {
  if (!valid_utf8(s)) return s;
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      out += s[i++];
    } else if (c == 0xC2 || c == 0xC3) {
      out += static_cast<char>(((c & 0x1F) << 6) | (static_cast<unsigned char>(s[i + 1]) & 0x3F));
      i += 2;
    } else {
      return s;  // a character beyond Latin-1
    }
  }
  return out;
}
std::string toml_string(std::string_view raw) {
  const std::string s = to_utf8(raw);
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7F)
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        else
          out += ch;
    }
  }
  return out + "\"";
}
// Multi-line text as a TOML multi-line literal string when it can be one (kept readable), else a basic
// string.
std::string toml_text(std::string_view raw) {
  const std::string s = to_utf8(raw);
  bool literal = s.find('\n') != std::string::npos && s.find("'''") == std::string::npos && s.back() != '\'';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && ch != '\n' && ch != '\t') || c == 0x7F) literal = false;
  }
  return literal ? "'''\n" + s + "'''" : toml_string(s);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}
int line_of(const toml::source_region& r) {
  return static_cast<int>(r.begin.line);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// -------------------- reading
// One TOML table of the case: typed reads by key (each key asked for becomes a known key), then finish()
// refuses every key that was never asked for, naming it and its line.
class Section {
 public:
  Section(const std::string& file, const toml::table* table, std::string path)
      : file_(&file), t_(table), path_(std::move(path)) {}
  bool present() const { return t_ != nullptr; }
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  int line() const { return t_ ? line_of(t_->source()) : 0; }
  InputError error(const toml::node& n, std::string_view key, const std::string& problem) const {
    return InputError(*file_, line_of(n.source()), key_path(key), problem);
  }
  InputError missing(std::string_view key, const std::string& what) const {
    return InputError(
        *file_, line(), key_path(key),
        fmt::format("required key missing{}: {}", path_.empty() ? "" : fmt::format(" in [{}]", path_), what));
  }

  const toml::node* get(std::string_view key) {
    known_.emplace_back(key);
    return t_ ? t_->get(key) : nullptr;
  }
  Section table(std::string_view key) {
    const toml::node* n = get(key);
    if (n && !n->is_table()) throw error(*n, key, fmt::format("expected a table, found {}", type_name(*n)));
    return Section(*file_, n ? n->as_table() : nullptr, key_path(key));
  }
  const toml::array* array(std::string_view key) {
    const toml::node* n = get(key);
    if (n && !n->is_array()) throw error(*n, key, fmt::format("expected an array, found {}", type_name(*n)));
    return n ? n->as_array() : nullptr;
  }

  // A dimensional value: a string "<number> <unit>" with a unit of the file unit's kind, converted to it.
  double quantity_of(const toml::node& n, std::string_view key, std::string_view file_unit) const {
    const Unit& f = unit(file_unit);
    const std::string expect = fmt::format("{} such as \"{}\" (units: {})", kind_name(f.kind),
                                           kind_example(f.kind), unit_list(f.kind));
    if (n.is_integer() || n.is_floating_point())
      throw error(
          n, key,
          fmt::format("a number without a unit; expected {}, written as a string with its unit", expect));
    if (!n.is_string()) throw error(n, key, fmt::format("expected {}, found {}", expect, type_name(n)));
    const std::string& s = n.as_string()->get();
    std::string_view text(s);
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    std::size_t used = 0;
    auto d = parse_decimal(text, used);
    if (!d) throw error(n, key, fmt::format("'{}' does not start with a number; expected {}", s, expect));
    std::string_view rest = text.substr(used);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    const std::string uname = normalize_unit(rest);
    if (uname.empty()) throw error(n, key, fmt::format("'{}' has no unit; expected {}", s, expect));
    const Unit* u = find_unit(uname);
    if (!u) throw error(n, key, fmt::format("unknown unit '{}' in '{}'; expected {}", uname, s, expect));
    if (u->kind != f.kind)
      throw error(n, key,
                  fmt::format("'{}' is {} unit, but {} is {} (units: {})", uname, kind_name(u->kind),
                              key_path(key), kind_name(f.kind), unit_list(f.kind)));
    auto v = decimal_value(*d, u->pow10 - f.pow10);
    if (v && u->factor != f.factor) *v = *v * u->factor / f.factor;
    if (!v || !std::isfinite(*v)) throw error(n, key, fmt::format("'{}' is out of range", s));
    return *v;
  }
  void quantity(std::string_view key, std::string_view file_unit, double& out) {
    if (const toml::node* n = get(key)) out = quantity_of(*n, key, file_unit);
  }
  std::vector<double> quantities(std::string_view key, std::string_view file_unit, bool required,
                                 const std::string& what) {
    const toml::array* a = array(key);
    if (!a) {
      if (required) throw missing(key, what);
      return {};
    }
    std::vector<double> v;
    for (std::size_t i = 0; i < a->size(); ++i)
      v.push_back(quantity_of(*a->get(i), fmt::format("{}[{}]", key, i + 1), file_unit));
    return v;
  }

  // A dimensionless value: a plain TOML number (integer or float).
  double number_of(const toml::node& n, std::string_view key) const {
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    if (n.is_floating_point()) {
      const double v = n.as_floating_point()->get();
      if (!std::isfinite(v)) throw error(n, key, "expected a finite number");
      return v;
    }
    if (n.is_string())
      throw error(n, key,
                  fmt::format("expected a plain number (this value has no unit), found the string \"{}\"",
                              n.as_string()->get()));
    throw error(n, key, fmt::format("expected a number, found {}", type_name(n)));
  }
  void number(std::string_view key, double& out) {
    if (const toml::node* n = get(key)) out = number_of(*n, key);
  }
  std::vector<double> numbers(std::string_view key) {
    std::vector<double> v;
    if (const toml::array* a = array(key))
      for (std::size_t i = 0; i < a->size(); ++i)
        v.push_back(number_of(*a->get(i), fmt::format("{}[{}]", key, i + 1)));
    return v;
  }

  long integer_of(const toml::node& n, std::string_view key, long lo, long hi) const {
    if (!n.is_integer()) throw error(n, key, fmt::format("expected an integer, found {}", type_name(n)));
    const auto v = n.as_integer()->get();
    if (v < lo || v > hi)
      throw error(n, key, fmt::format("expected an integer in [{}, {}], found {}", lo, hi, v));
    return static_cast<long>(v);
  }
  template <class Int>
  void integer(std::string_view key, Int& out, long lo = std::numeric_limits<int>::min(),
               long hi = std::numeric_limits<int>::max()) {
    if (const toml::node* n = get(key)) out = static_cast<Int>(integer_of(*n, key, lo, hi));
  }
  std::vector<long> integers(std::string_view key) {
    std::vector<long> v;
    if (const toml::array* a = array(key))
      for (std::size_t i = 0; i < a->size(); ++i)
        v.push_back(integer_of(*a->get(i), fmt::format("{}[{}]", key, i + 1),
                               std::numeric_limits<long>::min(), std::numeric_limits<long>::max()));
    return v;
  }

  // An on/off switch: true / false, or the run.dat integer.
  void flag(std::string_view key, int& out) {
    const toml::node* n = get(key);
    if (!n) return;
    if (n->is_boolean())
      out = n->as_boolean()->get() ? 1 : 0;
    else if (n->is_integer())
      out = static_cast<int>(
          integer_of(*n, key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    else
      throw error(*n, key, fmt::format("expected true or false, found {}", type_name(*n)));
  }
  // An enumeration: one of the words (the word's index is the run.dat code), or the run.dat integer code
  // itself. With `strict`, integers outside the words are refused (the run.dat reader refuses them too).
  void choice(std::string_view key, int& out, const std::vector<std::string_view>& words, bool strict) {
    const toml::node* n = get(key);
    if (!n) return;
    std::string list;
    for (auto w : words) list += (list.empty() ? "\"" : ", \"") + std::string(w) + "\"";
    if (n->is_string()) {
      const auto& s = n->as_string()->get();
      auto it = std::find(words.begin(), words.end(), s);
      if (it == words.end())
        throw error(*n, key, fmt::format("unknown value \"{}\"; expected one of {}", s, list));
      out = static_cast<int>(it - words.begin());
    } else if (n->is_integer()) {
      out = strict ? static_cast<int>(integer_of(*n, key, 0, static_cast<long>(words.size()) - 1))
                   : static_cast<int>(integer_of(*n, key, std::numeric_limits<int>::min(),
                                                 std::numeric_limits<int>::max()));
    } else {
      throw error(*n, key, fmt::format("expected one of {}, found {}", list, type_name(*n)));
    }
  }
  void text(std::string_view key, std::string& out) {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_string()) throw error(*n, key, fmt::format("expected a string, found {}", type_name(*n)));
    out = n->as_string()->get();
  }

  // Refuses keys never asked for (typos), the first one by line, suggesting the nearest known key.
  void finish() const {
    if (!t_) return;
    const toml::key* worst = nullptr;
    for (auto&& [k, v] : *t_) {
      if (std::find(known_.begin(), known_.end(), k.str()) != known_.end()) continue;
      if (!worst || line_of(k.source()) < line_of(worst->source())) worst = &k;
    }
    if (!worst) return;
    std::string hint, list;
    std::size_t best = 3;
    for (const auto& kn : known_) {
      list += (list.empty() ? "" : ", ") + kn;
      const auto d = edit_distance(kn, worst->str());
      if (d < best) best = d, hint = fmt::format(" (did you mean '{}'?)", kn);
    }
    throw InputError(*file_, line_of(worst->source()), key_path(worst->str()),
                     fmt::format("unknown key{}; known keys {}: {}", hint,
                                 path_.empty() ? "at the top level" : fmt::format("in [{}]", path_), list));
  }

 private:
  const std::string* file_;
  const toml::table* t_;
  std::string path_;
  std::vector<std::string> known_;
};

// Elements of an array of tables (positions, refinement regions): each one a Section named key[i].
template <class F>
void for_each_table(Section& parent, const toml::array* a, std::string_view key, const std::string& file,
                    F&& f) {
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& n = *a->get(i);
    const std::string name = fmt::format("{}[{}]", key, i + 1);
    if (!n.is_table()) throw parent.error(n, name, fmt::format("expected a table, found {}", type_name(n)));
    Section s(file, n.as_table(), parent.key_path(name));
    f(s, n);
    s.finish();
  }
}

// The words of the enumerations; a word's index is its run.dat code.
const std::vector<std::string_view> kSolve = {"fixed_attitude", "fly_height", "geometry"};
const std::vector<std::string_view> kInitialGrid = {"geometric_series", "existing"};
const std::vector<std::string_view> kScheme = {"upwind", "hybrid", "power_law"};
const std::vector<std::string_view> kSlip = {"continuum", "first_order", "second_order", "fukui_kaneko"};
const std::vector<std::string_view> kContact = {"none", "greenwood_williamson", "elastic_plastic"};
const std::vector<std::string_view> kWidthScaling = {"fixed", "proportional"};
// [models] gravity: the reference's 9.81 m/s^2 or standard gravity 9.80665 m/s^2.
const std::vector<std::string_view> kGravity = {"reference", "standard"};

// The dotted key on a line of TOML text (for messages about malformed TOML): the last table header before it
// plus the key of "key = ..." on the line, or the header on the line itself.
std::string key_at_line(const std::string& text, int line) {
  std::istringstream in(text);
  std::string table, l;
  auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t\r");
    const auto b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  auto header = [&](const std::string& t) -> std::optional<std::string> {
    if (t.empty() || t[0] != '[') return std::nullopt;
    const auto close = t.find(']');
    if (close == std::string::npos) return std::nullopt;
    std::string h = t.substr(0, close);
    h.erase(0, h.find_first_not_of("[ \t"));
    return trim(h);
  };
  for (int k = 1; std::getline(in, l); ++k) {
    const std::string t = trim(l);
    if (k == line) {
      if (auto h = header(t)) return *h;
      const auto eq = t.find('=');
      std::string key = eq == std::string::npos ? std::string() : trim(t.substr(0, eq));
      if (key.empty() || key.find_first_of("\"'[{#") != std::string::npos) return table;
      return table.empty() ? key : table + "." + key;
    }
    if (auto h = header(t)) table = *h;
  }
  return table;
}

std::string slurp(const std::string& path, const char* what) {
  return hdi::core::read_text_file(path, what);
}

std::string resolve_beside(const std::string& case_path, const std::string& file) {
  const fs::path f(file);
  if (f.is_absolute()) return file;
  return (fs::path(case_path).parent_path() / f).string();
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// -------------------- writing
class Writer {
 public:
  std::string out;
  void comment(std::string_view text) { out += fmt::format("# {}\n", text); }
  void table(std::string_view name) { out += fmt::format("\n[{}]\n", name); }
  void line(std::string_view key, const std::string& value, std::string_view note = {}) {
    std::string s = fmt::format("{} = {}", key, value);
    if (!note.empty()) s += std::string(s.size() < 38 ? 38 - s.size() : 1, ' ') + "# " + std::string(note);
    out += s + "\n";
  }
  static std::string number(double v, std::string_view key) {
    if (!std::isfinite(v))
      throw ConfigError(fmt::format("case file: {} = {} cannot be written (not finite)", key, v));
    return render(v, 0);
  }
  // v is in file_unit; written in display_unit (same factor, so the conversion is a power of ten on the
  // digits).
  static std::string quantity(double v, std::string_view file_unit, std::string_view display_unit,
                              std::string_view key) {
    const Unit& f = unit(file_unit);
    const Unit& d = unit(display_unit);
    if (f.kind != d.kind || f.factor != d.factor)
      throw std::logic_error(fmt::format("case_file: {} cannot be shown in {}", file_unit, display_unit));
    if (!std::isfinite(v))
      throw ConfigError(fmt::format("case file: {} = {} cannot be written (not finite)", key, v));
    return fmt::format("\"{} {}\"", render(v, f.pow10 - d.pow10), d.name);
  }
  static std::string quantities(const std::vector<double>& v, std::string_view file_unit,
                                std::string_view display, std::string_view key) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + quantity(x, file_unit, display, key);
    return "[" + s + "]";
  }
  static std::string numbers(const std::vector<double>& v, std::string_view key) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + number(x, key);
    return "[" + s + "]";
  }
  static std::string integers(const std::vector<long>& v) {
    std::string s;
    for (long x : v) s += (s.empty() ? "" : ", ") + std::to_string(x);
    return "[" + s + "]";
  }
  static std::string flag(int v) { return v == 0 ? "false" : v == 1 ? "true" : std::to_string(v); }
  static std::string word(int v, const std::vector<std::string_view>& words) {
    if (v >= 0 && static_cast<std::size_t>(v) < words.size())
      return fmt::format("\"{}\"", words[static_cast<std::size_t>(v)]);
    return std::to_string(v);
  }
};

}  // namespace

// The first and the last line of a case that format_case_toml wrote.
constexpr std::string_view kCaseFirstLine = "# hdisim case: the content of a CML Air run.dat";
constexpr std::string_view kEndOfCase = "# end of case";

// -------------------- public API
bool is_toml_name(const std::string& path) {
  return lower(fs::path(path).extension().string()) == ".toml";
}
bool is_run_dat_name(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  return name == "run.dat" || lower(fs::path(path).extension().string()) == ".dat";
}

CaseFile parse_case_toml(const std::string& name, const std::string& text) {
  toml::table doc;
  try {
    doc = toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    const int line = line_of(e.source());
    throw InputError(name, line, key_at_line(text, line), fmt::format("malformed TOML: {}", e.description()));
  }
  CaseFile c;
  RunFile& f = c.run;
  Section root(name, &doc, "");

  {
    Section s = root.table("case");
    if (const toml::array* h = s.array("header")) {
      if (h->size() != 2 || !h->get(0)->is_string() || !h->get(1)->is_string())
        throw s.error(*h, "header", "expected the two header lines of run.dat as two strings");
      for (std::size_t i = 0; i < 2; ++i)
        if (h->get(i)->as_string()->get().find_first_of("\r\n") != std::string::npos)
          throw s.error(*h->get(i), fmt::format("header[{}]", i + 1),
                        "a header line cannot hold a line break");
      f.header1 = to_latin1(h->get(0)->as_string()->get());
      f.header2 = to_latin1(h->get(1)->as_string()->get());
    }
    s.text("comments", f.comments);
    f.comments = to_latin1(f.comments);
    s.finish();
  }
  {
    Section s = root.table("slider");
    s.text("rail", c.rail_file);
    if (const toml::node* n = s.get("rail"); n && c.rail_file.empty())
      throw s.error(*n, "rail", "empty file name");
    s.finish();
  }
  {
    Section s = root.table("solution");
    s.choice("solve", f.isolv, kSolve, true);
    s.flag("stiffness", f.istiff);
    s.choice("initial_grid", f.ioldg, kInitialGrid, false);
    s.flag("adaptive_grid", f.iadpt);
    s.flag("save_pressure", f.isave);
    s.finish();
  }
  {
    Section s = root.table("initial_attitude");
    s.quantity("hm", "m", f.hm);
    s.quantity("pitch", "rad", f.pitch);
    s.quantity("roll", "rad", f.roll);
    s.finish();
  }
  {
    Section s = root.table("runs");
    const toml::array* pos = s.array("positions");
    if (!pos || pos->empty())
      throw pos ? s.error(*pos, "positions", "at least one radius/skew pair is needed")
                : s.missing("positions",
                            "the radius/skew pairs, e.g. positions = [{ radius = \"27 mm\", skew = "
                            "\"5.5 deg\" }]");
    for_each_table(s, pos, "positions", name, [&](Section& p, const toml::node& n) {
      const toml::node* r = p.get("radius");
      const toml::node* k = p.get("skew");
      if (!r) throw p.error(n, "radius", "each position needs a radius and a skew");
      if (!k) throw p.error(n, "skew", "each position needs a radius and a skew");
      f.radii.push_back(p.quantity_of(*r, "radius", "m"));
      f.skews_deg.push_back(p.quantity_of(*k, "skew", "deg"));
    });
    f.rpms = s.quantities("rpms", "rpm", true, "the disk speeds, e.g. rpms = [\"10000 rpm\"]");
    if (f.rpms.empty()) throw s.error(*s.get("rpms"), "rpms", "at least one rpm is needed");
    f.altitudes = s.quantities("altitudes", "m", false, "");
    s.integer("sort", f.sort);
    s.finish();
  }
  {
    Section s = root.table("air");
    s.quantity("pressure", "Pa", f.p0);
    s.quantity("mean_free_path", "m", f.mean_free_path);
    s.quantity("viscosity", "Pa*s", f.viscosity);
    s.finish();
  }
  {
    Section s = root.table("load");
    s.quantity("load", "kg", f.f0);
    s.quantity("x_offset", "m", f.xf0);
    s.quantity("y_offset", "m", f.yf0);
    s.quantity("pitch_static_attitude", "rad", f.psa);
    s.quantity("roll_static_attitude", "rad", f.rsa);
    s.flag("use_stiffness", f.usestiff);
    s.quantity("pitch_torque", "uN*m", f.xfs);
    s.quantity("roll_torque", "uN*m", f.yfs);
    s.number("load_error", f.emax);
    s.quantity("pitch_stiffness", "N*m/rad", f.skp);
    s.quantity("roll_stiffness", "N*m/rad", f.skr);
    if (const toml::node* n = s.get("pivot_height")) {
      f.pivot_height = s.quantity_of(*n, "pivot_height", "m");
      if (f.pivot_height < 0)
        throw s.error(*n, "pivot_height", "expected a length >= 0 (the load point's height above the ABS)");
    }
    s.finish();
  }
  {
    Section g = root.table("grid");
    g.flag("symmetric_in_width", f.isymm);
    for (int dir = 0; dir < 2; ++dir) {
      Section s = g.table(dir == 0 ? "x" : "y");
      int& n = dir == 0 ? f.nx : f.ny;
      if (!s.get("nodes"))
        throw s.missing("nodes", "the number of grid nodes (nx, ny of run.dat), e.g. nodes = 193");
      s.integer("nodes", n, 3, 100000);
      auto& points = dir == 0 ? f.xnt : f.ynt;
      auto& indices = dir == 0 ? f.nxt : f.nyt;
      auto& ratios = dir == 0 ? f.dxr : f.dyr;
      ratios = s.get("ratios") ? s.numbers("ratios") : std::vector<double>{1.0};
      points = s.quantities("control_points", "m", false, "");
      indices = s.integers("control_indices");
      if (ratios.empty() || ratios.size() > 10000)
        throw s.error(*s.get("ratios"), "ratios",
                      "expected 1 to 10000 ratios (one per geometric series section)");
      for (auto key : {"control_points", "control_indices"}) {
        const std::size_t size = std::string_view(key) == "control_points" ? points.size() : indices.size();
        if (size != ratios.size() - 1)
          throw InputError(
              name, s.get(key) ? line_of(s.get(key)->source()) : s.line(), s.key_path(key),
              fmt::format("expected {} value{} (one fewer than the {} ratios), found {}", ratios.size() - 1,
                          ratios.size() == 2 ? "" : "s", ratios.size(), size));
      }
      (dir == 0 ? f.nsx : f.nsy) = static_cast<int>(ratios.size());
      s.finish();
    }
    g.finish();
  }
  {
    Section a = root.table("adaptive_grid");
    for (int dir = 0; dir < 2; ++dir) {
      Section s = a.table(dir == 0 ? "x" : "y");
      s.number("max_min", dir == 0 ? f.difmax_x : f.difmax_y);
      s.number("decay", dir == 0 ? f.decay_x : f.decay_y);
      s.integer("gradient", dir == 0 ? f.ipmax_x : f.ipmax_y);
      if (dir == 0) s.integer("mode", f.iadaptmode_x);
      auto& regs = dir == 0 ? f.x_regions : f.y_regions;
      for_each_table(s, s.array("refinement"), "refinement", name, [&](Section& r, const toml::node& n) {
        RefinementRegion g;
        const toml::node* lo = r.get("lower");
        const toml::node* hi = r.get("upper");
        if (!lo) throw r.error(n, "lower", "each refinement region needs lower and upper bounds");
        if (!hi) throw r.error(n, "upper", "each refinement region needs lower and upper bounds");
        g.lower = r.quantity_of(*lo, "lower", "m");
        g.upper = r.quantity_of(*hi, "upper", "m");
        r.number("amount", g.amount);
        regs.push_back(g);
      });
      s.finish();
    }
    a.finish();
  }
  {
    Section s = root.table("reynolds");
    s.choice("scheme", f.ischeme, kScheme, true);
    s.choice("slip", f.imodel, kSlip, true);
    s.number("residual", f.akmax);
    s.number("beta", f.beta);
    s.number("gamma", f.gamma);
    s.number("accommodation", f.accommodation);
    s.integer("multigrid_levels", f.mgnest);
    s.finish();
  }
  {
    Section s = root.table("contact");
    s.choice("model", f.icmodel, kContact, false);
    s.quantity("asperity_height_std", "m", f.stdasp);
    s.quantity("asperity_density", "m^-2", f.dnsasp);
    s.quantity("hamaker_a", "J", f.const_a);
    s.quantity("hamaker_b", "J*m^6", f.const_b);
    s.quantity("asperity_radius", "m", f.rdsasp);
    s.quantity("youngs_modulus", "Pa", f.eyoung);
    s.quantity("yield_strength", "Pa", f.yldstr);
    s.quantity("electric_potential", "V", f.elecpot);
    s.number("friction", f.frcoe);
    s.number("poisson_ratio", f.pratio);
    s.finish();
  }
  {
    Section s = root.table("sensitivities");
    s.quantity("crown", "m", f.crowninc);
    s.quantity("camber", "m", f.camberinc);
    s.quantity("twist", "m", f.twistinc);
    s.quantity("taper_length", "m", f.tlnginc);
    s.quantity("taper_angle", "rad", f.tanginc);
    s.quantity("load", "kg", f.loadinc);
    s.quantity("pitch_torque", "uN*m", f.ptrqinc);
    s.quantity("roll_torque", "uN*m", f.rtrqinc);
    s.quantity("base_recess", "m", f.recessinc);
    s.choice("width_scaling", f.iwscale, kWidthScaling, false);
    s.finish();
  }
  {
    // Modelling choices (docs/formats.md "[models]"): a TOML case defaults to the consistent drag and standard gravity;
    // its walls keep rail.dat's meaning (the reference's rules). hdi convert writes the table, so a converted run.dat
    // keeps the reference's choices.
    Section s = root.table("models");
    f.models = ModelChoices::consistent();
    auto pick = [&](std::string_view key, auto parse, auto& out, const char* list) {
      const toml::node* n = s.get(key);
      if (!n) return;
      if (!n->is_string()) throw s.error(*n, key, fmt::format("expected one of {}, found {}", list, type_name(*n)));
      const auto v = parse(n->as_string()->get());
      if (!v) throw s.error(*n, key, fmt::format("unknown value \"{}\"; expected one of {}", n->as_string()->get(), list));
      out = *v;
    };
    pick("drag", airbearing::parse_drag_model, f.models.drag, "\"reference\", \"consistent\"");
    pick("wall_corners", airbearing::parse_wall_corners, f.models.wall_corners, "\"reference\", \"strip\", \"round\"");
    pick("wall_visibility", airbearing::parse_wall_visibility, f.models.wall_visibility, "\"reference\", \"rail-order\"");
    int gravity = f.models.gravity == ModelChoices::reference_gravity ? 0 : 1;
    s.choice("gravity", gravity, kGravity, true);
    f.models.gravity = gravity == 0 ? ModelChoices::reference_gravity : ModelChoices::standard_gravity;
    s.finish();
  }
  {
    Section s = root.table("options");
    f.has_additional = s.present();
    s.flag("output_shear", f.output_shear);
    s.flag("intermolecular_forces", f.use_imf);
    f.has_use_standard_air = s.get("standard_air") != nullptr;
    s.flag("standard_air", f.use_standard_air);
    Section h = s.table("humidity");
    f.has_humidity = h.present();
    h.flag("enabled", f.do_humidity);
    h.quantity("temperature", "degC", f.temperature);
    h.quantity("relative_humidity", "%", f.humidity);
    h.finish();
    s.finish();
  }
  root.finish();
  // A case this program wrote ends with kEndOfCase; without it the file was cut short (a copy or a transfer that
  // stopped), and every key after the cut took its default.
  // (A line anywhere will do: a user may add tables after it.)
  if (text.rfind(kCaseFirstLine, 0) == 0) {
    bool closed = false;
    std::istringstream in(text);
    for (std::string l; !closed && std::getline(in, l);) {
      while (!l.empty() && std::isspace(static_cast<unsigned char>(l.back()))) l.pop_back();
      closed = l == kEndOfCase;
    }
    if (!closed)
      f.warnings.push_back(fmt::format("{}: written by hdi convert, but its closing line '{}' is missing: if the file "
                                       "was cut short, the keys after the cut took their defaults",
                                       name, kEndOfCase));
  }
  // A table that carries physics and is missing altogether (a case cut short, or one written by hand without it)
  // flies on the defaults: each is named, with the values taken, among the case's warnings.
  // (Not for a geometry-only case, which uses none of them.)
  auto absent = [&](const char* t) { return f.isolv != 2 && doc.get(t) == nullptr; };
  if (absent("solution"))
    f.warnings.push_back(fmt::format("{}: no [solution] table: the defaults are used (a {} solve; stiffness, adaptive "
                                     "grid and pressure files off)",
                                     name, f.isolv == 1 ? "fly-height" : f.isolv == 0 ? "fixed-attitude" : "geometry"));
  if (absent("initial_attitude"))
    f.warnings.push_back(fmt::format("{}: no [initial_attitude] table: the defaults are used (hm {:g} nm, pitch {:g} "
                                     "urad, roll {:g} urad)",
                                     name, f.hm * 1e9, f.pitch * 1e6, f.roll * 1e6));
  if (absent("air") && !(f.has_use_standard_air && f.use_standard_air))
    f.warnings.push_back(fmt::format("{}: no [air] table and no [options] standard_air: the defaults are used "
                                     "(pressure {:g} Pa, mean free path {:g} nm, viscosity {:g} Pa*s)",
                                     name, f.p0, f.mean_free_path * 1e9, f.viscosity));
  if (absent("load"))
    f.warnings.push_back(fmt::format("{}: no [load] table: the defaults are used (load {:g} g, no offsets, torques or "
                                     "static attitude; load error {:g})",
                                     name, f.f0 * 1e3, f.emax));
  if (absent("reynolds"))
    f.warnings.push_back(fmt::format("{}: no [reynolds] table: the defaults are used ({} scheme, {} flow, residual "
                                     "{:g})",
                                     name, f.ischeme == 2 ? "power-law" : f.ischeme == 1 ? "hybrid" : "upwind",
                                     f.imodel == 3 ? "Fukui-Kaneko" : f.imodel == 2 ? "second-order slip"
                                                    : f.imodel == 1 ? "first-order slip" : "continuum",
                                     f.akmax));
  // Where the fly job's own checks of a field should point (RunFile::sources): the TOML key and its line.
  {
    static const std::pair<const char*, const char*> located[] = {
        {"f0", "load.load"},         {"xf0", "load.x_offset"}, {"yf0", "load.y_offset"},
        {"nx ny", "grid.x.nodes"},   {"ny", "grid.y.nodes"},   {"xnt/nxt/dxr", "grid.x"},
        {"ynt/nyt/dyr", "grid.y"}};  // (the adaptive-grid and sensitivity checks concern several keys: no line)
    for (const auto& [field, key] : located)
      if (const auto n = doc.at_path(key)) f.sources[field] = {key, line_of(n.node()->source())};
  }
  // The checks every case gets (run_file.hpp), reported at the TOML key that holds the value.
  static const std::map<std::string, std::string> keys = {
      {"hm", "initial_attitude.hm"},       {"pitch", "initial_attitude.pitch"},
      {"roll", "initial_attitude.roll"},   {"radii", "runs.positions"},
      {"skews", "runs.positions"},         {"rpms", "runs.rpms"},
      {"p0", "air.pressure"},              {"al", "air.mean_free_path"},
      {"vis", "air.viscosity"},            {"f0", "load.load"},
      {"xf0", "load.x_offset"},            {"yf0", "load.y_offset"},
      {"psa", "load.pitch_static_attitude"}, {"rsa", "load.roll_static_attitude"},
      {"xfs", "load.pitch_torque"},        {"yfs", "load.roll_torque"},
      {"emax", "load.load_error"},         {"skp", "load.pitch_stiffness"},
      {"skr", "load.roll_stiffness"},      {"accommodation", "reynolds.accommodation"},
      {"temperature", "options.humidity.temperature"}, {"sort", "runs.sort"}};
  try {
    check_run_values(f, name);
  } catch (const InputError& e) {
    const auto k = keys.find(e.field());
    const std::string key = e.field().rfind("altitude ", 0) == 0 ? "runs.altitudes"
                            : k == keys.end()                    ? e.field()
                                                                 : k->second;
    const toml::node* n = doc.at_path(key).node();
    throw InputError(name, n ? line_of(n->source()) : 0, key, e.problem());
  }
  c.rail_path = resolve_beside(name, c.rail_file);
  return c;
}

CaseFile read_case_toml(const std::string& path) {
  return parse_case_toml(path, slurp(path, "case file"));
}

std::string format_case_toml(const CaseFile& c) {
  const RunFile& f = c.run;
  Writer w;
  auto Q = [](double v, std::string_view fu, std::string_view du, std::string_view key) {
    return Writer::quantity(v, fu, du, key);
  };
  w.comment(std::string(kCaseFirstLine.substr(2)) + ", every dimensional value with its unit.");
  w.comment("Keys, units, defaults and run.dat names: docs/formats.md, \"TOML case files\".");
  w.comment("Convert: hdi convert case.toml run.dat  (and back: hdi convert run.dat case.toml)");
  w.table("case");
  w.line("header", "[" + toml_string(f.header1) + ", " + toml_string(f.header2) + "]");
  w.line("comments", toml_text(f.comments));
  w.table("slider");
  w.line("rail", toml_string(c.rail_file), "geometry file, relative to this file's folder");
  w.table("solution");
  w.line("solve", Writer::word(f.isolv, kSolve), "isolv: fixed_attitude | fly_height | geometry");
  w.line("stiffness", Writer::flag(f.istiff), "istiff: compute the stiffness matrix");
  w.line("initial_grid", Writer::word(f.ioldg, kInitialGrid),
         "ioldg: geometric_series | existing (x.dat, y.dat)");
  w.line("adaptive_grid", Writer::flag(f.iadpt), "iadpt");
  w.line("save_pressure", Writer::flag(f.isave), "isave");
  w.table("initial_attitude");
  w.line("hm", Q(f.hm, "m", "nm", "hm"), "hm: spacing at the trailing edge centre");
  w.line("pitch", Q(f.pitch, "rad", "urad", "pitch"), "pitch");
  w.line("roll", Q(f.roll, "rad", "urad", "roll"), "roll");
  w.table("runs");
  {
    if (f.skews_deg.size() != f.radii.size())
      throw ConfigError(fmt::format("case file: {} radii but {} skews (one skew per radius)", f.radii.size(),
                                    f.skews_deg.size()));
    std::string pos = "[\n";
    for (std::size_t i = 0; i < f.radii.size(); ++i)
      pos += fmt::format("  {{ radius = {}, skew = {} }},\n", Q(f.radii[i], "m", "mm", "radii"),
                         Q(f.skews_deg[i], "deg", "deg", "skews"));
    w.comment("positions: radii(m) and skews(deg) of run.dat, one radius/skew pair each");
    w.line("positions", pos + "]");
  }
  w.line("rpms", Writer::quantities(f.rpms, "rpm", "rpm", "rpms"), "RPMs");
  w.line("altitudes", Writer::quantities(f.altitudes, "m", "m", "altitudes"), "altitudes");
  w.line("sort", std::to_string(f.sort), "sort: run order code (CML Air \"Sort Runs\")");
  w.table("air");
  w.line("pressure", Q(f.p0, "Pa", "Pa", "p0"), "p0");
  w.line("mean_free_path", Q(f.mean_free_path, "m", "nm", "al"), "al");
  w.line("viscosity", Q(f.viscosity, "Pa*s", "Pa*s", "vis"), "vis");
  w.table("load");
  w.line("load", Q(f.f0, "kg", "g", "f0"), "f0 (gram-force)");
  w.line("x_offset", Q(f.xf0, "m", "um", "xf0"), "xf0: load point from the slider centre");
  w.line("y_offset", Q(f.yf0, "m", "um", "yf0"), "yf0");
  w.line("pitch_static_attitude", Q(f.psa, "rad", "urad", "psa"), "psa");
  w.line("roll_static_attitude", Q(f.rsa, "rad", "urad", "rsa"), "rsa");
  w.line("use_stiffness", Writer::flag(f.usestiff), "usestiff");
  w.line("pitch_torque", Q(f.xfs, "uN*m", "uN*m", "xfs"), "xfs");
  w.line("roll_torque", Q(f.yfs, "uN*m", "uN*m", "yfs"), "yfs");
  w.line("load_error", Writer::number(f.emax, "emax"), "emax");
  w.line("pitch_stiffness", Q(f.skp, "N*m/rad", "uN*m/rad", "skp"), "skp");
  w.line("roll_stiffness", Q(f.skr, "N*m/rad", "uN*m/rad", "skr"), "skr");
  if (f.pivot_height >= 0)
    w.line("pivot_height", Q(f.pivot_height, "m", "um", "pivot_height"), "hdisim: drag moment arm (default: thickness)");
  w.table("grid");
  w.line("symmetric_in_width", Writer::flag(f.isymm), "isymm");
  for (int dir = 0; dir < 2; ++dir) {
    const char* a = dir == 0 ? "x" : "y";
    w.table(fmt::format("grid.{}", a));
    w.line("nodes", std::to_string(dir == 0 ? f.nx : f.ny), fmt::format("n{}", a));
    w.line("ratios", Writer::numbers(dir == 0 ? f.dxr : f.dyr, "ratios"),
           fmt::format("d{}r(i), i = 1..ns{}", a, a));
    w.line("control_points", Writer::quantities(dir == 0 ? f.xnt : f.ynt, "m", "mm", "control_points"),
           fmt::format("{}nt(i), i = 2..ns{}", a, a));
    w.line("control_indices", Writer::integers(dir == 0 ? f.nxt : f.nyt),
           fmt::format("n{}t(i), i = 2..ns{}", a, a));
  }
  for (int dir = 0; dir < 2; ++dir) {
    const char* a = dir == 0 ? "x" : "y";
    w.table(fmt::format("adaptive_grid.{}", a));
    w.line("max_min", Writer::number(dir == 0 ? f.difmax_x : f.difmax_y, "difmax"),
           fmt::format("difmax_{}", a));
    w.line("decay", Writer::number(dir == 0 ? f.decay_x : f.decay_y, "decay"), fmt::format("decay_{}", a));
    w.line("gradient", std::to_string(dir == 0 ? f.ipmax_x : f.ipmax_y), fmt::format("ipmax_{}", a));
    if (dir == 0) w.line("mode", std::to_string(f.iadaptmode_x), "iadaptmode_x");
    std::string regs;
    for (const auto& g : dir == 0 ? f.x_regions : f.y_regions)
      regs += fmt::format("  {{ lower = {}, upper = {}, amount = {} }},\n", Q(g.lower, "m", "mm", "lower"),
                          Q(g.upper, "m", "mm", "upper"), Writer::number(g.amount, "amount"));
    w.comment(
        fmt::format("refinement: Mesh Refinement in {}, a list of {{ lower = \"..mm\", upper = \"..mm\", "
                    "amount = .. }}",
                    dir == 0 ? "X" : "Y"));
    w.line("refinement", regs.empty() ? "[]" : "[\n" + regs + "]");
  }
  w.table("reynolds");
  w.line("scheme", Writer::word(f.ischeme, kScheme), "ischeme: upwind | hybrid | power_law");
  w.line("slip", Writer::word(f.imodel, kSlip),
         "imodel: continuum | first_order | second_order | fukui_kaneko");
  w.line("residual", Writer::number(f.akmax, "akmax"), "akmax");
  w.line("beta", Writer::number(f.beta, "beta"), "beta");
  w.line("gamma", Writer::number(f.gamma, "gamma"), "gamma");
  w.line("accommodation", Writer::number(f.accommodation, "accommodation"), "accommodation");
  w.line("multigrid_levels", std::to_string(f.mgnest), "mgnest");
  w.table("contact");
  w.line("model", Writer::word(f.icmodel, kContact),
         "icmodel: none | greenwood_williamson | elastic_plastic");
  w.line("asperity_height_std", Q(f.stdasp, "m", "nm", "stdasp"), "stdasp");
  w.line("asperity_density", Q(f.dnsasp, "m^-2", "m^-2", "dnsasp"), "dnsasp");
  w.line("hamaker_a", Q(f.const_a, "J", "J", "ConstantA"), "ConstantA");
  w.line("hamaker_b", Q(f.const_b, "J*m^6", "J*m^6", "ConstantB"), "ConstantB");
  w.line("asperity_radius", Q(f.rdsasp, "m", "nm", "rdsasp"), "rdsasp");
  w.line("youngs_modulus", Q(f.eyoung, "Pa", "GPa", "eyoung"), "eyoung");
  w.line("yield_strength", Q(f.yldstr, "Pa", "GPa", "yldstr"), "yldstr");
  w.line("electric_potential", Q(f.elecpot, "V", "V", "elecpot"), "elecpot");
  w.line("friction", Writer::number(f.frcoe, "frcoe"), "frcoe");
  w.line("poisson_ratio", Writer::number(f.pratio, "pratio"), "pratio");
  w.table("sensitivities");
  w.line("crown", Q(f.crowninc, "m", "nm", "crowninc"), "crowninc");
  w.line("camber", Q(f.camberinc, "m", "nm", "camberinc"), "camberinc");
  w.line("twist", Q(f.twistinc, "m", "nm", "twistinc"), "twistinc");
  w.line("taper_length", Q(f.tlnginc, "m", "um", "tlnginc"), "tlnginc");
  w.line("taper_angle", Q(f.tanginc, "rad", "urad", "tanginc"), "tanginc");
  w.line("load", Q(f.loadinc, "kg", "g", "loadinc"), "loadinc");
  w.line("pitch_torque", Q(f.ptrqinc, "uN*m", "uN*m", "ptrqinc"), "ptrqinc");
  w.line("roll_torque", Q(f.rtrqinc, "uN*m", "uN*m", "rtrqinc"), "rtrqinc");
  w.line("base_recess", Q(f.recessinc, "m", "nm", "recessinc"), "recessinc");
  w.line("width_scaling", Writer::word(f.iwscale, kWidthScaling), "iwscale: fixed | proportional");
  w.table("models");
  w.line("drag", fmt::format("\"{}\"", to_string(f.models.drag)), "reference | consistent (run.dat: reference)");
  w.line("wall_corners", fmt::format("\"{}\"", to_string(f.models.wall_corners)), "reference | strip | round");
  w.line("wall_visibility", fmt::format("\"{}\"", to_string(f.models.wall_visibility)), "reference | rail-order");
  w.line("gravity", f.models.gravity == ModelChoices::reference_gravity ? "\"reference\"" : "\"standard\"",
         "reference (9.81 m/s^2) | standard (9.80665 m/s^2): kg and g loads to N");
  if (f.has_additional) {
    w.table("options");
    w.line("output_shear", Writer::flag(f.output_shear), "output_shear");
    w.line("intermolecular_forces", Writer::flag(f.use_imf), "use_imf");
    if (f.has_use_standard_air) w.line("standard_air", Writer::flag(f.use_standard_air), "use_standard_air");
    if (f.has_humidity) {
      w.table("options.humidity");
      w.line("enabled", Writer::flag(f.do_humidity), "do_humidity");
      w.line("temperature", Q(f.temperature, "degC", "degC", "temperature"), "temperature");
      w.line("relative_humidity", Q(f.humidity, "%", "%", "humidity"), "humidity");
    }
  }
  // The closing line: a file that begins with this writer's first line and lacks it was cut short (the reader warns).
  w.out += fmt::format("\n{}\n", kEndOfCase);
  return w.out;
}

std::string format_case_toml(const RunFile& run) {
  CaseFile c;
  c.run = run;
  return format_case_toml(c);
}

void write_case_toml(const std::string& path, const CaseFile& c) {
  const std::string text = format_case_toml(c);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path, 0, "", "write failed");
}

void write_case_toml(const std::string& path, const RunFile& run) {
  CaseFile c;
  c.run = run;
  write_case_toml(path, c);
}

CaseFile read_case(const std::string& path) {
  const std::string text = slurp(path, "case file");
  bool toml = is_toml_name(path);
  if (!toml) {
    // Our TOML cases hold tables only, so their first significant line is a table header; run.dat has ***
    // lines.
    std::istringstream in(text);
    bool sections = false;
    std::string first;
    for (std::string l; std::getline(in, l);) {
      const auto a = l.find_first_not_of(" \t\r");
      if (a == std::string::npos) continue;
      if (l.compare(a, 3, "***") == 0) sections = true;
      if (first.empty() && l[a] != '#') first = l.substr(a);
    }
    toml = !sections && !first.empty() && first[0] == '[';
  }
  if (toml) return parse_case_toml(path, text);
  CaseFile c;
  c.run = parse_run_file(path, text);
  c.rail_file = "rail.dat";
  c.rail_path = resolve_beside(path, c.rail_file);
  return c;
}

std::string text_as_utf8(std::string_view text) { return to_utf8(text); }

}  // namespace hdi::simulation
