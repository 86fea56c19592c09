hdi_add_library(disk
  SOURCES src/disk.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
