#include "soilbin/core/logging.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace soilbin {
namespace {
std::atomic<Verbosity> g_verbosity{Verbosity::kNormal};
std::mutex g_log_mutex;
}  // namespace

void SetVerbosity(Verbosity v) { g_verbosity.store(v); }
Verbosity GetVerbosity() { return g_verbosity.load(); }

bool IsLogged(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return true;
    case LogLevel::kWarning:
    case LogLevel::kInfo:
      return GetVerbosity() >= Verbosity::kNormal;
    case LogLevel::kDebug:
      return GetVerbosity() >= Verbosity::kVerbose;
  }
  return true;
}

void LogLine(LogLevel level, std::string_view message) {
  if (!IsLogged(level)) return;
  const char* prefix = "";
  switch (level) {
    case LogLevel::kError:
      prefix = "error: ";
      break;
    case LogLevel::kWarning:
      prefix = "warning: ";
      break;
    case LogLevel::kInfo:
      prefix = "";
      break;
    case LogLevel::kDebug:
      prefix = "debug: ";
      break;
  }
  std::string line = std::string("soilbin: ") + prefix + std::string(message) + "\n";
  std::lock_guard<std::mutex> lock(g_log_mutex);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace soilbin
