# Every benchmarks/bench_*.cpp becomes a program that prints its figures (never a timed test).
file(GLOB hdi_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${hdi_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hdi::simulation fmt::fmt hdi_warnings)
  target_compile_definitions(${name} PRIVATE HDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
