// The command-line conventions of every soilbin tool, in one place:
//  - long flags (Boost.Program_options), `--help`/`-h` on every tool and subcommand, `--version`;
//  - `-q`/`--quiet` (errors only) and `-v`/`--verbose` on stderr (core/logging.h);
//  - exit codes 0 ok, 1 failure, 2 usage (exit_code.h): a flag the parser rejects, a missing
//    required flag or an unknown subcommand is a usage error; a Status from the work is mapped by
//    ReportAndExit (kInvalidArgument → 2, anything else → 1);
//  - a tool with subcommands dispatches with RunSubcommands and parses each subcommand's own
//    flags with ParseSubcommand (flags.h): a flag of another subcommand is a usage error.
#ifndef SOILBIN_CLI_CLI_H_
#define SOILBIN_CLI_CLI_H_

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <vector>

#include "soilbin/cli/exit_code.h"
#include "soilbin/core/status.h"

namespace soilbin::cli {

namespace po = boost::program_options;

// Adds --help, --version, --quiet and --verbose to `desc`, parses argv (with `positional`, may
// be null), applies the verbosity and runs `run`. Returns the process exit code.
int ParseAndRun(const std::string& tool, int argc, char** argv, po::options_description& desc,
                const po::positional_options_description* positional,
                const std::function<Status()>& run);

struct Subcommand {
  std::string name;
  std::string summary;                   // One line for the tool's usage text.
  std::function<int(int, char**)> main;  // Gets argv from the subcommand name on.
};

// `tool <subcommand> [options]`: dispatches to the named subcommand; `tool --help` lists them.
int RunSubcommands(const std::string& tool, int argc, char** argv,
                   const std::vector<Subcommand>& subcommands);

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_CLI_H_
