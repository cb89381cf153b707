# soilbin-tine: the analytic narrow-tine models beside the DEM (docs/tine-model.md); the commands
# are libs/tine (commands.h).
soilbin_app(NAME soilbin-tine SOURCES main.cpp flags.cpp
            DEPS soilbin::tine soilbin::cli soilbin::core Boost::program_options)
