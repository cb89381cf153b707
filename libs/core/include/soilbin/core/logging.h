// Human-facing messages on stderr, filtered by a process-wide verbosity.
//
// Tools set the verbosity from -q (kQuiet: errors only) and -v (kVerbose: debug detail).
// Machine-readable results never go through this: they are written to files.
#ifndef SOILBIN_CORE_LOGGING_H_
#define SOILBIN_CORE_LOGGING_H_

#include <fmt/format.h>

#include <string_view>

namespace soilbin {

enum class Verbosity { kQuiet = 0, kNormal = 1, kVerbose = 2 };
enum class LogLevel { kError, kWarning, kInfo, kDebug };

void SetVerbosity(Verbosity v);
Verbosity GetVerbosity();
bool IsLogged(LogLevel level);

// Writes one line "soilbin: warning: ..." to stderr (thread-safe, one write per line).
void LogLine(LogLevel level, std::string_view message);

template <typename... Args>
void LogError(fmt::format_string<Args...> f, Args&&... args) {
  LogLine(LogLevel::kError, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogWarning(fmt::format_string<Args...> f, Args&&... args) {
  if (IsLogged(LogLevel::kWarning))
    LogLine(LogLevel::kWarning, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogInfo(fmt::format_string<Args...> f, Args&&... args) {
  if (IsLogged(LogLevel::kInfo))
    LogLine(LogLevel::kInfo, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogDebug(fmt::format_string<Args...> f, Args&&... args) {
  if (IsLogged(LogLevel::kDebug))
    LogLine(LogLevel::kDebug, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace soilbin

#endif  // SOILBIN_CORE_LOGGING_H_
