soilbin_app(NAME soilbin-draft SOURCES main.cpp
            DEPS soilbin::draft soilbin::cli soilbin::core Boost::program_options)
