#pragma once
/// \file Library identification of hdi::suspension (its models arrive with their issues; see docs/design.md).
namespace hdi::suspension {
/// Name and version of this library, e.g. "hdi::suspension 0.1.0".
const char* library_version();
}  // namespace hdi::suspension
