#include "soilbin/profile/envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.h"

namespace soilbin::profile {
namespace {

// A DEM-like slice: 3 mm particles packed below a flat surface at z = 0 with a parabolic cavity
// (half width 75 mm, depth 114 mm: A = 4/3 h D = 11400 mm^2). The envelope of the particle
// centres plus the radius, analysed by AnalyzeRupture, recovers the area to about the particle
// size times the boundary length.
TEST(UpperEnvelopeTest, ParticleSliceGivesTheCavityArea) {
  const double r = 1.5, h = 75, depth = 114;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<ProfilePoint> centres;
  for (double x = -300; x <= 300; x += 2 * r) {
    const double top =
        std::abs(x) < h ? -depth * (1 - x * x / (h * h)) : 0.0;  // Boundary below the surface.
    for (double z = top - r; z > -400; z -= 2 * r) centres.push_back({x + jitter(rng), z});
  }
  EnvelopeOptions o;
  o.bin_mm = 3.0;
  o.z_offset_mm = r;
  auto profile = UpperEnvelope(centres, o);
  ASSERT_TRUE(profile.ok()) << profile.status().ToString();
  EXPECT_GT(profile->size(), 190u);
  auto res = AnalyzeRupture(*profile);
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  soilbin::testing::ExpectClose(res->area_mm2, 4.0 / 3.0 * h * depth, 0, 0.02, "area");
  EXPECT_NEAR(res->width_mm, 2 * h, 4.0);
  EXPECT_NEAR(res->depth_mm, depth, 2.0);
  EXPECT_NEAR(res->surface.ZAt(0), 0.0, 0.5);
}

TEST(UpperEnvelopeTest, BinsTakeTheHighestPointAndSkipSparseBins) {
  const std::vector<ProfilePoint> cloud = {{0.5, 1}, {0.7, 3}, {1.5, -2}, {3.2, 5}, {3.9, 4}};
  EnvelopeOptions o;
  o.bin_mm = 1.0;
  o.x_min_mm = 0;
  o.x_max_mm = 4;
  auto env = UpperEnvelope(cloud, o);
  ASSERT_TRUE(env.ok());
  ASSERT_EQ(env->size(), 3u);  // Bin [2, 3) is empty.
  EXPECT_DOUBLE_EQ((*env)[0].x_mm, 0.5);
  EXPECT_DOUBLE_EQ((*env)[0].z_mm, 3);
  EXPECT_DOUBLE_EQ((*env)[2].z_mm, 5);
  o.min_points_per_bin = 2;
  env = UpperEnvelope(cloud, o);
  ASSERT_TRUE(env.ok());
  EXPECT_EQ(env->size(), 2u);
}

TEST(UpperEnvelopeTest, BadInput) {
  EXPECT_EQ(UpperEnvelope({}).status().code(), StatusCode::kInvalidArgument);
  EnvelopeOptions o;
  o.bin_mm = 0;
  EXPECT_FALSE(UpperEnvelope({{0, 0}}, o).ok());
  EXPECT_EQ(UpperEnvelope({{0, 0}, {std::nan(""), 1}}).status().code(), StatusCode::kDataError);
}

}  // namespace
}  // namespace soilbin::profile
