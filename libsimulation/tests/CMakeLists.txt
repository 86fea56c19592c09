hdi_add_catch_test(test_simulation PREFIX "simulation: "
  SOURCES test_run_file.cpp test_case_file.cpp test_fly_job.cpp test_sensitivity.cpp test_fly_runs.cpp test_contact_loads.cpp
          test_dynamics_file.cpp
          test_mutation.cpp
          test_dynamic_solver.cpp test_dynamic_job.cpp test_shock_job.cpp
          test_tfc3_attitude.cpp test_provenance.cpp test_fields_vtk.cpp test_lul.cpp test_sweep.cpp
  LIBS hdi::simulation fmt::fmt nlohmann_json::nlohmann_json)

# Our legacy files against the reference's (gzip-compressed in data/tfc3_reference): zlib reads them.
find_package(ZLIB)
if(ZLIB_FOUND)
  hdi_add_catch_test(test_legacy_outputs PREFIX "simulation: "
    SOURCES test_legacy_outputs.cpp
    LIBS hdi::simulation fmt::fmt ZLIB::ZLIB)
endif()
