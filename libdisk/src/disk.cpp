#include "hdi/disk/version.hpp"

namespace hdi::disk {
const char* library_version() { return "hdi::disk 0.1.0"; }
}  // namespace hdi::disk
