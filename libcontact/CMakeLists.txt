hdi_add_library(contact
  SOURCES src/contact.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
