hdi_add_library(contact
  SOURCES src/version.cpp src/cells.cpp src/asperity_integrals.cpp src/asperity.cpp src/surface_forces.cpp
          src/impact.cpp src/elastic_contact.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
