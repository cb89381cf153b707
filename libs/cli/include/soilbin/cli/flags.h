// Helpers for a tool's typed flags structs (one per subcommand, the structs in the libraries that
// run the subcommands): the scheduler flags (scheduler_flags.h) as the sweep libraries take them
// (sweep/scheduling.h), and a subcommand's own flags parsed with a flag of another subcommand as
// a usage error that names the subcommands it belongs to. A flag bound to a std::optional is
// OptionalValue (optional_value.h, included here).
#ifndef SOILBIN_CLI_FLAGS_H_
#define SOILBIN_CLI_FLAGS_H_

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/optional_value.h"
#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/core/status.h"
#include "soilbin/sweep/scheduling.h"

namespace soilbin::cli {

// ResolveSchedulerFlags, typed as sweep::SchedulingOptions.
Result<sweep::SchedulingOptions> ResolveScheduling(const SchedulerFlagValues& values,
                                                   std::vector<std::string> command_line);

// This program's absolute path followed by `argv[0..argc)` (a subcommand's argv starts at its
// name): the command line a Slurm array task runs again.
std::vector<std::string> TaskCommandLine(int argc, char** argv);

// Declares the flags of subcommand `command` (options and positional arguments), bound to the
// caller's flags struct. Declaring another subcommand's flags over the same struct is harmless:
// only the declarations that are parsed write to it.
using DescribeFlags =
    std::function<void(const std::string& command, boost::program_options::options_description*,
                       boost::program_options::positional_options_description*)>;

// `tool command` with its own flags `own`: the first `--NAME` (or `--NAME=VALUE`) in
// argv[1..argc) that `own` does not define is a usage error naming those of `commands` whose
// flags (`describe`) define it: "TOOL: usage error: --NAME is not a flag of `TOOL COMMAND` (it
// belongs to: a, b)" on stderr, and the return value is 2 (exit usage). Returns 0 when every flag
// is the command's own or nobody's (the parser then reports an unknown flag as it does).
int RejectForeignFlags(const std::string& tool, const std::string& command, int argc, char** argv,
                       const boost::program_options::options_description& own,
                       const std::vector<std::string>& commands, const DescribeFlags& describe);

// How a subcommand presents itself where a tool keeps its own words (empty: the default).
struct SubcommandText {
  std::string caption;  // First line(s) of its --help; default "TOOL COMMAND options".
  std::string prefix;   // Before its parser and run errors; default "TOOL COMMAND".
};

// `tool command [flags]`, argv from the subcommand's name on: the command's flags as `describe`
// declares them, a flag of another of `commands` refused by name (RejectForeignFlags), then
// ParseAndRun with `run`. Returns the exit code.
int ParseSubcommand(const std::string& tool, const std::string& command, int argc, char** argv,
                    const std::vector<std::string>& commands, const DescribeFlags& describe,
                    const std::function<Status()>& run, const SubcommandText& text = {});

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_FLAGS_H_
