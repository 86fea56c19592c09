hdi_add_catch_test(test_airbearing_geometry PREFIX "geometry: "
  SOURCES test_rail_file.cpp test_surface.cpp test_wall_rules.cpp test_mutation.cpp test_reynolds.cpp test_steady.cpp
          test_adaptive_grid.cpp test_adaptive_steady.cpp test_svg.cpp test_multigrid_robust.cpp
          test_gas.cpp test_transient.cpp
  LIBS hdi::airbearing fmt::fmt ZLIB::ZLIB)
