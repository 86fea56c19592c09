#include "hdi/core/text_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "hdi/core/error.hpp"

namespace hdi::core {
namespace {
bool is_blank(std::string_view line) {
  for (char c : line)
    if (c != ' ' && c != '\t' && c != '\r' && c != ',' && c != '\f' && c != '\v') return false;
  return true;
}
std::string show(std::string_view token) {
  std::string out;
  for (unsigned char c : token) {
    if (c >= 32 && c < 127) out.push_back(static_cast<char>(c));
    else out += fmt::format("\\x{:02X}", static_cast<unsigned>(c));
    if (out.size() > 40) { out += "..."; break; }
  }
  return out;
}
}  // namespace

std::string read_text_file(const std::string& path, std::string_view what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", fmt::format("is a folder, not the {}", what));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open the {} (missing or unreadable)", what));
  // Read through istreambuf_iterator: a read error of the stream buffer (EIO, EISDIR) then reaches us as an
  // exception (`ostream << streambuf*` would swallow it and return a truncated text).
  try {
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure& e) {
    throw InputError(path, 0, "", fmt::format("cannot read the {}: {}", what, e.what()));
  }
}

TextReader TextReader::from_file(const std::string& path) { return TextReader(path, read_text_file(path)); }

TextReader::TextReader(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {
  std::string_view all(text_);
  std::size_t start = 0;
  while (start <= all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) {
      if (start < all.size()) lines_.push_back(all.substr(start));
      break;
    }
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines_.push_back(line);
    start = end + 1;
  }
}

bool TextReader::at_end() const { return remaining_nonblank_lines() == 0; }

int TextReader::remaining_nonblank_lines() const {
  int count = 0;
  for (std::size_t i = next_line_; i < lines_.size(); ++i)
    if (!is_blank(lines_[i])) ++count;
  return count;
}

InputError TextReader::error(const std::string& field, const std::string& problem) const {
  return InputError(name_, line_number(), field, problem);
}
InputError TextReader::error_at(int line, const std::string& field, const std::string& problem) const {
  return InputError(name_, line, field, problem);
}

std::string_view TextReader::read_line(std::string_view what) {
  if (next_line_ >= lines_.size())
    throw error(std::string(what), "unexpected end of file (expected a line here)");
  return lines_[next_line_++];
}

std::vector<std::string_view> TextReader::split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  auto sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
  return tokens;
}

std::vector<std::string_view> TextReader::read_tokens(std::string_view what) {
  while (next_line_ < lines_.size()) {
    auto tokens = split(lines_[next_line_++]);
    if (!tokens.empty()) return tokens;
  }
  throw error(std::string(what), "unexpected end of file (expected a line with values)");
}

bool TextReader::parse_real(std::string_view token, double& value) {
  if (token.empty() || token.size() > 64) return false;
  char buf[72];
  std::size_t n = 0;
  for (char c : token) buf[n++] = (c == 'd' || c == 'D') ? 'e' : c;
  buf[n] = '\0';
  const char* begin = buf;
  if (*begin == '+') ++begin;
  if (*begin == '\0') return false;
  // A Fortran real may lack digits after the point ("1.") or before it (".5"); from_chars accepts both.
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(begin, buf + n, v, std::chars_format::general);
  if (ec != std::errc() || ptr != buf + n || !std::isfinite(v)) return false;
  value = v;
  return true;
}

bool TextReader::parse_int(std::string_view token, long& value) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (*begin == '+') ++begin;
  long v = 0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return false;
  value = v;
  return true;
}

namespace {
// A Fortran list-directed repeat count "r*c" (r copies of c): r and the value token, or r = 0 if there is none.
// "r*" alone (r null values) gives r with an empty value token.
std::size_t repeat_count(std::string_view token, std::string_view& value) {
  const auto star = token.find('*');
  if (star == std::string_view::npos || star == 0) return 0;
  std::size_t r = 0;
  for (std::size_t k = 0; k < star; ++k) {
    if (token[k] < '0' || token[k] > '9') return 0;
    r = 10 * r + static_cast<std::size_t>(token[k] - '0');
    if (r > 100000000) return 0;  // not a count: reported as the bad value it is
  }
  if (r == 0) return 0;  // "0*c" is no count: reported as the bad value it is
  value = token.substr(star + 1);
  return r;
}
}  // namespace

