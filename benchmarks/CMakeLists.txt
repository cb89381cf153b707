# Benchmarks (google/benchmark or timed CLI runs). Each subfolder with a CMakeLists.txt is added.
file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _dirs)
foreach(dir IN LISTS _dirs)
  if(EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
