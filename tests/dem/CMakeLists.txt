# Physics tests of the DEM core. Files ending in _long_test.cpp run physics for seconds (a fully
# settled bed): they form dem_long_test, labelled `long` (the sanitizer build skips them).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
file(GLOB _long_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_long_test.cpp")
list(REMOVE_ITEM _tests ${_long_tests})
soilbin_test(NAME dem_test SOURCES ${_tests} DEPS soilbin::dem)
soilbin_test(NAME dem_long_test SOURCES ${_long_tests} DEPS soilbin::dem LABELS long)
# The DEM physics tests each set their own material and geometry (kRho, kG, kR, kLx, ...) in
# their anonymous namespaces, with values that differ from file to file: a unity build
# (SOILBIN_UNITY) would merge them, so these two binaries compile one file at a time.
foreach(_t dem_test dem_long_test)
  if(TARGET ${_t})
    set_target_properties(${_t} PROPERTIES UNITY_BUILD OFF)
  endif()
endforeach()
