# cli: the command-line conventions every tool in apps/ shares (Boost.Program_options is its API).
soilbin_library(NAME cli PUBLIC_DEPS soilbin::core Boost::program_options)
