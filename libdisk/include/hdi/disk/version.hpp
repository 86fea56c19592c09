#pragma once
/// \file Library identification of hdi::disk (its models arrive with their issues; see docs/design.md).
namespace hdi::disk {
/// Name and version of this library, e.g. "hdi::disk 0.1.0".
const char* library_version();
}  // namespace hdi::disk
