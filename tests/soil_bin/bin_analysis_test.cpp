// The rupture of a DEM run from its particles' start and end positions (bin_analysis.h), on
// hand-made particle motions: what the section sees and what the domain check says about it.
#include "soilbin/soil_bin/bin_analysis.h"

#include <gtest/gtest.h>

#include <string>

#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"
#include "tiny_bin.h"

namespace soilbin::soil_bin {
namespace {

// A flat bed of touching particles in rows across the bin, surface at z = 0.08 m, in the section
// slice; every particle stays where it was unless `moved` says otherwise.
ParticleMotion FlatBed(const BinSettings& s) {
  ParticleMotion p;
  const double d = s.particle_diameter, r = 0.5 * d, x = s.SectionX();
  for (double y = r; y <= s.width - r + 1e-9; y += d) {
    for (double z = r; z <= 0.08 - r + 1e-9; z += d) {
      for (auto* v : {&p.x0, &p.x}) v->push_back(x);
      for (auto* v : {&p.y0, &p.y}) v->push_back(y);
      for (auto* v : {&p.z0, &p.z}) v->push_back(z);
      p.radius.push_back(r);
    }
  }
  return p;
}

TEST(BinAnalysisTest, NoRuptureWithTheLoosenedSoilAtTheSideWallsSaysToWidenTheBin) {
  const BinSettings s = TinyBin();
  ParticleMotion p = FlatBed(s);
  // Undisturbed: no cavity, no rupture, and nothing reaches a wall.
  BinRupture flat = AnalyzeBinRupture(s, p);
  EXPECT_FALSE(flat.found);
  EXPECT_NE(flat.reason.find("no rupture"), std::string::npos) << flat.reason;
  EXPECT_EQ(flat.reason.find("side walls"), std::string::npos) << flat.reason;
  EXPECT_TRUE(flat.warnings.empty());
  // A surface particle next to the y = W side wall is thrown far out of the section (loosened):
  // the domain check warns, the section's profile dips at its edge (the rupture "runs off the
  // profile"), and the reason names the likely cause.
  std::size_t wall_top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y0[i] >= p.y0[wall_top] && p.z0[i] >= p.z0[wall_top]) wall_top = i;
  }
  p.x[wall_top] += 0.1;
  BinRupture at_wall = AnalyzeBinRupture(s, p);
  EXPECT_FALSE(at_wall.found);
  ASSERT_FALSE(at_wall.warnings.empty());
  EXPECT_NE(at_wall.warnings[0].find("side wall"), std::string::npos) << at_wall.warnings[0];
  EXPECT_NE(at_wall.reason.find("reaches the side walls"), std::string::npos) << at_wall.reason;
  EXPECT_NE(at_wall.reason.find("widen the bin"), std::string::npos) << at_wall.reason;
}

}  // namespace
}  // namespace soilbin::soil_bin
