add_library(hdi_catch_main STATIC catch_main.cpp)
target_link_libraries(hdi_catch_main PUBLIC Catch2::Catch2)
# Helpers shared by every library's tests (temp_folder.hpp).
target_include_directories(hdi_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Unit tests live beside each library: lib<name>/tests/CMakeLists.txt registers them.
foreach(lib core airbearing disk contact suspension simulation)
  if(EXISTS ${PROJECT_SOURCE_DIR}/lib${lib}/tests/CMakeLists.txt)
    add_subdirectory(${PROJECT_SOURCE_DIR}/lib${lib}/tests ${CMAKE_CURRENT_BINARY_DIR}/lib${lib})
  endif()
endforeach()

# The command-line tool on the bundled example.
if(TARGET hdi)
  add_test(NAME "app: hdi geometry on the tfc3 example"
           COMMAND hdi geometry ${PROJECT_SOURCE_DIR}/examples/tfc3/rail.dat --out ${CMAKE_CURRENT_BINARY_DIR}/app_tfc3)
  set_tests_properties("app: hdi geometry on the tfc3 example" PROPERTIES
    PASS_REGULAR_EXPRESSION "rails             8 \\(8 step, 0 ramp\\).*wall profiles     4.*points of interest 4")
  add_test(NAME "app: hdi fly at the reference attitude gives the reference fly heights on tfc3"
           COMMAND hdi fly ${PROJECT_SOURCE_DIR}/examples/tfc3 --fixed-attitude --attitude 6.8718 117.281 -2.175
                   --out ${CMAKE_CURRENT_BINARY_DIR}/app_fly)
  set_tests_properties("app: hdi fly at the reference attitude gives the reference fly heights on tfc3" PROPERTIES
    PASS_REGULAR_EXPRESSION "converged.*fly height at the points of interest: 2.839 3.347 3.872 33.99[23] nm")
  add_test(NAME "app: hdi fly finds the flying attitude of tfc3"
           COMMAND hdi fly ${PROJECT_SOURCE_DIR}/examples/tfc3 --out ${CMAKE_CURRENT_BINARY_DIR}/app_fly_height)
  set_tests_properties("app: hdi fly finds the flying attitude of tfc3" PROPERTIES
    PASS_REGULAR_EXPRESSION "air bearing force 0[.](80[0-9]*|799[0-9]*) g.*fly height solution: .*stiffness")
  add_test(NAME "app: hdi geometry names file and line of a bad rail.dat"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3/rail.dat -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_rail.cmake)
  add_test(NAME "app: hdi convert turns tfc3 run.dat into case.toml and back"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3 -P ${CMAKE_CURRENT_SOURCE_DIR}/convert_case.cmake)
  add_test(NAME "app: hdi convert turns the tfc3-dynamic dynamics.def into a TOML dynamic case and back"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3-dynamic -P ${CMAKE_CURRENT_SOURCE_DIR}/convert_dynamic.cmake)
  add_test(NAME "app: hdi fly refuses a bad command-line value with exit status 2"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3 -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_cli.cmake)
  add_test(NAME "app: hdi fly in a case folder reads rail.dat and run.dat there, exit 1 and 4 with a failed row"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3 -P ${CMAKE_CURRENT_SOURCE_DIR}/fly_legacy.cmake)
  add_test(NAME "app: hdi fly stopped by a signal keeps its finished runs and says where it stopped; threads wait passively"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fly_interrupt.sh $<TARGET_FILE:hdi> ${PROJECT_SOURCE_DIR}/examples/tfc3
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("app: hdi fly stopped by a signal keeps its finished runs and says where it stopped; threads wait passively" PROPERTIES
    PASS_REGULAR_EXPRESSION "PASS: stopped in run" FAIL_REGULAR_EXPRESSION "FAIL:")
  add_test(NAME "app: hdi dynamic runs tfc3-dynamic on a coarse grid and writes the 4.21 history files"
           COMMAND hdi dynamic ${PROJECT_SOURCE_DIR}/examples/tfc3-dynamic --grid 33 --end-time 2e-6 --threads 1
                   --out ${CMAKE_CURRENT_BINARY_DIR}/app_dynamic)
  set_tests_properties("app: hdi dynamic runs tfc3-dynamic on a coarse grid and writes the 4.21 history files" PROPERTIES
    PASS_REGULAR_EXPRESSION "completed after 20 steps \\(33 x 33 grid.*wrote [^\n]*fhhist.dat.*wrote [^\n]*dynamic.json")
  add_test(NAME "app: hdi shock runs tfc3-shock with the FE disk on a coarse grid and writes shock.dat"
           COMMAND hdi shock ${PROJECT_SOURCE_DIR}/examples/tfc3-shock --grid 33 --end-time 3e-6 --threads 1
                   --out ${CMAKE_CURRENT_BINARY_DIR}/app_shock)
  set_tests_properties("app: hdi shock runs tfc3-shock with the FE disk on a coarse grid and writes shock.dat" PROPERTIES
    PASS_REGULAR_EXPRESSION "completed after 30 steps \\(33 x 33 grid.*wrote [^\n]*shock.dat.*wrote [^\n]*shock.json.*minimum clearance")
  add_test(NAME "app: hdi dynamic stopped by a signal keeps its steps, and its restart equals an uninterrupted run"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dynamic_interrupt.sh $<TARGET_FILE:hdi>
                   ${PROJECT_SOURCE_DIR}/examples/tfc3-dynamic ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("app: hdi dynamic stopped by a signal keeps its steps, and its restart equals an uninterrupted run" PROPERTIES
    PASS_REGULAR_EXPRESSION "PASS: stopped at step" FAIL_REGULAR_EXPRESSION "FAIL:")
  add_test(NAME "app: hdi lul unloads tfc3-lul on a coarse grid and writes 421.40's files"
           COMMAND hdi lul ${PROJECT_SOURCE_DIR}/examples/tfc3-lul --grid 34 --dt 1e-6 --threads 1
                   --out ${CMAKE_CURRENT_BINARY_DIR}/app_lul)
  set_tests_properties("app: hdi lul unloads tfc3-lul on a coarse grid and writes 421.40's files" PROPERTIES
    PASS_REGULAR_EXPRESSION "completed after [0-9]+ steps.*unload cleared.*wrote [^\n]*nload.dat.*wrote [^\n]*lul.json")
  add_test(NAME "app: hdi lul refuses a 4.21 dynamics.def without the L/UL section, naming it"
           COMMAND hdi lul ${PROJECT_SOURCE_DIR}/examples/tfc3-dynamic --grid 25)
  set_tests_properties("app: hdi lul refuses a 4.21 dynamics.def without the L/UL section, naming it" PROPERTIES
    PASS_REGULAR_EXPRESSION "error: [^\n]*dynamics.def: field 'Dynamic Load/Unload': expected")
  add_test(NAME "app: hdi lul stopped by a signal keeps its finished steps and says where it stopped"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lul_interrupt.sh $<TARGET_FILE:hdi>
                   ${PROJECT_SOURCE_DIR}/examples/tfc3-lul ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("app: hdi lul stopped by a signal keeps its finished steps and says where it stopped" PROPERTIES
    PASS_REGULAR_EXPRESSION "PASS: stopped at step" FAIL_REGULAR_EXPRESSION "FAIL:")
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME "app: the JSON files of hdi fly, dynamic and geometry parse with Python's json and their provenance holds the inputs' SHA-256"
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/json_files.py $<TARGET_FILE:hdi>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties("app: the JSON files of hdi fly, dynamic and geometry parse with Python's json and their provenance holds the inputs' SHA-256"
      PROPERTIES PASS_REGULAR_EXPRESSION "PASS: hdi geometry" FAIL_REGULAR_EXPRESSION "FAIL:")
  endif()
  add_test(NAME "app: hdi --version prints the version and the commit" COMMAND hdi --version)
  set_tests_properties("app: hdi --version prints the version and the commit" PROPERTIES
    PASS_REGULAR_EXPRESSION "hdisim ${PROJECT_VERSION}, commit [^)]+\\)")
  add_test(NAME "app: hdi convert names file line and key of a bad TOML case"
           COMMAND ${CMAKE_COMMAND} -DHDI=$<TARGET_FILE:hdi> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DSRC=${PROJECT_SOURCE_DIR}/examples/tfc3 -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_case.cmake)
endif()
if(TARGET example_fly_case)
  add_test(NAME "example: fly_case finds the tfc3 attitude"
           COMMAND example_fly_case ${PROJECT_SOURCE_DIR}/examples/tfc3 ${CMAKE_CURRENT_BINARY_DIR}/example_fly)
  # run.dat's 0.8 g at the reference's g = 9.81 is 7.848 mN; its load tolerance 1e-4: 7.8472-7.8488 mN
  set_tests_properties("example: fly_case finds the tfc3 attitude" PROPERTIES
    PASS_REGULAR_EXPRESSION "run 1: converged hm [0-9.]+ nm.*load 7\\.84[78] mN")
endif()
if(TARGET example_geometry_summary)
  add_test(NAME "example: geometry_summary on tfc3"
           COMMAND example_geometry_summary ${PROJECT_SOURCE_DIR}/examples/tfc3/rail.dat)
endif()

# Packaging: install, then build consumers with find_package and with add_subdirectory.
add_test(NAME "packaging: install"
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${CMAKE_CURRENT_BINARY_DIR}/pkg_prefix)
set_tests_properties("packaging: install" PROPERTIES FIXTURES_SETUP hdi_installed)
add_test(NAME "packaging: find_package consumer builds and runs"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/find_package
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/pkg_prefix
                 -DCMAKE_BUILD_TYPE=Release
                 --test-command consumer ${PROJECT_SOURCE_DIR}/examples/tfc3/rail.dat ${PROJECT_SOURCE_DIR}/examples/tfc3/run.dat)
set_tests_properties("packaging: find_package consumer builds and runs" PROPERTIES FIXTURES_REQUIRED hdi_installed
  PASS_REGULAR_EXPRESSION "8 rails, [0-9]+ pieces; run.dat grid 193 x 193; hdi::disk [0-9.]+, hdi::contact [0-9.]+; suspension linked")
# The embedded build compiles every library from source once more (it took about half of ctest's time). What it
# proves is that they configure, compile and link as a subproject, not how fast the result runs (the main build
# does that): so without optimization (-O0 takes 50-80 % of -O2's compile time: fly_job.cpp 4.7 s against 9.2 s
# CPU, reynolds_solve.cpp 5.7 s against 7.2 s) and with two make jobs.
add_test(NAME "packaging: add_subdirectory consumer builds and runs"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/add_subdirectory
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_add_subdirectory --build-generator ${CMAKE_GENERATOR}
                 --build-options -DHDISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Debug
                                 -DCMAKE_CXX_FLAGS_DEBUG=-O0
                 --test-command consumer ${PROJECT_SOURCE_DIR}/examples/tfc3/rail.dat ${PROJECT_SOURCE_DIR}/examples/tfc3/run.dat)
set_tests_properties("packaging: add_subdirectory consumer builds and runs" PROPERTIES TIMEOUT 900
  ENVIRONMENT "MAKEFLAGS=-j2"
  PASS_REGULAR_EXPRESSION "8 rails, [0-9]+ pieces; run.dat grid 193 x 193; hdi::disk [0-9.]+, hdi::contact [0-9.]+; suspension linked")

# Layering: with only hdi::airbearing's include path, its own header compiles and a sibling's does not.
set(hdi_ab_inc "-I$<JOIN:$<TARGET_PROPERTY:hdi_airbearing,INTERFACE_INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>")
add_test(NAME "layering: a library's own header compiles with its include path"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${hdi_ab_inc}
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/own_include.cpp COMMAND_EXPAND_LISTS)
add_test(NAME "layering: a sibling library's header does not compile without the dependency"
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${hdi_ab_inc}
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/sibling_include.cpp COMMAND_EXPAND_LISTS)
set_tests_properties("layering: a sibling library's header does not compile without the dependency" PROPERTIES
  PASS_REGULAR_EXPRESSION "hdi/disk/version.hpp: No such file or directory")

# hdi sweep: the executors give one table; a killed sweep resumes (tests/sweep/tfc3-36.toml: 36 runs at 49 x 49).
if(TARGET hdi)
  get_property(hdi_sweep_mpi GLOBAL PROPERTY HDI_SWEEP_MPI)
  if(hdi_sweep_mpi)
    set(hdi_sweep_mpi 1)
  else()
    set(hdi_sweep_mpi 0)
  endif()
  foreach(mode mpi slurm)
    if(mode STREQUAL "mpi")
      set(name "app: hdi sweep gives the same table with the local executor and with mpirun -n 2")
    else()
      set(name "app: hdi sweep gives the same table with the local executor and with a one-node Slurm job array")
    endif()
    add_test(NAME "${name}"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_executors.sh $<TARGET_FILE:hdi>
                     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/tfc3-36.toml ${CMAKE_CURRENT_BINARY_DIR} ${mode} ${hdi_sweep_mpi})
    set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
      PASS_REGULAR_EXPRESSION "PASS: local and" FAIL_REGULAR_EXPRESSION "FAIL:" RUN_SERIAL TRUE)
  endforeach()
  add_test(NAME "app: hdi sweep plan lists the 17 radius/skew runs of the example sweep"
           COMMAND hdi sweep plan ${PROJECT_SOURCE_DIR}/examples/sweeps/tfc3-radius.toml)
  set_tests_properties("app: hdi sweep plan lists the 17 radius/skew runs of the example sweep" PROPERTIES
    PASS_REGULAR_EXPRESSION "17 run\\(s\\).*\n +1 +15 mm +-7.6 deg\n.*\n +17 +31 mm +9.9 deg\n")
  add_test(NAME "app: hdi sweep killed half-way resumes and finishes with every run exactly once"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume.sh $<TARGET_FILE:hdi>
                   ${CMAKE_CURRENT_SOURCE_DIR}/sweep/tfc3-36.toml ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("app: hdi sweep killed half-way resumes and finishes with every run exactly once" PROPERTIES
    TIMEOUT 600 PASS_REGULAR_EXPRESSION "PASS: killed after" FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
