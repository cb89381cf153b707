// The mirror plane and the active zone on the tiny bin (tests/data/soil_bin/bin_tiny.yaml, 12 mm
// particles, 140 mm of travel at 450 mm/s, 40 mm deep): the half bin reports the full tool's
// outputs, and the active zone freezes part of the bed without moving the draft beyond the
// tiny bin's scatter (about 13 % seed to seed). DEM runs: labelled long. The measured checks on
// a longer bin with several seeds are benchmarks/dem/mirror_plane.sh and active_zone.sh.
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

BinRunSummary RunTiny(bool mirror, bool zone, const std::filesystem::path& dir) {
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  BinSettings b = *s;
  b.mirror_plane = mirror;
  b.active_zone = zone;
  b.wake_distance = 0.06;
  const auto cache =
      testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
  auto bed = PrepareBed(b, cache);
  EXPECT_TRUE(bed.ok()) << bed.status().ToString();
  auto r = RunBin(b, *bed, {450, 40}, dir);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : BinRunSummary{};
}

TEST(SoilBinMirrorZoneTest, HalfBinGivesTheFullToolsOutputsAndTheZoneFreezesTheFarBed) {
  testing::ScratchDir dir;
  const BinRunSummary full = RunTiny(false, false, dir.path() / "full");
  const BinRunSummary half = RunTiny(true, false, dir.path() / "half");
  const BinRunSummary zone = RunTiny(true, true, dir.path() / "zone");
  ASSERT_TRUE(full.steady_found && half.steady_found && zone.steady_found);
  // Half the particles (less those carved by the half shank).
  EXPECT_NEAR(static_cast<double>(half.particles) / full.particles, 0.5, 0.03);
  // The full tool: no lateral force by symmetry, the draft doubled (a half draft would be ~50 %
  // off), the rupture profile mirrored (a half profile would give no cavity or half the area).
  EXPECT_EQ(half.lateral_N, 0.0);
  EXPECT_NEAR(half.draft_N / full.draft_N, 1.0, 0.3) << full.ToString() << "\n" << half.ToString();
  EXPECT_GT(half.vertical_N * full.vertical_N, 0.0);
  ASSERT_TRUE(full.rupture_found && half.rupture_found) << half.rupture_reason;
  EXPECT_NEAR(half.rupture_mm2 / full.rupture_mm2, 1.0, 0.4);
  for (const auto& w : half.warnings) EXPECT_EQ(w.find("mirror plane"), std::string::npos) << w;
  // The active zone: part of the bed frozen on average, the draft within the scatter.
  EXPECT_EQ(half.frozen_fraction, 0.0);
  EXPECT_GT(zone.frozen_fraction, 0.05);
  EXPECT_NEAR(zone.draft_N / half.draft_N, 1.0, 0.2) << zone.ToString();
  EXPECT_EQ(zone.particles, half.particles);
}

}  // namespace
}  // namespace soilbin::soil_bin
