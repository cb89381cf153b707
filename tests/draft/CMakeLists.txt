file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME draft_test SOURCES ${_tests}
             DEPS soilbin::draft soilbin::io soilbin::synth nlohmann_json::nlohmann_json)
# dem_traces_test also runs the tool on a list of traces.
add_dependencies(draft_test soilbin-draft)
