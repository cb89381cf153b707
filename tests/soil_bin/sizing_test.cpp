// The automatic sizing of the bin length and the tool's travel (BinSizing, ComputeSizing,
// ApplySizing; docs/resolution.md "Only the bin length the steady window needs"): the rule's
// arithmetic against the equations worked by hand, the `auto` keys, and the refusals. No DEM run
// (the run on a tiny auto-sized bin is sizing_long_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

// 12 mm particles (wall margin 18 mm), the article's shank (45 deg, 110 mm fore-aft), steady
// options of a reduced bin: 500 Hz, a 0.1 s running average (h = 25 samples = 0.05 s), a 0.08 s
// minimum window.
std::string Bin(const std::string& length, const std::string& travel, const std::string& sizing) {
  return "physics: ../../../sample_data/dem/soil_bin_physics.yaml\n"
         "bin: {length: " +
         length +
         ", width: 0.18, height: 0.14}\n"
         "particles: {diameter: 0.012}\nbed: {height: 0.09}\n"
         "tool: {start_x: 0.08, travel: " +
         travel +
         ", ramp_time: 0.02}\n"
         "output: {force_interval_s: 0.002}\n"
         "steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08}\n" +
         (sizing.empty() ? std::string() : "sizing: " + sizing + "\n");
}

const std::filesystem::path& Where() {
  static const auto p = testing::TestDataPath("soil_bin/inline.yaml");
  return p;
}

TEST(BinSizingTest, TheRuleByHand) {
  auto s = ParseBinYaml(Bin("auto", "auto", "{max_speed_mm_s: 450, max_depth_mm: 40}"), Where());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto r = ComputeSizing(*s);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // phi = 30 deg: beta = 30 deg, r / D = cot 45 + cot 30 = 1 + sqrt(3).
  const double k = 1.0 + std::sqrt(3.0);
  EXPECT_NEAR(r->failure_zone_depths, k, 1e-12);
  EXPECT_NEAR(r->failure_zone_m, 0.04 * k, 1e-12);
  EXPECT_NEAR(r->approach_m, 0.04 * k, 1e-12);  // Default: one failure zone.
  EXPECT_NEAR(r->running_half_s, 0.05, 1e-12);
  EXPECT_NEAR(r->steady_window_s, 0.18, 1e-12);  // min_duration + running window.
  EXPECT_NEAR(r->ramp_m, 0.5 * 0.45 * 0.02, 1e-12);
  // travel = a + v (2 h + window + force interval) = 0.10928 + 0.45 (0.1 + 0.18 + 0.002).
  const double travel = 0.04 * k + 0.45 * 0.282;
  EXPECT_NEAR(r->travel_m, travel, 1e-12);
  EXPECT_NEAR(r->tool_front_m, 0.110 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r->wall_margin_m, 0.018, 1e-12);
  const double length = 0.08 + travel + 0.110 / std::sqrt(2.0) + 0.04 * k + 0.018;
  EXPECT_NEAR(r->length_m, length, 1e-12);
  // The file's `auto` keys take the rule's numbers.
  EXPECT_NEAR(s->travel, travel, 1e-12);
  EXPECT_NEAR(s->length, length, 1e-12);
  EXPECT_TRUE(s->sizing.auto_length && s->sizing.auto_travel);
  EXPECT_NEAR(s->length, 0.5212, 1e-4);  // The same, as a number to read.
}

