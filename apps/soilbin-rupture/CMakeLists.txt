soilbin_app(NAME soilbin-rupture SOURCES main.cpp settings.cpp
            DEPS soilbin::imaging soilbin::profile soilbin::cli soilbin::core
                 nlohmann_json::nlohmann_json)
