hdi_add_library(simulation
  SOURCES src/geometry_job.cpp src/run_file.cpp src/case_file.cpp src/fly_job.cpp src/fly_setup.cpp src/fly_run.cpp src/result_writers.cpp src/field_files.cpp src/film_shear.cpp src/sensitivity.cpp src/contact_loads.cpp src/model_choices.cpp
          src/dynamic_case.cpp src/dynamics_file.cpp src/dynamic_case_file.cpp
          src/dynamic_solver.cpp src/dynamic_job.cpp src/json_io.cpp src/provenance.cpp src/vtk_files.cpp
          src/shock_job.cpp src/dynamic_setup.cpp src/lul_structure.cpp src/lul_job.cpp src/sweep.cpp
  PUBLIC_DEPS hdi::core hdi::airbearing hdi::disk hdi::contact hdi::suspension
  PRIVATE_DEPS fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
# provenance.cpp asks OpenMP for its default thread count (libgomp is linked through hdi::airbearing)
set_source_files_properties(src/provenance.cpp PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
