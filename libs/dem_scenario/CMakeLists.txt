# dem_scenario: YAML scenario files for the DEM core, loaded by io's configuration loader and
# validated against data_schema/dem_scenario.schema.json (embedded at build time).
soilbin_library(NAME dem_scenario PUBLIC_DEPS soilbin::dem
                PRIVATE_DEPS soilbin::io nlohmann_json::nlohmann_json)
file(READ "${PROJECT_SOURCE_DIR}/data_schema/dem_scenario.schema.json" SOILBIN_DEM_SCHEMA)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/schema_text.cpp.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp" @ONLY)
target_sources(soilbin_dem_scenario PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${PROJECT_SOURCE_DIR}/data_schema/dem_scenario.schema.json")
