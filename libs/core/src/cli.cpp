#include "soilbin/core/cli.h"

#include <fmt/format.h>

#include <cstdio>

namespace soilbin {

int ReportAndExit(const char* tool, const Status& status) {
  if (status.ok()) return kExitOk;
  fmt::print(stderr, "{}: error: {}\n", tool, status.ToString());
  return status.code() == StatusCode::kInvalidArgument ? kExitUsage : kExitFailure;
}

}  // namespace soilbin
