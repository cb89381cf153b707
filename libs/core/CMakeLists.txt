soilbin_library(NAME core PUBLIC_DEPS fmt::fmt)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/version_info.h.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/version_info.h" @ONLY)
target_include_directories(soilbin_core PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# The commit this build came from, for provenance records (empty outside a git checkout).
find_package(Git QUIET)
set(_commit "")
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=10
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE _commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp" PROPERTIES
                            COMPILE_DEFINITIONS "SOILBIN_GIT_COMMIT=\"${_commit}\"")
