#pragma once
/// \file Library identification of hdi::contact (its models arrive with their issues; see docs/design.md).
namespace hdi::contact {
/// Name and version of this library, e.g. "hdi::contact 0.1.0".
const char* library_version();
}  // namespace hdi::contact