// `tool.start_x: auto` and the sections over the steady stretch, by hand: D = 40 mm at 45 deg
// puts the shank's rear face D cot(45) = 40 mm behind the tip at the surface, plus the 18 mm
// margin; the stretch runs from the approach plus h to the travel's end less h and one force
// interval, at 450 mm/s: v x the 0.18 s window long.
TEST(BinSizingTest, TheStartAndTheSectionsOverTheSteadyStretchByHand) {
  auto with = [](const std::string& travel, const std::string& sections) {
    std::string y = Bin("auto", travel, "{max_speed_mm_s: 450, max_depth_mm: 40}");
    y.replace(y.find("start_x: 0.08"), 13, "start_x: auto");
    return ParseBinYaml(y + "rupture: " + sections + "\n", Where());
  };
  auto s = with("auto", "{sections: 5, section_x: auto, section_span: auto}");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const double k = 1.0 + std::sqrt(3.0), v = 0.45, h = 0.05;
  const double start = 0.04 + 0.018, travel = 0.04 * k + v * 0.282;
  EXPECT_NEAR(s->start_x, start, 1e-12);
  EXPECT_NEAR(s->travel, travel, 1e-12);
  EXPECT_NEAR(s->length, start + travel + 0.110 / std::sqrt(2.0) + 0.04 * k + 0.018, 1e-12);
  const double x0 = start + 0.04 * k + v * h, x1 = start + travel - v * (h + 0.002);
  EXPECT_NEAR(x1 - x0, v * 0.18, 1e-12);
  EXPECT_NEAR(s->SectionX(), 0.5 * (x0 + x1), 1e-12);
  EXPECT_NEAR(s->SectionSpan(), v * 0.18, 1e-12);
  const auto xs = s->SectionPositions();
  ASSERT_EQ(xs.size(), 5u);
  EXPECT_NEAR(xs.front(), x0, 1e-12);
  EXPECT_NEAR(xs.back(), x1, 1e-12);
  const auto r = ComputeSizing(*s);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->start_x_m, start, 1e-12);
  EXPECT_NEAR(r->steady_from_m, x0, 1e-12);
  EXPECT_NEAR(r->steady_to_m, x1, 1e-12);
  // A given travel: the stretch ends where that travel's window must; only the centre auto.
  auto given = with("0.3", "{section_x: auto}");
  ASSERT_TRUE(given.ok()) << given.status().ToString();
  EXPECT_NEAR(given->SectionX(), 0.5 * (x0 + start + 0.3 - v * (h + 0.002)), 1e-12);
  EXPECT_NEAR(given->SectionSpan(), 0.15, 1e-12);  // The default, half the travel.
  // A travel too short for a steady window has no stretch to put the sections on.
  auto short_travel = with("0.12", "{section_span: auto}");
  ASSERT_FALSE(short_travel.ok());
  EXPECT_NE(short_travel.status().message().find("steady stretch"), std::string::npos)
      << short_travel.status().ToString();
  // Without a sizing section an `auto` is refused by name.
  std::string bare = Bin("0.5", "0.2", "");
  bare.replace(bare.find("start_x: 0.08"), 13, "start_x: auto");
  auto none = ParseBinYaml(bare, Where());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("tool.start_x"), std::string::npos);
}

TEST(BinSizingTest, FactorsWindowAndTheRampOverrideTheDefaults) {
  // A steeper soil: phi = 40 deg, beta = 25 deg; a given factor overrides phi.
  auto phi = ParseBinYaml(
      Bin("auto", "auto", "{max_speed_mm_s: 450, max_depth_mm: 40, friction_angle_deg: 40}"),
      Where());
  ASSERT_TRUE(phi.ok()) << phi.status().ToString();
  EXPECT_NEAR(ComputeSizing(*phi)->failure_zone_depths,
              1.0 + 1.0 / std::tan(25.0 * std::numbers::pi / 180.0), 1e-12);
  auto given = ParseBinYaml(Bin("auto", "auto",
                                "{max_speed_mm_s: 400, max_depth_mm: 50, failure_zone_depths: 2, "
                                "approach_depths: 0, steady_window_s: 0.3}"),
                            Where());
  ASSERT_TRUE(given.ok()) << given.status().ToString();
  const auto r = ComputeSizing(*given);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->failure_zone_m, 0.1, 1e-12);
  // No approach: the ramp's v ramp_time / 2 is the travel before the window's running average.
  EXPECT_NEAR(r->travel_m, 0.5 * 0.4 * 0.02 + 0.4 * (0.1 + 0.3 + 0.002), 1e-12);
  // The fastest speed is the envelope: a faster one needs a longer travel (the window is a time).
  auto faster = ParseBinYaml(Bin("auto", "auto",
                                 "{max_speed_mm_s: 500, max_depth_mm: 50, failure_zone_depths: 2, "
                                 "approach_depths: 0, steady_window_s: 0.3}"),
                             Where());
  ASSERT_TRUE(faster.ok());
  EXPECT_GT(faster->travel, given->travel);
  // A given length stays; the travel alone is sized and the rule's length is still reported.
  auto only_travel =
      ParseBinYaml(Bin("0.9", "auto", "{max_speed_mm_s: 450, max_depth_mm: 40}"), Where());
  ASSERT_TRUE(only_travel.ok()) << only_travel.status().ToString();
  EXPECT_DOUBLE_EQ(only_travel->length, 0.9);
  EXPECT_FALSE(only_travel->sizing.auto_length);
  EXPECT_NEAR(ComputeSizing(*only_travel)->length_m, 0.5212, 1e-4);
}

