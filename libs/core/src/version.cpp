#include "soilbin/core/version.h"

#include "version_info.h"

#ifndef SOILBIN_GIT_COMMIT
#define SOILBIN_GIT_COMMIT ""
#endif

namespace soilbin {

const char* Version() { return SOILBIN_VERSION; }
const char* GitCommit() { return SOILBIN_GIT_COMMIT; }

std::string VersionString() {
  std::string s = std::string("soilbin ") + Version();
  if (GitCommit()[0] != '\0') s += std::string(" (git ") + GitCommit() + ")";
  return s;
}

}  // namespace soilbin
