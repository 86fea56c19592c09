hdi_add_library(core
  SOURCES src/error.cpp src/log.cpp src/text_reader.cpp src/grid.cpp src/interpolation.cpp src/grid_io.cpp src/fortran_format.cpp src/png.cpp src/big_vector.cpp src/memory.cpp src/interrupt.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
