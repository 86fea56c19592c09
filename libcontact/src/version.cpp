#include "hdi/contact/version.hpp"

namespace hdi::contact {
const char* library_version() { return "hdi::contact 0.1.0"; }
}  // namespace hdi::contact
