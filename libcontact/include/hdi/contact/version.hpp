#pragma once
/// \file Library identification of hdi::contact (models: asperity.hpp, surface_forces.hpp, impact.hpp,
/// elastic_contact.hpp; see docs/contact.md).
namespace hdi::contact {
/// Name and version of this library, e.g. "hdi::contact 0.1.0".
const char* library_version();
}  // namespace hdi::contact
