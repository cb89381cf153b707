// Child processes for the reliability tests that kill or race real tool runs (archive faults,
// DEM resume): a tool from the build started without waiting, its stdout and stderr in one log
// file, and its end as an exit code (128 + signal when a signal ended it).
#ifndef SOILBIN_TESTS_RELIABILITY_CHILD_PROCESS_H_
#define SOILBIN_TESTS_RELIABILITY_CHILD_PROCESS_H_

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_util.h"

extern char** environ;

namespace soilbin::testing {

enum class LogMode { kTruncate, kAppend };

// Starts the tool `name` of this build (bin/) with `args`; stdout and stderr go to `log`. The
// process id, or -1 when it could not be started.
inline pid_t SpawnTool(const std::string& name, std::vector<std::string> args,
                       const std::filesystem::path& log, LogMode mode = LogMode::kTruncate) {
  args.insert(args.begin(), BinaryPath(name).string());
  std::vector<char*> raw;
  for (auto& a : args) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const int flags = O_WRONLY | O_CREAT | (mode == LogMode::kAppend ? O_APPEND : O_TRUNC);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), flags, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, raw[0], &fa, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Waits for `pid`: its exit code, 128 + the signal that ended it, or -1 when it is not a child.
// `*signalled` tells which of the first two it was.
inline int WaitChild(pid_t pid, bool* signalled = nullptr) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (signalled) *signalled = WIFSIGNALED(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace soilbin::testing

#endif  // SOILBIN_TESTS_RELIABILITY_CHILD_PROCESS_H_
