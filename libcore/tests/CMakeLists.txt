hdi_add_catch_test(test_core PREFIX "core: "
  SOURCES test_text_reader.cpp test_grid.cpp test_fortran_format.cpp test_png.cpp test_digest.cpp test_memory.cpp test_interrupt.cpp
  LIBS hdi::core fmt::fmt PNG::PNG)
