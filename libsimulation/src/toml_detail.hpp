#pragma once
// Private to libsimulation: the pieces of the TOML case readers and writers (explicit units, decimal-exact
// conversion, typed key reads that refuse unknown keys, the writer), shared by case_file.cpp (steady cases) and
// dynamic_case_file.cpp (dynamic cases).
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"

namespace hdi::simulation::detail {
namespace fs = std::filesystem;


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
  Percent,
  Time,
  Mass,
  Inertia,
  Stiffness,
  Damping,
  AngularDamping,
  Velocity,
  AngularVelocity,
  AngularAcceleration,
  Frequency,
  Acceleration
};

// How messages name a kind, and an example value of it (in the order of Kind).
struct KindText {
  const char* name;
  const char* example;
};
inline const KindText& kind_text(Kind k) {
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
      {"a time", "0.1 us"},
      {"a mass", "0.57 mg"},
      {"a moment of inertia", "3.6e-14 kg*m^2"},
      {"a stiffness", "18 N/m"},
      {"a damping", "1e-4 N*s/m"},
      {"an angular damping", "1e-10 N*m*s/rad"},
      {"a velocity", "2 mm/s"},
      {"an angular velocity", "100 urad/s"},
      {"an angular acceleration", "1000 rad/s^2"},
      {"a frequency", "100 kHz"},
      {"an acceleration", "1e4 m/s^2"},
  };
  static_assert(std::size(text) == static_cast<std::size_t>(Kind::Acceleration) + 1);
  return text[static_cast<std::size_t>(k)];
}
inline const char* kind_name(Kind k) {
  return kind_text(k).name;
}
inline const char* kind_example(Kind k) {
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
inline constexpr double kgf = units::kg_force;
// clang-format off
inline const Unit kUnits[] = {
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
    {"s", Kind::Time, 0, 1.0}, {"ms", Kind::Time, -3, 1.0}, {"us", Kind::Time, -6, 1.0},
    {"ns", Kind::Time, -9, 1.0},
    // (g and kg are also forces above: a key's own kind decides, see find_unit)
    {"kg", Kind::Mass, 0, 1.0}, {"g", Kind::Mass, -3, 1.0}, {"mg", Kind::Mass, -6, 1.0},
    {"ug", Kind::Mass, -9, 1.0},
    {"kg*m^2", Kind::Inertia, 0, 1.0}, {"g*mm^2", Kind::Inertia, -9, 1.0}, {"mg*mm^2", Kind::Inertia, -12, 1.0},
    {"N/m", Kind::Stiffness, 0, 1.0}, {"mN/m", Kind::Stiffness, -3, 1.0}, {"N/mm", Kind::Stiffness, 3, 1.0},
    {"N*s/m", Kind::Damping, 0, 1.0}, {"mN*s/m", Kind::Damping, -3, 1.0},
    {"N*m*s/rad", Kind::AngularDamping, 0, 1.0}, {"uN*m*s/rad", Kind::AngularDamping, -6, 1.0},
    {"m/s", Kind::Velocity, 0, 1.0}, {"mm/s", Kind::Velocity, -3, 1.0}, {"um/s", Kind::Velocity, -6, 1.0},
    {"cm/s", Kind::Velocity, -2, 1.0},
    {"rad/s", Kind::AngularVelocity, 0, 1.0}, {"mrad/s", Kind::AngularVelocity, -3, 1.0},
    {"urad/s", Kind::AngularVelocity, -6, 1.0}, {"deg/s", Kind::AngularVelocity, 0, units::deg},
    {"rpm", Kind::AngularVelocity, 0, units::rpm},
    {"rad/s^2", Kind::AngularAcceleration, 0, 1.0},
    {"m/s^2", Kind::Acceleration, 0, 1.0}, {"mm/s^2", Kind::Acceleration, -3, 1.0},
    {"Hz", Kind::Frequency, 0, 1.0}, {"1/s", Kind::Frequency, 0, 1.0}, {"kHz", Kind::Frequency, 3, 1.0}, {"MHz", Kind::Frequency, 6, 1.0},
};
// clang-format on

inline const Unit* find_unit(std::string_view name) {
  for (const auto& u : kUnits)
    if (u.name == name) return &u;
  return nullptr;
}
// The unit of that name and kind (g, kg: a force or a mass as the key needs); else any of that name.
inline const Unit* find_unit(std::string_view name, Kind kind) {
  for (const auto& u : kUnits)
    if (u.name == name && u.kind == kind) return &u;
  return find_unit(name);
}
inline const Unit& unit(std::string_view name, Kind kind) {
  for (const auto& u : kUnits)
    if (u.name == name && u.kind == kind) return u;
  throw std::logic_error(fmt::format("case_file: unit '{}' of that kind is not in the table", name));
}
inline const Unit& unit(std::string_view name) {
  const Unit* u = find_unit(name);
  if (!u) throw std::logic_error(fmt::format("case_file: unit '{}' is not in the table", name));
  return *u;
}
inline std::string unit_list(Kind k) {
  std::string s;
  for (const auto& u : kUnits)
    if (u.kind == k) s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

// Spelling variants: micro sign or Greek mu for 'u', degree sign for "degC", middle dot or spaces for '*'.
inline std::string normalize_unit(std::string_view raw) {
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
inline std::optional<Decimal> parse_decimal(std::string_view s, std::size_t& used) {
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
inline std::optional<double> decimal_value(const Decimal& d, long shift) {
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
inline std::string render(double v, int shift) {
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
inline bool valid_utf8(std::string_view s) {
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
inline std::string to_utf8(std::string_view s) {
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
inline std::string to_latin1(const std::string& s) {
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
inline std::string toml_string(std::string_view raw) {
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
inline std::string toml_text(std::string_view raw) {
  const std::string s = to_utf8(raw);
  bool literal = s.find('\n') != std::string::npos && s.find("'''") == std::string::npos && s.back() != '\'';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && ch != '\n' && ch != '\t') || c == 0x7F) literal = false;
  }
  return literal ? "'''\n" + s + "'''" : toml_string(s);
}

inline std::string type_name(const toml::node& n) {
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
inline int line_of(const toml::source_region& r) {
  return static_cast<int>(r.begin.line);
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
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
    return quantity_of(n, key, unit(file_unit));
  }
  double quantity_of(const toml::node& n, std::string_view key, const Unit& f) const {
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
    const Unit* u = find_unit(uname, f.kind);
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
  void quantity(std::string_view key, const Unit& file_unit, double& out) {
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
inline void for_each_table(Section& parent, const toml::array* a, std::string_view key, const std::string& file,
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


// The dotted key on a line of TOML text (for messages about malformed TOML): the last table header before it
// plus the key of "key = ..." on the line, or the header on the line itself.
inline std::string key_at_line(const std::string& text, int line) {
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

inline std::string slurp(const std::string& path, const char* what) {
  return hdi::core::read_text_file(path, what);
}

inline std::string resolve_beside(const std::string& case_path, const std::string& file) {
  const fs::path f(file);
  if (f.is_absolute()) return file;
  return (fs::path(case_path).parent_path() / f).string();
}

inline std::string lower(std::string s) {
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
    return quantity(v, unit(file_unit), unit(display_unit), key);
  }
  static std::string quantity(double v, const Unit& f, const Unit& d, std::string_view key) {
    if (f.kind != d.kind || f.factor != d.factor)
      throw std::logic_error(fmt::format("case_file: {} cannot be shown in {}", f.name, d.name));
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


/// Parses a TOML case's text; malformed TOML is an InputError naming the file, the line and the key there.
inline toml::table parse_toml_document(const std::string& name, const std::string& text) {
  try {
    return toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    const int line = line_of(e.source());
    throw InputError(name, line, key_at_line(text, line), fmt::format("malformed TOML: {}", e.description()));
  }
}

}  // namespace hdi::simulation::detail
