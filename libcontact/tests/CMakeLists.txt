hdi_add_catch_test(test_contact PREFIX "contact: "
  SOURCES test_asperity_integrals.cpp test_asperity.cpp test_surface_forces.cpp test_impact.cpp
          test_elastic_contact.cpp test_validation.cpp test_cells.cpp
  LIBS hdi::contact fmt::fmt)