template <class T, class Parse>
std::vector<T> TextReader::read_record(int n, const std::function<std::string(int)>& field, const char* expected,
                                       Parse parse) {
  std::vector<T> values;
  if (n <= 0) return values;
  values.reserve(static_cast<std::size_t>(std::min(n, 4096)));
  while (static_cast<int>(values.size()) < n) {
    if (next_line_ >= lines_.size())
      throw error(field(static_cast<int>(values.size())),
                  fmt::format("unexpected end of file (expected {})", expected));
    auto tokens = split(lines_[next_line_++]);
    for (std::size_t t = 0; t < tokens.size(); ++t) {
      const auto token = tokens[t];
      if (static_cast<int>(values.size()) == n) {  // rest of the line is discarded, and said
        if (token == "/") break;  // a Fortran record terminator after a complete record: nothing is lost
        std::string rest;
        for (std::size_t u = t; u < tokens.size() && u < t + 3; ++u) rest += (rest.empty() ? "" : " ") + show(tokens[u]);
        if (tokens.size() > t + 3) rest += " ...";
        warnings_.push_back(fmt::format("{}:{}: {} value(s) after field '{}' ignored ('{}'): the record holds {}",
                                        name_, next_line_, tokens.size() - t, field(n - 1), rest, n));
        break;
      }
      if (token == "/") {  // Fortran: a slash ends the record, leaving the remaining fields unset
        throw error(field(static_cast<int>(values.size())), fmt::format("record ended by '/' (expected {})", expected));
      }
      std::string_view value = token;
      const std::size_t r = repeat_count(token, value);
      const auto left = static_cast<std::size_t>(n) - values.size();
      if (r > 0 && value.empty())
        throw error(field(static_cast<int>(values.size())),
                    fmt::format("'{}' leaves {} value(s) unset (null values): expected {}", show(token), r, expected));
      if (r > left)
        throw error(field(static_cast<int>(values.size())),
                    fmt::format("repeat count '{}' gives {} values where {} remain in the record", show(token), r, left));
      T v{};
      if (!parse(value, v))
        throw error(field(static_cast<int>(values.size())), fmt::format("expected {}, found '{}'", expected, show(token)));
      values.insert(values.end(), std::max<std::size_t>(r, 1), v);
    }
  }
  return values;
}

std::vector<double> TextReader::read_reals(int n, const std::function<std::string(int)>& field) {
  return read_record<double>(n, field, "a finite real number",
                             [](std::string_view t, double& v) { return parse_real(t, v); });
}

std::vector<double> TextReader::read_reals(const std::vector<std::string>& fields) {
  return read_reals(static_cast<int>(fields.size()), [&](int i) { return fields[static_cast<std::size_t>(i)]; });
}

std::vector<long> TextReader::read_ints(const std::vector<std::string>& fields) {
  return read_record<long>(static_cast<int>(fields.size()),
                           [&](int i) { return fields[static_cast<std::size_t>(i)]; }, "an integer",
                           [](std::string_view t, long& v) { return parse_int(t, v); });
}

std::vector<double> TextReader::read_real_line(const std::string& field, int min_count) {
  auto tokens = read_tokens(field);
  std::vector<double> values;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    std::string_view value = tokens[i];
    const std::size_t r = repeat_count(tokens[i], value);
    double v = 0;
    if (!parse_real(value, v))
      throw error(fmt::format("{} [{}]", field, values.size() + 1),
                  fmt::format("expected a finite real number, found '{}'", show(tokens[i])));
    if (values.size() + std::max<std::size_t>(r, 1) > 1000000)  // (bounds repeat counts too)
      throw error(fmt::format("{} [{}]", field, values.size() + 1), "more than 1000000 values on one line");
    values.insert(values.end(), std::max<std::size_t>(r, 1), v);
  }
  if (static_cast<int>(values.size()) < min_count)
    throw error(field, fmt::format("expected at least {} values on the line, found {}", min_count, values.size()));
  return values;
}

}  // namespace hdi::core
