soilbin_library(NAME core PUBLIC_DEPS fmt::fmt)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/version_info.h.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/version_info.h" @ONLY)
target_include_directories(soilbin_core PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# The commit this build came from, for provenance records and run fingerprints (empty outside a
# git checkout): written at every build (cmake/WriteGitCommit.cmake rewrites the header only when
# the commit or the tree's dirty state changed), so a rebuild after a commit reports the new one.
find_package(Git QUIET)
set(_git_header "${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.h")
set(_git_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_git_header})
if(GIT_FOUND)
  list(APPEND _git_args -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" ${_git_args}
                        -P "${PROJECT_SOURCE_DIR}/cmake/WriteGitCommit.cmake")
add_custom_target(soilbin_git_commit
                  COMMAND "${CMAKE_COMMAND}" ${_git_args}
                          -P "${PROJECT_SOURCE_DIR}/cmake/WriteGitCommit.cmake"
                  BYPRODUCTS "${_git_header}"
                  COMMENT "" VERBATIM)
add_dependencies(soilbin_core soilbin_git_commit)
