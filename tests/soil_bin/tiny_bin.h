// The tests' smallest bin file (tests/data/soil_bin/bin_tiny.yaml: 12 mm particles in a
// 320 x 180 mm box), loaded once per call; a broken file is a broken invariant of the suite.
#ifndef SOILBIN_TESTS_SOIL_BIN_TINY_BIN_H_
#define SOILBIN_TESTS_SOIL_BIN_TINY_BIN_H_

#include "soilbin/core/check.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {

inline BinSettings TinyBin() {
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  SOILBIN_CHECK(s.ok()) << s.status().ToString();
  return *s;
}

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_TESTS_SOIL_BIN_TINY_BIN_H_
