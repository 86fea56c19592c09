add_executable(hdi main.cpp cmd_geometry.cpp cmd_fly.cpp cmd_convert.cpp cmd_dynamic.cpp cmd_lul.cpp)
target_link_libraries(hdi PRIVATE hdi::simulation CLI11::CLI11 fmt::fmt hdi_warnings)
