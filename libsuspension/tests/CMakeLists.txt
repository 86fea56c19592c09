hdi_add_catch_test(test_suspension PREFIX "suspension: "
  SOURCES test_structural.cpp test_multistate.cpp test_fe.cpp test_mutation.cpp test_base_shock.cpp
  LIBS hdi::suspension fmt::fmt)
