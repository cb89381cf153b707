# soil_bin: the virtual soil bin with the injector shank (bed preparation at a target bulk
# density, shank runs, steady draft with the lab routine, rupture from the particles, figures)
# and its sweep unit (docs/soil-bin.md).
soilbin_library(NAME soil_bin
                PUBLIC_DEPS soilbin::dem soilbin::dem_scenario soilbin::signal soilbin::profile
                            soilbin::sweep soilbin::core
                PRIVATE_DEPS soilbin::figure soilbin::io nlohmann_json::nlohmann_json)
target_include_directories(soilbin_soil_bin PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
soilbin_embed_schema(TARGET soilbin_soil_bin SCHEMA soil_bin CONSTANT kSoilBinSchema)
soilbin_embed_schema(TARGET soilbin_soil_bin SCHEMA sweep CONSTANT kSweepSchema)
