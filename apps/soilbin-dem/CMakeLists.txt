soilbin_app(NAME soilbin-dem SOURCES main.cpp flags.cpp
            DEPS soilbin::soil_bin soilbin::dem_scenario soilbin::cli soilbin::core
                 Boost::program_options)
