#pragma once
/// \file All of hdi::contact: asperity contact, surface forces, impact and elastic contact (see docs/contact.md).
#include "hdi/contact/asperity.hpp"
#include "hdi/contact/asperity_integrals.hpp"
#include "hdi/contact/cells.hpp"
#include "hdi/contact/elastic_contact.hpp"
#include "hdi/contact/impact.hpp"
#include "hdi/contact/surface_forces.hpp"
#include "hdi/contact/version.hpp"
