# Finds UMFPACK (SuiteSparse, Debian libsuitesparse-dev, which ships no CMake config) -> SuiteSparse::UMFPACK.
include_guard(GLOBAL)
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(UMFPACK_LIBRARY umfpack)
find_library(AMD_LIBRARY amd)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseUmfpack REQUIRED_VARS UMFPACK_INCLUDE_DIR UMFPACK_LIBRARY AMD_LIBRARY
                                  SUITESPARSECONFIG_LIBRARY)
if(SuiteSparseUmfpack_FOUND AND NOT TARGET SuiteSparse::UMFPACK)
  add_library(SuiteSparse::UMFPACK UNKNOWN IMPORTED)
  set(_ss_libs ${AMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  if(CHOLMOD_LIBRARY)
    list(APPEND _ss_libs ${CHOLMOD_LIBRARY})
  endif()
  set_target_properties(SuiteSparse::UMFPACK PROPERTIES IMPORTED_LOCATION ${UMFPACK_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${UMFPACK_INCLUDE_DIR} INTERFACE_LINK_LIBRARIES "${_ss_libs}")
endif()
