# Shared test helpers (ExpectClose, test-data and sample-data paths, a scratch directory).
add_library(soilbin_test_util STATIC common/test_util.cpp)
target_include_directories(soilbin_test_util PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/common")
target_link_libraries(soilbin_test_util PUBLIC GTest::gtest soilbin::core PRIVATE soilbin_build_flags)
target_compile_definitions(soilbin_test_util PRIVATE
  SOILBIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SOILBIN_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/sample_data"
  SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SOILBIN_BINARY_DIR="${CMAKE_BINARY_DIR}")

file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _dirs)
foreach(dir IN LISTS _dirs)
  if(EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
