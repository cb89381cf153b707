soilbin_library(NAME processing
                PUBLIC_DEPS soilbin::core soilbin::session soilbin::archive soilbin::draft
                soilbin::imaging
                PRIVATE_DEPS soilbin::report soilbin::figure nlohmann_json::nlohmann_json)
