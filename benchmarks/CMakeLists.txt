add_executable(bench_geometry bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE hdi::airbearing fmt::fmt hdi_warnings)
target_compile_definitions(bench_geometry PRIVATE HDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
