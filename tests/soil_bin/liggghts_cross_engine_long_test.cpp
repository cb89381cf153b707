// The same condition of the tiny bin (tests/data/soil_bin/bin_tiny.yaml, about 3,500 particles of
// 12 mm, the shared test bed) on the bundled engine and on LIGGGHTS 3.8 (the exported deck, 1
// and 2 MPI ranks): the steady draft and the rupture area (the same analysis of the particles'
// start and end positions, bin_analysis.h) agree within the bin's packing scatter. The engines
// start from the same bed bytes, but a granular flow is chaotic: any difference in the arithmetic
// (the summation order of 2 ranks is one) grows like a change of packing, so the expected
// difference is that of two seeds (docs/scale-out.md#liggghts has the measured numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "soilbin/soil_bin/liggghts_deck.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

namespace fs = std::filesystem;

// The rupture area's bound: like the draft's, the difference of two packings of this coarse bin.
constexpr double kRuptureBound = 0.5;

fs::path BedCache() {
  return testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
}

TEST(LiggghtsCrossEngineTest, TheTinyBinOnLiggghtsAgreesWithTheBundledEngine) {
  ASSERT_EQ(std::system("command -v liggghts >/dev/null && command -v mpirun >/dev/null"), 0)
      << "liggghts and mpirun come from scripts/setup (packages liggghts, openmpi-bin)";
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  s->figures = false;
  auto bed = PrepareBed(*s, BedCache());
  ASSERT_TRUE(bed.ok()) << bed.status().ToString();
  testing::ScratchDir dir;
  const Condition c{600, 40};
  RunBinOptions ro;
  ro.num_threads = 1;
  auto ours = RunBin(*s, *bed, c, dir / "soilbin", ro);
  ASSERT_TRUE(ours.ok()) << ours.status().ToString();
  ASSERT_TRUE(ours->steady_found) << ours->steady_reason;
  ASSERT_TRUE(ours->rupture_found) << ours->rupture_reason;

  auto deck = WriteLiggghtsDeck(*s, *bed, c, Variant(), dir / "liggghts");
  ASSERT_TRUE(deck.ok()) << deck.status().ToString();
  EXPECT_EQ(deck->particles, ours->particles);  // The same carve of the same bed.
  EXPECT_DOUBLE_EQ(deck->time_step, ours->time_step);
  EXPECT_EQ(deck->steps, ours->steps);
  EXPECT_TRUE(deck->rolling);  // The bin's model has rolling_epsd: exported as epsd3.
  {
    // A variant of the soil-tool pair changes the shank (type 2), never the bin walls (type 3),
    // which keep the physics file's soil-tool contact, as in the bundled engine's runs.
    double tool_friction = 0;
    for (const auto& p : s->physics.pairs) {
      if ((p.a == s->soil_material && p.b == s->tool_material) ||
          (p.b == s->soil_material && p.a == s->tool_material))
        tool_friction = p.properties.friction;
    }
    ASSERT_GT(tool_friction, 0);
    Variant v;
    v.name = "tool_friction_up";
    v.pairs.push_back({s->soil_material, s->tool_material, {{"friction", 0.77}}, {}, {}});
    auto varied = WriteLiggghtsDeck(*s, *bed, c, v, dir / "varied");
    ASSERT_TRUE(varied.ok()) << varied.status().ToString();
    const std::string in = ReadFileToString(varied->input).value();
    const auto at = in.find("coefficientFriction peratomtypepair 3 ");
    ASSERT_NE(at, std::string::npos) << in;
    std::istringstream row(
        in.substr(at + std::string("coefficientFriction peratomtypepair 3 ").size()));
    double m[9];
    for (double& x : m) row >> x;
    EXPECT_EQ(m[1], 0.77);  // soil-tool
    EXPECT_EQ(m[3], 0.77);
    EXPECT_EQ(m[2], tool_friction);  // soil-walls
    EXPECT_EQ(m[6], tool_friction);
    EXPECT_NE(in.find("primitive type 3 zplane"), std::string::npos);
    EXPECT_NE(in.find("shank.stl type 2"), std::string::npos);
  }
  for (int ranks : {1, 2}) {
    LiggghtsRunOptions lo;
    lo.ranks = ranks;
    auto theirs = RunLiggghtsDeck(*deck, *s, lo);
    ASSERT_TRUE(theirs.ok()) << theirs.status().ToString();
    ASSERT_TRUE(theirs->steady_found) << theirs->steady_reason;
    const double rel = theirs->draft_N / ours->draft_N - 1;
    std::printf("draft: soilbin %.3f N, LIGGGHTS %d rank(s) %.3f N (%+.1f %%)\n", ours->draft_N,
                ranks, theirs->draft_N, 100 * rel);
    EXPECT_GT(theirs->draft_N, 0);
    EXPECT_LT(std::abs(rel), 0.35) << "ranks " << ranks;
    ASSERT_TRUE(theirs->rupture.found) << theirs->rupture.reason;
    const double rel_area = theirs->rupture.rupture_mm2 / ours->rupture_mm2 - 1;
    std::printf(
        "rupture: soilbin %.0f mm2 (width %.0f mm), LIGGGHTS %d rank(s) %.0f mm2 "
        "(width %.0f mm) (%+.1f %%)\n",
        ours->rupture_mm2, ours->width_mm, ranks, theirs->rupture.rupture_mm2,
        theirs->rupture.width_mm, 100 * rel_area);
    EXPECT_LT(std::abs(rel_area), kRuptureBound) << "ranks " << ranks;
    EXPECT_TRUE(std::filesystem::exists(deck->directory / "profile.csv"));
  }
}

}  // namespace
}  // namespace soilbin::soil_bin
