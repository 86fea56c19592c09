hdi_add_library(suspension
  SOURCES src/suspension.cpp src/structural.cpp src/spring_damper.cpp src/multistate.cpp src/fe_suspension.cpp
          src/fe_files.cpp src/modal_suspension.cpp src/generator.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
