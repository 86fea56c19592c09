#include "hdi/core/error.hpp"

#include <fmt/format.h>

namespace hdi {
namespace {
std::string compose(const std::string& file, int line, const std::string& field, const std::string& problem) {
  std::string where = file.empty() ? std::string("<input>") : file;
  if (line > 0) where += fmt::format(":{}", line);
  if (field.empty()) return fmt::format("{}: {}", where, problem);
  return fmt::format("{}: field '{}': {}", where, field, problem);
}
}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string problem)
    : Error(compose(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace hdi
