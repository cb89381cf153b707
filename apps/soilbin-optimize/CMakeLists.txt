soilbin_app(NAME soilbin-optimize SOURCES main.cpp
            DEPS soilbin::stats soilbin::io soilbin::core Boost::program_options
                 nlohmann_json::nlohmann_json)
