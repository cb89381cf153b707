# cli: the command-line conventions every tool in apps/ shares (Boost.Program_options is its API):
# exit codes (exit_code.h), subcommands each parsing its own flags (cli.h, flags.h), optional and
# parsed flag values (optional_value.h), and the scheduler flags of the tools that run sweeps
# (hence soilbin::sweep).
soilbin_library(NAME cli PUBLIC_DEPS soilbin::core soilbin::sweep Boost::program_options
                PRIVATE_DEPS fmt::fmt)
