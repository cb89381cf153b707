soilbin_app(NAME soilbin-archive SOURCES main.cpp
            DEPS soilbin::archive soilbin::cli soilbin::core Boost::program_options)
