// The mirror plane and the active zone on the tiny bin (tests/data/soil_bin/bin_tiny.yaml, 12 mm
// particles, 140 mm of travel at 450 mm/s, 40 mm deep): the half bin reports the full tool's
// outputs (draft within the tiny bin's scatter of the full bin's), and the active zone freezes
// part of the bed and keeps the draft of the same order (one run of a tiny bin cannot do more). DEM
// runs: labelled long. The measured checks on a longer bin with several seeds are
// benchmarks/dem/mirror_plane.sh and active_zone.sh.
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

// The mean draft over the run after the first 0.1 s (forces.csv): the tiny bin's stroke is too
// short for the lab's steady window to be stable (it finds 80-220 ms windows), the plain mean is.
double MeanDraft(const std::filesystem::path& dir) {
  auto t = ReadForceTrace(dir / "forces.csv");
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; t.ok() && i < t->time_s.size(); ++i) {
    if (t->time_s[i] < 0.1) continue;
    sum += t->draft_N[i];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

BinRunSummary RunTiny(bool mirror, bool zone, const std::filesystem::path& dir) {
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  BinSettings b = *s;
  b.mirror_plane = mirror;
  b.active_zone = zone;
  b.wake_distance = 0.1;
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
  const double d_full = MeanDraft(dir.path() / "full"), d_half = MeanDraft(dir.path() / "half"),
               d_zone = MeanDraft(dir.path() / "zone");
  ASSERT_GT(d_full, 0.0);
  // Half the particles (less those carved by the half shank).
  EXPECT_NEAR(static_cast<double>(half.particles) / full.particles, 0.5, 0.03);
  // The full tool: no lateral force by symmetry, the draft doubled (a half draft would be ~50 %
  // off), the rupture profile mirrored (a half profile would give no cavity or half the area).
  EXPECT_EQ(half.lateral_N, 0.0);
  EXPECT_NEAR(d_half / d_full, 1.0, 0.35) << d_half << " vs " << d_full << " N";
  EXPECT_GT(half.vertical_N * full.vertical_N, 0.0);
  ASSERT_TRUE(full.rupture_found && half.rupture_found) << half.rupture_reason;
  EXPECT_NEAR(half.rupture_mm2 / full.rupture_mm2, 1.0, 0.4);
  for (const auto& w : half.warnings) EXPECT_EQ(w.find("mirror plane"), std::string::npos) << w;
  // The active zone: part of the bed frozen on average, and the draft of the same order. On this
  // tiny, coarse bin one run is one chaotic realisation (the half bin's draft scatters by ~20 %
  // from bed to bed, and its within-run SD is half the mean): measured 0.72 here with a 100 mm
  // wake distance, against -0.2 % on the 900 mm benchmark bin (docs/resolution.md). The bounds
  // catch a frozen front that acts as a wall (draft up severalfold) or dead soil (near zero).
  EXPECT_EQ(half.frozen_fraction, 0.0);
  EXPECT_GT(zone.frozen_fraction, 0.05) << zone.frozen_fraction;
  EXPECT_GT(d_zone / d_half, 0.5) << d_zone << " vs " << d_half << " N";
  EXPECT_LT(d_zone / d_half, 1.5) << d_zone << " vs " << d_half << " N";
  EXPECT_TRUE(zone.rupture_found) << zone.rupture_reason;
  EXPECT_EQ(zone.particles, half.particles);
}

}  // namespace
}  // namespace soilbin::soil_bin
