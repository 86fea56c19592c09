hdi_add_catch_test(test_simulation PREFIX "simulation: "
  SOURCES test_run_file.cpp test_case_file.cpp test_fly_job.cpp test_sensitivity.cpp test_fly_runs.cpp test_contact_loads.cpp test_dynamics_file.cpp
          test_dynamic_solver.cpp test_dynamic_job.cpp
  LIBS hdi::simulation fmt::fmt)
