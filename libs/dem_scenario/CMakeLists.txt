# dem_scenario: YAML scenario files for the DEM core, loaded by io's configuration loader and
# validated against data_schema/dem_scenario.schema.json (embedded at build time).
soilbin_library(NAME dem_scenario PUBLIC_DEPS soilbin::dem
                PRIVATE_DEPS soilbin::io nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_dem_scenario SCHEMA dem_scenario CONSTANT kDemScenarioSchema)
