hdi_add_library(suspension
  SOURCES src/suspension.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
