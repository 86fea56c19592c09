#include "hdi/core/log.hpp"

namespace hdi::core {
Logger& null_logger() {
  static NullLogger logger;
  return logger;
}
}  // namespace hdi::core
