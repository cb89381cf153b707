# soilbin-doe: designs of experiments and response-surface fits; the commands are libs/optimize
# (doe_commands.h).
soilbin_app(NAME soilbin-doe SOURCES main.cpp
            DEPS soilbin::optimize soilbin::cli soilbin::core Boost::program_options)
