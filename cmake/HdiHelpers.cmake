# Helper functions shared by every library, test and app of hdisim.
include_guard(GLOBAL)

# Warning flags, applied privately to our own targets only.
add_library(hdi_warnings INTERFACE)
target_compile_options(hdi_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${HDI_WARNINGS_AS_ERRORS}>>:-Werror>)

# hdi_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates target hdi_<name> with alias hdi::<name>; public headers in lib<name>/include.
# Only the include directory of the library itself and of its declared dependencies is visible,
# so a sibling library's header does not compile unless the dependency is declared.
function(hdi_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target hdi_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(hdi::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME hdi_${name}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
                                  $<BUILD_INTERFACE:hdi_warnings>)
  set_property(GLOBAL APPEND PROPERTY HDI_LIBRARY_TARGETS ${target})
endfunction()

# hdi_add_catch_test(<exe> PREFIX <ctest-name-prefix> SOURCES ... LIBS ...)
# One Catch2 executable; every TEST_CASE becomes a ctest test named "<prefix><test case name>".
function(hdi_add_catch_test exe)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;LIBS" ${ARGN})
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE hdi_catch_main ${ARG_LIBS} hdi_warnings)
  target_compile_definitions(${exe} PRIVATE
    HDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HDI_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  catch_discover_tests(${exe} TEST_PREFIX "${ARG_PREFIX}" PROPERTIES TIMEOUT 600)
endfunction()
