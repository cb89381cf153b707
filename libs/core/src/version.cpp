#include "soilbin/core/version.h"

#include "git_commit.h"  // Generated at build time: SOILBIN_GIT_COMMIT.
#include "version_info.h"

namespace soilbin {

const char* Version() { return SOILBIN_VERSION; }
const char* GitCommit() { return SOILBIN_GIT_COMMIT; }

std::string VersionString() {
  std::string s = std::string("soilbin ") + Version();
  if (GitCommit()[0] != '\0') s += std::string(" (git ") + GitCommit() + ")";
  return s;
}

}  // namespace soilbin
