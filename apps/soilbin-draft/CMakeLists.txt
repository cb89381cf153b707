soilbin_app(NAME soilbin-draft SOURCES main.cpp draft_pipeline.cpp draft_output.cpp
            DEPS soilbin::signal soilbin::io soilbin::figure soilbin::core Boost::program_options
                 nlohmann_json::nlohmann_json)
