# Tool-level tests: tests/apps/<tool>/ runs the built program soilbin-<tool> (every folder with a
# CMakeLists.txt; each globs its *_test.cpp into one binary).
file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _dirs)
foreach(dir IN LISTS _dirs)
  if(EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
