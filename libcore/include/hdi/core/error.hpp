#pragma once
/// \file Error hierarchy shared by every hdisim library.
#include <stdexcept>
#include <string>

namespace hdi {

/// Base of every error hdisim throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input data: names the file, the line (1-based, 0 if not line-bound), the field and the expected form.
class InputError : public Error {
 public:
  InputError(std::string file, int line, std::string field, std::string problem);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

/// Invalid parameters given to a component (names the field and the allowed range).
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A numerical failure the caller asked to be thrown (normally solvers return a status instead).
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace hdi
