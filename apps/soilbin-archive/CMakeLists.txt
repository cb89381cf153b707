soilbin_app(NAME soilbin-archive SOURCES main.cpp
            DEPS soilbin::archive soilbin::session soilbin::io soilbin::core
                 Boost::program_options nlohmann_json::nlohmann_json)