TEST(BinSizingTest, RefusalsAndTheFingerprint) {
  // `auto` needs the envelope.
  auto none = ParseBinYaml(Bin("auto", "0.2", ""), Where());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("sizing"), std::string::npos) << none.status().message();
  // The schema: only numbers or the word auto, and both envelope keys.
  EXPECT_FALSE(ParseBinYaml(Bin("long", "0.2", ""), Where()).ok());
  EXPECT_FALSE(ParseBinYaml(Bin("auto", "auto", "{max_speed_mm_s: 450}"), Where()).ok());
  // A window shorter than the routine's minimum could never hold a steady window.
  auto short_window = ParseBinYaml(
      Bin("auto", "auto", "{max_speed_mm_s: 450, max_depth_mm: 40, steady_window_s: 0.05}"),
      Where());
  ASSERT_FALSE(short_window.ok());
  EXPECT_NE(short_window.status().message().find("min_duration_s"), std::string::npos)
      << short_window.status().message();
  // A fixed bin with the envelope given: the rule checks it, the numbers stay, the envelope is in
  // the fingerprint (it decides the runs' warnings); without it the fingerprint is as before.
  auto fixed = ParseBinYaml(Bin("0.5", "0.2", "{max_speed_mm_s: 450, max_depth_mm: 40}"), Where());
  auto plain = ParseBinYaml(Bin("0.5", "0.2", ""), Where());
  ASSERT_TRUE(fixed.ok() && plain.ok());
  EXPECT_DOUBLE_EQ(fixed->length, 0.5);
  EXPECT_DOUBLE_EQ(fixed->travel, 0.2);
  EXPECT_NE(fixed->CanonicalText(), plain->CanonicalText());
  EXPECT_EQ(plain->CanonicalText().find("sizing="), std::string::npos);
  EXPECT_FALSE(ComputeSizing(*plain).ok());  // No envelope.
}

TEST(BinSizingTest, TheResolvedArticleBinIsTheRulesForTheArticlesEnvelope) {
  // sample_data/dem/soil_bin_article_resolved.yaml (not run in tests): the lab's steady windows
  // (100 Hz, h = 13 samples = 0.13 s, 0.5 s + 0.25 s), 450 mm/s and 250 mm, 12 mm particles.
  auto s = LoadBinFile(testing::SampleDataPath("dem/soil_bin_article_resolved.yaml"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const double k = 1.0 + std::sqrt(3.0);
  const double travel = 0.25 * k + 0.45 * (2 * 0.13 + 0.75 + 0.01);
  EXPECT_NEAR(s->travel, travel, 1e-12);
  EXPECT_NEAR(s->length, 0.30 + travel + 0.110 / std::sqrt(2.0) + 0.25 * k + 0.018, 1e-12);
  EXPECT_NEAR(s->travel, 1.142, 5e-4);
  EXPECT_NEAR(s->length, 2.221, 5e-4);
  EXPECT_TRUE(s->mirror_plane);
  EXPECT_TRUE(s->active_zone);
}

}  // namespace
}  // namespace soilbin::soil_bin
