hdi_add_catch_test(test_disk PREFIX "disk: "
  SOURCES test_shapes.cpp test_surface.cpp test_kinematics.cpp test_shock.cpp test_files.cpp test_mutation.cpp test_fe_disk.cpp
  LIBS hdi::disk fmt::fmt)
