# The end-to-end diagnosis on data with a hidden effect (issue 10): the DEM, the synthetic lab
# session, processing, the archive, validation and the diagnosis, through the real tools.
soilbin_test(NAME pipeline_test SOURCES hidden_effect_test.cpp
             DEPS soilbin::core soilbin::io nlohmann_json::nlohmann_json LABELS long)
if(TARGET pipeline_test)
  add_dependencies(pipeline_test soilbin-dem soilbin-synth soilbin-session soilbin-archive
                   soilbin-validate soilbin-diagnose)
  # One test case runs 42 DEM runs (632 s measured on the shared 2-core machine at load ~10;
  # less on idle cores): more than the test presets' default timeout of 300 s. The include file
  # runs after gtest_discover_tests has defined the case.
  set(_timeout "${CMAKE_CURRENT_BINARY_DIR}/pipeline_timeout.cmake")
  # pipeline_test_TESTS (the discovered names) is empty until the test is built.
  file(WRITE "${_timeout}"
       "if(pipeline_test_TESTS)\n"
       "  set_tests_properties(\${pipeline_test_TESTS} PROPERTIES TIMEOUT 900)\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_timeout}")
endif()
