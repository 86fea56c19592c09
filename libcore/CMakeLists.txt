# The program's version and the commit it was built from, fixed when CMake configures (docs/design.md
# "Provenance"): `git describe --always --dirty` of this source tree, or HDI_GIT_DESCRIBE when given (a source
# tarball), else "unknown (not a git checkout)". A tree inside another project's repository is not ours: the
# commit is taken only when the repository's top level is this project's source folder.
set(HDI_GIT_DESCRIBE "" CACHE STRING "Commit to record when the source is not a git checkout (empty: git describe)")
set(hdi_commit "${HDI_GIT_DESCRIBE}")
if(NOT hdi_commit)
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE hdi_git_top RESULT_VARIABLE hdi_git_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(hdi_git_rc EQUAL 0)
      file(REAL_PATH "${hdi_git_top}" hdi_git_top)
      file(REAL_PATH "${PROJECT_SOURCE_DIR}" hdi_src_top)
    endif()
    if(hdi_git_rc EQUAL 0 AND hdi_git_top STREQUAL hdi_src_top)
      execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE hdi_commit
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    endif()
  endif()
endif()
if(NOT hdi_commit)
  set(hdi_commit "unknown (not a git checkout)")
endif()
set(HDI_VERSION "${PROJECT_VERSION}")
set(HDI_COMMIT "${hdi_commit}")
configure_file(src/build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)

hdi_add_library(core
  SOURCES src/error.cpp src/log.cpp src/text_reader.cpp src/grid.cpp src/interpolation.cpp src/grid_io.cpp src/fortran_format.cpp src/png.cpp src/big_vector.cpp src/memory.cpp src/interrupt.cpp
          src/digest.cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt PNG::PNG OpenSSL::Crypto)
