# The hdisim Python module: the compiled part hdisim._core (pybind11) and the pure-Python package (python/hdisim),
# laid out in ${PROJECT_BINARY_DIR}/python so that PYTHONPATH=build/release/python imports it from the build tree,
# and installed to ${HDI_PYTHON_INSTALL_DIR} (relative to the prefix).
set(hdi_python_dir ${PROJECT_BINARY_DIR}/python)

pybind11_add_module(hdi_python_core MODULE NO_EXTRAS src/module.cpp)  # NO_EXTRAS: no LTO (minutes of linking)
set_target_properties(hdi_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${hdi_python_dir}/hdisim)
target_link_libraries(hdi_python_core PRIVATE hdi::simulation hdi_warnings)

# The package's Python files, copied beside the module at every build (so the build tree is importable).
file(GLOB_RECURSE hdi_python_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/hdisim
     ${CMAKE_CURRENT_SOURCE_DIR}/hdisim/*.py)
set(hdi_python_copies)
foreach(f ${hdi_python_sources})
  add_custom_command(OUTPUT ${hdi_python_dir}/hdisim/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/hdisim/${f} ${hdi_python_dir}/hdisim/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hdisim/${f})
  list(APPEND hdi_python_copies ${hdi_python_dir}/hdisim/${f})
endforeach()
add_custom_target(hdi_python ALL DEPENDS ${hdi_python_copies} hdi_python_core)

if(HDI_INSTALL)
  install(TARGETS hdi_python_core LIBRARY DESTINATION ${HDI_PYTHON_INSTALL_DIR}/hdisim)
  install(DIRECTORY hdisim/ DESTINATION ${HDI_PYTHON_INSTALL_DIR}/hdisim FILES_MATCHING PATTERN "*.py"
          PATTERN "__pycache__" EXCLUDE)
endif()

# pytest from ctest: one ctest test per file, so that ctest -j runs them side by side (they run hdi too).
if(HDI_BUILD_TESTS AND TARGET hdi)
  file(GLOB hdi_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${hdi_python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${hdi_python_dir};HDI_EXE=$<TARGET_FILE:hdi>;HDI_SOURCE_DIR=${PROJECT_SOURCE_DIR};HDI_TEST_TMP=${PROJECT_BINARY_DIR}/python-tests;MPLBACKEND=Agg")
  endforeach()
  # The installed package (the "packaging: install" test's prefix): it imports from there, and the installed hdi
  # finds it for hdi plot.
  set(prefix ${PROJECT_BINARY_DIR}/tests/pkg_prefix)
  set(shared ${PROJECT_SOURCE_DIR}/../shared)
  if(NOT EXISTS ${shared})  # a git worktree one level deeper
    set(shared ${PROJECT_SOURCE_DIR}/../../shared)
  endif()
  add_test(NAME "packaging: the installed Python package imports from the prefix"
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${HDI_PYTHON_INSTALL_DIR}
                   ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/installed_import.py ${prefix})
  add_test(NAME "packaging: the installed hdi plot finds the installed package"
           COMMAND ${prefix}/bin/hdi plot stiffness ${shared}/cases/tfc3/reference-output/single
                   --out ${PROJECT_BINARY_DIR}/python-tests/installed-plot)
  set_tests_properties("packaging: the installed Python package imports from the prefix"
                       "packaging: the installed hdi plot finds the installed package" PROPERTIES
                       FIXTURES_REQUIRED hdi_installed)
  set_tests_properties("packaging: the installed hdi plot finds the installed package" PROPERTIES
                       PASS_REGULAR_EXPRESSION "wrote [^\n]*installed-plot/stiffness.png")
endif()
