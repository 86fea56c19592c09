#pragma once
// Private to libsimulation: the section / label / record reader of the CML legacy input files with label lines
// (run.dat, dynamics.def), shared by run_file.cpp and dynamics_file.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"

namespace hdi::simulation::detail {
using core::TextReader;

inline bool is_section(std::string_view line) {
  auto t = TextReader::split(line);
  return !t.empty() && t[0].size() >= 3 && t[0][0] == '*';
}
// Label lines start with a word (hm(m), irad, xnt(i), p0(pa), vis(nsm^-2), ...). A line is a value line, even a
// malformed one, so that a bad number is reported as such rather than skipped as text, when its first token starts
// with anything but a letter, or reads as a number (NaN, Inf), or holds more digits than letters (O.3200E+000,
// e.7000E-002: a mistyped number, where the labels have at most one digit to several letters).
// Also a value line: one where at least half the tokens are numbers ('x 65' for nx ny; a label line such as
// 'xnt(i), i = 2, nsx' holds one number among five tokens; '(uNM)' or '=' count as words).
inline bool number_like(std::string_view token) {
  const std::string t(token);
  const auto c0 = static_cast<unsigned char>(t[0]);
  if (std::isdigit(c0)) return true;
  if ((c0 == '+' || c0 == '-' || c0 == '.') && t.find_first_of("0123456789") != std::string::npos) return true;
  char* end = nullptr;
  (void)std::strtod(t.c_str(), &end);
  if (end == t.c_str() + t.size()) return true;
  int digits = 0, letters = 0;
  for (char c : t) digits += std::isdigit(static_cast<unsigned char>(c)) != 0, letters += std::isalpha(static_cast<unsigned char>(c)) != 0;
  return digits > letters;
}
inline bool starts_numeric(std::string_view line) {
  auto t = TextReader::split(line);
  if (t.empty()) return false;
  // (a first token that starts with anything but a letter has always meant a value line)
  if (!std::isalpha(static_cast<unsigned char>(t[0][0])) || number_like(t[0])) return true;
  std::size_t numbers = 0;
  for (auto tok : t) numbers += number_like(tok);
  return 2 * numbers >= t.size();
}
inline std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Cursor over run.dat: sections, label lines and value records.
class RunReader {
 public:
  RunReader(std::string name, const std::string& text) : r_(name, text), name_(std::move(name)), lines_(split(text)) {}
  /// With the section titles (lower case) of another file than run.dat.
  RunReader(std::string name, const std::string& text, std::vector<std::string> titles)
      : r_(name, text), name_(std::move(name)), lines_(split(text)), titles_(std::move(titles)) {}
  TextReader& r() { return r_; }
  // Index of the next non-blank line (or lines_.size()).
  std::size_t peek() const {
    std::size_t k = static_cast<std::size_t>(r_.line_number());
    while (k < lines_.size() && TextReader::split(lines_[k]).empty()) ++k;
    return k;
  }
  bool next_is_section() const {
    auto k = peek();
    return k < lines_.size() && is_section(lines_[k]);
  }
  // Consumes the section header line whose title contains `title`; skips unknown blocks before it.
  void section(const std::string& title, std::vector<std::string>& warnings, bool optional = false) {
    skip_unknown(warnings);
    auto k = peek();
    if (k >= lines_.size() || !is_section(lines_[k]) || lower(lines_[k]).find(lower(title)) == std::string::npos) {
      if (optional) return;
      throw r_.error_at(static_cast<int>(std::min(k, lines_.size() - 1)) + 1, title,
                        fmt::format("expected the section header '***{}***', found '{}'", title,
                                    k < lines_.size() ? lines_[k] : std::string("end of file")));
    }
    while (static_cast<std::size_t>(r_.line_number()) <= k) r_.read_line(title);
  }
  bool at_section(const std::string& title) const {
    auto k = peek();
    return k < lines_.size() && is_section(lines_[k]) && lower(lines_[k]).find(lower(title)) != std::string::npos;
  }
  // Skips label lines (text that does not start with a number). When values follow, a label wrapped over
  // several lines is consumed whole; when none follow (a count of zero), exactly one label line is.
  // With `names` (the record's fields, lower case), a second label line must name one of them (the manual's
  // sample wraps 'f0(kg) ... psa' / 'usestiff'); a line of other words is the record's value line, mistyped, and
  // is reported as such ('abc' where nx ny should be) instead of being skipped as a label.
  // With `wrapped_when_empty`, a label that no values follow may also be wrapped: its further lines are taken
  // while they name one of its fields (dynamics.def's 'iwtype ... wrs' / 'wre(m)' with nwave = 0).
  void labels(const std::string& what, bool values_follow = true, std::initializer_list<std::string_view> names = {},
              bool wrapped_when_empty = false) {
    bool any = false;
    for (;;) {
      auto k = peek();
      if (k >= lines_.size() || is_section(lines_[k]) || starts_numeric(lines_[k])) break;
      if (any && names.size() > 0 && !names_a_field(lines_[k], names)) break;
      while (static_cast<std::size_t>(r_.line_number()) <= k) r_.read_line(what);
      any = true;
      if (!values_follow && !(wrapped_when_empty && names.size() > 0)) break;
    }
    if (!any) {
      auto k = peek();
      throw r_.error_at(static_cast<int>(std::min(k, lines_.size() - 1)) + 1, what,
                        fmt::format("expected the label line of {} before its values", what));
    }
  }
  // Blocks that are not expected here, skipped with a warning: lines up to the next section header, and whole
  // sections whose title is none of run.dat's (such as an SBL_params block some derived tools insert).
  void skip_unknown(std::vector<std::string>& warnings) {
    for (;;) {
      auto k = peek();
      if (k >= lines_.size()) return;
      const std::size_t first = k;
      if (is_section(lines_[k])) {
        if (known_section(lines_[k])) return;
        ++k;
      }
      while (k < lines_.size() && !is_section(lines_[k])) ++k;
      warnings.push_back(fmt::format("{}: skipped lines {}-{} (an unknown block starting '{}')", name_, first + 1, k,
                                     lines_[first].substr(0, 40)));
      while (static_cast<std::size_t>(r_.line_number()) < k) r_.read_line("unknown block");
    }
  }
  // Whether a label line names one of the fields: a token, in lower case and without its unit in parentheses,
  // equal to one of them.
  static bool names_a_field(const std::string& line, std::initializer_list<std::string_view> names) {
    for (auto tok : TextReader::split(line)) {
      std::string stem = lower(std::string(tok.substr(0, tok.find_first_of("(,="))));
      for (auto n : names)
        if (stem == n) return true;
    }
    return false;
  }
  bool known_section(const std::string& line) const {
    if (!titles_.empty()) {
      const auto l = lower(line);
      for (const auto& t : titles_)
        if (l.find(t) != std::string::npos) return true;
      return false;
    }
    static const char* const titles[] = {"solution control", "attitude",          "runs",
                                         "air parameters",   "load parameters",   "grid control",
                                         "adaptive grid",    "refinement in",     "reynolds equation",
                                         "partial contact",  "sensitivities",     "additional parameters",
                                         "comments"};
    const auto l = lower(line);
    for (const char* t : titles)
      if (l.find(t) != std::string::npos) return true;
    return false;
  }
  int int_of(long v) { return static_cast<int>(v); }
  std::vector<double> reals(long n, const std::string& field) {
    if (n < 0 || n > 100000) throw r_.error(field, fmt::format("count {} out of range [0, 100000]", n));
    return r_.read_reals(static_cast<int>(n), [&](int i) { return fmt::format("{} {}", field, i + 1); });
  }
  std::vector<long> ints(long n, const std::string& field) {
    std::vector<std::string> names;
    for (long i = 0; i < n; ++i) names.push_back(fmt::format("{} {}", field, i + 1));
    return r_.read_ints(names);
  }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  static std::vector<std::string> split(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l.back() == '\r') l.pop_back();
      out.push_back(l);
    }
    return out;
  }
  TextReader r_;
  std::string name_;
  std::vector<std::string> lines_;
  std::vector<std::string> titles_;  // empty: run.dat's
};

inline void check_count(TextReader& r, long v, long lo, long hi, const std::string& field) {
  if (v < lo || v > hi) throw r.error(field, fmt::format("expected an integer in [{}, {}], found {}", lo, hi, v));
}
// A code the file may write as a real (1.0 for 1): a whole number in [lo, hi], checked before it is converted.
inline int code_of(TextReader& r, double v, long lo, long hi, const std::string& field) {
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v))
    throw r.error(field, fmt::format("expected an integer in [{}, {}], found {:g}", lo, hi, v));
  return static_cast<int>(v);
}

}  // namespace hdi::simulation::detail
