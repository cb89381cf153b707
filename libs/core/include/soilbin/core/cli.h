// Conventions shared by every command-line tool in apps/.
//
// Exit codes: 0 success, 1 a runtime failure (bad data, I/O, some runs failed), 2 a usage error
// (unknown flag, missing argument, invalid option value).
#ifndef SOILBIN_CORE_CLI_H_
#define SOILBIN_CORE_CLI_H_

#include "soilbin/core/status.h"

namespace soilbin {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2 };

// Prints "soilbin-<tool>: error: <status>" to stderr and returns the exit code for it:
// kInvalidArgument means the command line was wrong (2); everything else is a failure (1).
int ReportAndExit(const char* tool, const Status& status);

}  // namespace soilbin

#endif  // SOILBIN_CORE_CLI_H_
