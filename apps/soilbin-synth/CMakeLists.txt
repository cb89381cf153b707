# soilbin-synth: one file per subcommand (subcommand.h); new subcommands are picked up by the glob.
file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
soilbin_app(NAME soilbin-synth SOURCES ${_sources}
            DEPS soilbin::synth soilbin::io soilbin::cli soilbin::core Boost::program_options
                 nlohmann_json::nlohmann_json)
