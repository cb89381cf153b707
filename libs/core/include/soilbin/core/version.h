// The soilbin version and, when built from a git checkout, the commit, for provenance records.
#ifndef SOILBIN_CORE_VERSION_H_
#define SOILBIN_CORE_VERSION_H_

#include <string>

namespace soilbin {

const char* Version();        // "0.1.0".
const char* GitCommit();      // Short hash, with "-dirty" for a modified tree; "" outside git.
std::string VersionString();  // "soilbin 0.1.0 (git 1a2b3c4)".

}  // namespace soilbin

#endif  // SOILBIN_CORE_VERSION_H_
