#pragma once
/// \file Reader for the legacy CML text formats: Fortran list-directed semantics with line tracking.
///
/// A "record" read takes values from the next line, continues onto following lines when the line holds
/// fewer values than asked for (blank lines are skipped), and discards the rest of the last line used,
/// as Fortran's `read(u,*) a, b, c` does. Separators are blanks, tabs and commas; `D` exponents are
/// accepted. Bytes outside ASCII (Latin-1 headers such as the `µ` of run.dat) are allowed in text lines.
/// Every failure is an hdi::InputError naming the file, the line and the field being read.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "hdi/core/error.hpp"


namespace hdi::core {

/// The whole content of a text file. Throws InputError naming the path when it is missing, unreadable or a
/// folder: "cannot open the <what> (missing or unreadable)", "is a folder, not the <what>".
std::string read_text_file(const std::string& path, std::string_view what = "file");

/// Line-aware cursor over the text of one input file.
class TextReader {
 public:
  /// Reads the whole file; throws InputError if it cannot be opened.
  static TextReader from_file(const std::string& path);
  /// Wraps text already in memory; `name` is used in error messages.
  TextReader(std::string name, std::string text);

  const std::string& name() const noexcept { return name_; }
  /// 1-based number of the line most recently consumed (0 before the first).
  int line_number() const noexcept { return static_cast<int>(next_line_); }
  /// True when no non-blank line remains.
  bool at_end() const;
  /// Number of non-blank lines that remain.
  int remaining_nonblank_lines() const;

  /// Consumes and returns the next line as raw text (may be blank); throws at end of file.
  std::string_view read_line(std::string_view what);
  /// Consumes the next non-blank line and returns its tokens.
  std::vector<std::string_view> read_tokens(std::string_view what);
  /// Reads a record of reals, one field name each.
  std::vector<double> read_reals(const std::vector<std::string>& fields);
  /// Reads a record of `n` reals whose field names come from `field(i)`.
  std::vector<double> read_reals(int n, const std::function<std::string(int)>& field);
  /// Reads a record of integers.
  std::vector<long> read_ints(const std::vector<std::string>& fields);
  double read_real(const std::string& field) { return read_reals({field})[0]; }
  long read_int(const std::string& field) { return read_ints({field})[0]; }
  /// Reads all values of the next non-blank line as reals (any count, at least `min_count`).
  std::vector<double> read_real_line(const std::string& field, int min_count = 0);

  /// What the reader let pass but the user should know: values left over on the last line of a record (Fortran
  /// list-directed reading discards them, as the reference does), one note per line, "file:line: ...".
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }

  /// Builds an InputError at the current line.
  [[nodiscard]] InputError error(const std::string& field, const std::string& problem) const;
  /// Builds an InputError at a given line.
  [[nodiscard]] InputError error_at(int line, const std::string& field, const std::string& problem) const;

  /// Parses a real token (Fortran forms: 1, 1., .5, 1e-3, 1.0D-3, +1E+000); false if it is not one.
  static bool parse_real(std::string_view token, double& value);
  /// Parses an integer token; false if it is not one.
  static bool parse_int(std::string_view token, long& value);
  /// Splits a line into tokens at blanks, tabs and commas.
  static std::vector<std::string_view> split(std::string_view line);

 private:
  template <class T, class Parse>
  std::vector<T> read_record(int n, const std::function<std::string(int)>& field, const char* expected,
                             Parse parse);
  std::string name_;
  std::string text_;
  std::vector<std::string> warnings_;
  std::vector<std::string_view> lines_;
  std::size_t next_line_ = 0;  // index of the next line to consume
};

}  // namespace hdi::core

