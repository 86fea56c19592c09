hdi_add_library(airbearing
  SOURCES src/geometry.cpp src/rail_file.cpp src/surface.cpp src/geometry_grid.cpp src/adaptive_grid.cpp src/gas.cpp src/reynolds.cpp src/reynolds_solve.cpp src/bearing.cpp src/steady.cpp src/adaptive_steady.cpp src/svg.cpp src/models.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt SuiteSparse::UMFPACK OpenMP::OpenMP_CXX)
