cmake_minimum_required(VERSION 3.21)
project(hdisim_add_subdirectory_consumer LANGUAGES CXX)
add_subdirectory(${HDISIM_SOURCE_DIR} hdisim)
# As a subproject hdisim gives its six libraries under hdi:: and nothing else: its tests, apps, examples and
# benchmarks default to off (options default to "is top-level project").
foreach(lib core airbearing disk contact suspension simulation)
  if(NOT TARGET hdi::${lib})
    message(FATAL_ERROR "add_subdirectory(hdisim) did not define hdi::${lib}")
  endif()
endforeach()
foreach(t hdi hdi_catch_main test_core test_airbearing_geometry bench_reynolds example_fly_case)
  if(TARGET ${t})
    message(FATAL_ERROR "add_subdirectory(hdisim) defined ${t}: a subproject must build only the libraries")
  endif()
endforeach()
add_executable(consumer ../consumer.cpp)
# hdi::simulation depends on every other library: each of them is built here from source and linked.
target_link_libraries(consumer PRIVATE hdi::simulation hdi::airbearing hdi::disk hdi::contact hdi::suspension)
