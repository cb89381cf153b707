# validation: joins measured and simulated tables and writes the article's validation tables.
soilbin_library(NAME validation PUBLIC_DEPS soilbin::core soilbin::io soilbin::stats soilbin::figure
                soilbin::report
                PRIVATE_DEPS nlohmann_json::nlohmann_json)
