#include "hdi/suspension/version.hpp"

namespace hdi::suspension {
const char* library_version() { return "hdi::suspension 0.1.0"; }
}  // namespace hdi::suspension
