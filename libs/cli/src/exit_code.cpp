#include "soilbin/cli/exit_code.h"

#include <fmt/format.h>

#include <cstdio>

namespace soilbin::cli {

int ReportAndExit(const char* tool, const Status& status) {
  if (status.ok()) return kExitOk;
  fmt::print(stderr, "{}: error: {}\n", tool, status.ToString());
  return status.code() == StatusCode::kInvalidArgument ? kExitUsage : kExitFailure;
}

}  // namespace soilbin::cli
