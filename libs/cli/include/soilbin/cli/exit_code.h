// The exit codes of every command-line tool in apps/, and the mapping of a Status onto them.
//
// Exit codes: 0 success, 1 a runtime failure (bad data, I/O, some runs failed), 2 a usage error
// (unknown flag, a flag of another subcommand, missing argument, invalid option value).
#ifndef SOILBIN_CLI_EXIT_CODE_H_
#define SOILBIN_CLI_EXIT_CODE_H_

#include "soilbin/core/status.h"

namespace soilbin::cli {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2 };

// Prints "soilbin-<tool>: error: <status>" to stderr and returns the exit code for it:
// kInvalidArgument means the command line was wrong (2); everything else is a failure (1).
int ReportAndExit(const char* tool, const Status& status);

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_EXIT_CODE_H_
