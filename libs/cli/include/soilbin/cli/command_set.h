// Tools whose commands share one command line, `tool COMMAND [OPERAND] [options]`, with every
// flag declared once (soilbin-archive: `--format` for list, show and export): each command names
// the flags it takes, and a flag given to a command that does not take it is a usage error
// ("--yes does not apply to 'list'"), as is a missing or unknown COMMAND, an operand that the
// command does not take or a missing one. The conventions of cli.h hold: `--help`/`-h`,
// `--version`, `-q`/`--quiet`, `-v`/`--verbose` (added to the common flags), exit codes 0 ok,
// 1 failure, 2 usage, a Status from the command mapped by ReportAndExit.
//
// Use it where one option table serves several commands; where each subcommand has a flag set of
// its own (soilbin-rupture, soilbin-synth), RunSubcommands with ParseAndRun per subcommand.
#ifndef SOILBIN_CLI_COMMAND_SET_H_
#define SOILBIN_CLI_COMMAND_SET_H_

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::cli {

struct CommandSpec {
  std::string name;
  // The command's one positional argument, as the usage text names it ("FOLDER", "SESSION_ID");
  // empty: the command takes none.
  std::string operand;
  // Long names of the flags the command takes beside the common ones.
  std::vector<std::string> flags;
  // Runs the command with its operand (empty where it takes none), after the flags were checked.
  std::function<Status(const std::string& operand)> run;
};

struct CommandSet {
  std::string tool;
  // Printed by --help before the flag groups (usage line, description, the commands).
  std::string usage;
  // Flags every command takes (--archive, --wait-s); --help, --version, -q and -v are added here.
  boost::program_options::options_description* common = nullptr;
  // The other flag groups, in the order --help prints them.
  std::vector<const boost::program_options::options_description*> groups;
  std::vector<CommandSpec> commands;
};

// Parses argv against the common flags and every group, checks the command, its operand and its
// flags, applies the verbosity and runs the command. Returns the process exit code.
int RunCommandSet(const CommandSet& set, int argc, char** argv);

// The check RunCommandSet applies, for a tool that parses on its own: InvalidArgument naming the
// first flag in `vm` that was given (not defaulted) and is neither in `allowed` nor in `common`.
Status CheckCommandFlags(const boost::program_options::variables_map& vm,
                         const std::string& command, const std::vector<std::string>& allowed,
                         const std::vector<std::string>& common);

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_COMMAND_SET_H_
