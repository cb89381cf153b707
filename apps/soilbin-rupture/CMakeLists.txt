soilbin_app(NAME soilbin-rupture SOURCES main.cpp settings.cpp
            DEPS soilbin::imaging soilbin::profile soilbin::core Boost::program_options
                 nlohmann_json::nlohmann_json)
