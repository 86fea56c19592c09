add_executable(example_geometry_summary geometry_summary.cpp)
target_link_libraries(example_geometry_summary PRIVATE hdi::airbearing fmt::fmt hdi_warnings)
add_executable(example_fly_case fly_case.cpp)
target_link_libraries(example_fly_case PRIVATE hdi::simulation fmt::fmt hdi_warnings)
