hdi_add_library(disk
  SOURCES src/disk.cpp src/topography.cpp src/disk_speed.cpp src/actuator.cpp src/disk_surface.cpp
          src/shock.cpp src/profile_files.cpp src/fe_disk.cpp
  PUBLIC_DEPS hdi::core
  PRIVATE_DEPS fmt::fmt)
