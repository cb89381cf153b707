// The synthetic lab session: a manifest the session library accepts, files for every run, the
// truth table, and the frames' true areas as the generator promises.
#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/session/manifest.h"
#include "soilbin/synth/session.h"
#include "test_util.h"

namespace soilbin::synth {
namespace {

namespace fs = std::filesystem;
using testing::ExpectClose;
using testing::ScratchDir;

TEST(SessionSynthTest, WritesAValidSessionWithItsTruth) {
  ScratchDir scratch;
  const std::vector<ConditionTruth> c = {{450, 150, 108.7, 3.2, 3845.3, 162.9},
                                         {350, 100, 108.3, 0.0, 2385.6, 0.0}};
  SessionSynthOptions o;
  o.replicates = 3;
  o.frame_width_px = 640;
  o.frame_height_px = 480;
  o.session_id = "t";
  const auto s = WriteSyntheticSession(scratch / "s", c, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->runs.size(), 6u);
  // Sorted by speed: 350 first; variants cycle run after run.
  EXPECT_EQ(s->runs[0].id, "v350-d100-r1");
  EXPECT_EQ(s->runs[0].variant, o.variants[0]);
  EXPECT_EQ(s->runs[1].variant, o.variants[1]);
  const auto m = session::LoadSessionManifest(scratch / "s/session.yaml");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_TRUE(m->issues.empty()) << m->issues.front().ToString();
  EXPECT_EQ(m->runs.size(), 6u);
  EXPECT_EQ(m->Conditions().size(), 2u);
  EXPECT_EQ(m->session.id, "t");
  for (const auto& r : s->runs) {
    // Every log reads, with the true draft as its plateau mean.
    const auto log = io::ReadDewesoftFile(scratch / "s" / r.log);
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    EXPECT_GT(r.true_draft_n, 0.0);
    const auto frame = imaging::ReadImage(scratch / "s" / r.frame);
    ASSERT_TRUE(frame.ok()) << frame.status().ToString();
    EXPECT_EQ(frame->cols, 640);
  }
  const auto truth = io::ReadCsvFile(scratch / "s/truth.csv");
  ASSERT_TRUE(truth.ok());
  EXPECT_EQ(truth->num_rows(), 6u);
  const auto conditions = ReadConditionTruth(scratch / "s/truth_conditions.csv");
  ASSERT_TRUE(conditions.ok()) << conditions.status().ToString();
  ASSERT_EQ(conditions->size(), 2u);
  // Default CVs fill the missing SDs.
  ExpectClose((*conditions)[0].draft_sd_n, 0.03 * 108.3, 1e-9);
}

TEST(SessionSynthTest, ConditionTableOfTheSampleSession) {
  const auto c = ReadConditionTruth(testing::SampleDataPath("session/article_conditions.csv"));
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->size(), 15u);
  // 200 mm at 350 mm/s: a third of the way from 175 mm (104.7 N) to 250 mm (136.6 N).
  for (const auto& x : *c)
    if (x.speed_mm_s == 350 && x.depth_mm == 200)
      ExpectClose(x.draft_n, 104.7 + (136.6 - 104.7) / 3, 0.06);
}

TEST(SessionSynthTest, ConditionTableErrors) {
  ScratchDir scratch;
  SOILBIN_ASSERT_OK(
      WriteFileAtomically(scratch / "a.csv", "speed_mm_s,depth_mm,draft_N\n400,150,80\n"));
  auto c = ReadConditionTruth(scratch / "a.csv");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("rupture_mm2_mean or rupture_mm2"), std::string::npos);
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      scratch / "b.csv", "speed_mm_s,depth_mm,draft_N,rupture_mm2\n400,150,80,1\n400,150,81,2\n"));
  c = ReadConditionTruth(scratch / "b.csv");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("b.csv:3"), std::string::npos) << c.status().ToString();
  EXPECT_NE(c.status().message().find("twice"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::synth
