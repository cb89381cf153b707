// File helpers with the project's guarantees: inputs are only read, outputs are written
// atomically (a temporary file in the same directory, flushed, then renamed over the target), so
// a crash or a full disk never leaves a half-written table behind.
#ifndef SOILBIN_CORE_FILE_UTIL_H_
#define SOILBIN_CORE_FILE_UTIL_H_

#include <filesystem>
#include <string>
#include <string_view>

#include "soilbin/core/status.h"

namespace soilbin {

// Reads a whole file; the error names the path and the OS reason.
Result<std::string> ReadFileToString(const std::filesystem::path& path);

// Writes `contents` to `path` atomically; creates missing parent directories.
Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace soilbin

#endif  // SOILBIN_CORE_FILE_UTIL_H_
