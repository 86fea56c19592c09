add_executable(hdi main.cpp cmd_geometry.cpp cmd_fly.cpp cmd_convert.cpp cmd_dynamic.cpp cmd_plot.cpp cmd_shock.cpp
               cmd_lul.cpp cmd_sweep.cpp)
target_link_libraries(hdi PRIVATE hdi::simulation CLI11::CLI11 fmt::fmt hdi_warnings)
# hdi plot runs the Python package's plot scripts with the interpreter CMake found (Debian's python3 first)
if(Python_EXECUTABLE)
  target_compile_definitions(hdi PRIVATE HDI_PYTHON_EXECUTABLE="${Python_EXECUTABLE}")
endif()
if(HDI_PYTHON_INSTALL_DIR)
  target_compile_definitions(hdi PRIVATE HDI_PYTHON_INSTALL_DIR="${HDI_PYTHON_INSTALL_DIR}")
endif()

# `mpirun -n N hdi sweep run ...` hands the runs out over MPI when MPI is found (optional: without it, hdi sweep run
# has the local and Slurm executors only).
option(HDI_WITH_MPI "Build the MPI executor of hdi sweep run (when an MPI is found)" ON)
if(HDI_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(HDI_WITH_MPI AND MPI_CXX_FOUND)
  target_sources(hdi PRIVATE sweep_mpi.cpp)
  target_link_libraries(hdi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hdi PRIVATE HDI_HAVE_MPI=1)
  set_property(GLOBAL PROPERTY HDI_SWEEP_MPI ON)  # the tests start mpirun
  message(STATUS "hdi sweep: MPI executor on (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "hdi sweep: MPI executor off (no MPI found, or HDI_WITH_MPI=OFF)")
endif()
