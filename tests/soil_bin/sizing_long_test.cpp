// The auto-sized bin runs (tests/data/soil_bin/bin_auto_tiny.yaml: bin_tiny's cross-section,
// 12 mm particles, the half against the mirror plane, length and travel from the rule for
// 450 mm/s and 40 mm): the steady window the travel was sized for is found inside the travel, and
// the run reports the numbers it used. The same bin cut short (a failure zone of a quarter depth,
// so the end wall stands 15 mm ahead of the tool's front) is reported as too tight. DEM runs:
// labelled long.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

BinRunSummary RunCondition(const BinSettings& b, const std::filesystem::path& dir) {
  const auto cache =
      testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
  auto bed = PrepareBed(b, cache);
  EXPECT_TRUE(bed.ok()) << bed.status().ToString();
  if (!bed.ok()) return {};
  auto r = RunBin(b, *bed, {450, 40}, dir);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : BinRunSummary{};
}

bool Warns(const BinRunSummary& r, const std::string& what) {
  for (const auto& w : r.warnings) {
    if (w.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(BinSizingRunTest, TheAutoBinHoldsItsSteadyWindowAndTheCutBinIsReportedTight) {
  testing::ScratchDir dir;
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_auto_tiny.yaml"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto terms = ComputeSizing(*s);
  ASSERT_TRUE(terms.ok());
  const BinRunSummary ok = RunCondition(*s, dir.path() / "auto");
  // The steady window: found, at least the routine's minimum long, after the ramp and before the
  // end of the travel (the stroke lasts travel / v + ramp_time / 2).
  ASSERT_TRUE(ok.steady_found) << ok.steady_reason;
  const double end = s->travel / 0.45 + 0.5 * s->ramp_time;
  EXPECT_GE(ok.steady_end_s - ok.steady_start_s, s->steady.min_duration_s - 1e-9);
  EXPECT_GE(ok.steady_start_s, s->ramp_time);
  EXPECT_LE(ok.steady_end_s, end);
  EXPECT_GT(ok.draft_N, 0.0);
  // The numbers the run used are in its summary.
  auto text = ReadFileToString(dir.path() / "auto" / "summary.json");
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(*text);
  EXPECT_DOUBLE_EQ(j.at("length_m").get<double>(), s->length);
  EXPECT_DOUBLE_EQ(j.at("travel_m").get<double>(), s->travel);
  EXPECT_DOUBLE_EQ(j.at("sizing").at("length_m").get<double>(), terms->length_m);
  EXPECT_TRUE(j.at("sizing").at("auto_length").get<bool>());
  ASSERT_TRUE(std::isfinite(ok.reach_ahead_m));
  EXPECT_FALSE(Warns(ok, "outside the envelope"));

  // Cut short: the rule with a quarter-depth failure zone leaves the end wall 10 mm + the 18 mm
  // wall margin ahead of the tool's front; the loosened soil gets there, and the run says so.
  BinSettings cut = *s;
  cut.sizing.failure_zone_depths = 0.25;
  cut.sizing.approach_depths = terms->approach_depths;  // The same travel.
  ASSERT_TRUE(ApplySizing(&cut).ok());
  ASSERT_NEAR(cut.travel, s->travel, 1e-12);
  ASSERT_LT(cut.length, s->length - 0.09);
  cut.sizing.max_speed_mm_s = 400;
  const BinRunSummary tight = RunCondition(cut, dir.path() / "cut");
  EXPECT_TRUE(Warns(tight, "beyond the failure zone the sizing assumes")) << tight.reach_ahead_m;
  EXPECT_TRUE(Warns(tight, "end wall")) << tight.end_wall_clearance_m;
  EXPECT_LT(tight.end_wall_clearance_m, cut.WallMargin());
  // The cut bin's end wall truncates the failure zone: its loosened soil reaches far less ahead
  // of the tool than in the auto bin (measured: 14 against 113 mm).
  EXPECT_GT(ok.reach_ahead_m, tight.reach_ahead_m + 0.05);
  // And its condition (450 mm/s) lies beyond the envelope it now claims (400 mm/s; the box is
  // the same, so is the bed): flagged.
  EXPECT_TRUE(Warns(tight, "outside the envelope"));
}

}  // namespace
}  // namespace soilbin::soil_bin
