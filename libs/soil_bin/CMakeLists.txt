# soil_bin: the virtual soil bin with the injector shank (bed preparation at a target bulk
# density, shank runs, steady draft with the lab routine, rupture from the particles, figures)
# and its sweep unit (docs/soil-bin.md).
soilbin_library(NAME soil_bin
                PUBLIC_DEPS soilbin::dem soilbin::dem_scenario soilbin::signal soilbin::profile
                            soilbin::sweep soilbin::core
                PRIVATE_DEPS soilbin::figure soilbin::io nlohmann_json::nlohmann_json)
file(READ "${PROJECT_SOURCE_DIR}/data_schema/soil_bin.schema.json" SOILBIN_BIN_SCHEMA)
file(READ "${PROJECT_SOURCE_DIR}/data_schema/sweep.schema.json" SOILBIN_SWEEP_SCHEMA)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/schema_text.cpp.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp" @ONLY)
target_sources(soilbin_soil_bin PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp")
target_include_directories(soilbin_soil_bin PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${PROJECT_SOURCE_DIR}/data_schema/soil_bin.schema.json"
             "${PROJECT_SOURCE_DIR}/data_schema/sweep.schema.json")
