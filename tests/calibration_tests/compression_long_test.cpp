#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "soil_models.h"
#include "soilbin/calibration_tests/compression.h"
#include "test_util.h"

namespace soilbin::calibration_tests {
namespace {

using testing::MeanOver;
using testing::SoilKnobs;
using testing::SoilModel;

// The test size: 5 mm spheres in a 44 mm column 30 mm high (about 400 particles), the plunger
// driven 8 mm at 40x the lab speed (inertial number ~0.02: fast but still dense flow).
CompressionOptions CompressionTestOptions() {
  CompressionOptions o = CompressionOptions::Reduced();
  o.bed.container_diameter = 0.044;
  o.bed.bed_height = 0.03;
  o.speed_up = 40;
  o.travel = 0.008;
  return o;
}

TEST(LabCompressionTest, ForceRisesWithDisplacementAndEnergyIsTheIntegralOfTheWrittenCurve) {
  SoilKnobs k;
  k.shear_modulus = 2e6;
  CompressionOptions o = CompressionTestOptions();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "compression_curve_test";
  std::filesystem::remove_all(dir);
  o.output_directory = dir;
  o.write_figure = false;
  auto r = RunConfinedCompression(SoilModel(k), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const CompressionSummary& s = *r;
  ASSERT_GT(s.force.size(), 30u);
  // Before the plunger reaches the particles there is no force.
  EXPECT_LT(std::abs(MeanOver(s.displacement, s.force, -1.0, -0.004)), 1e-6);
  // Confined compression hardens: the mean force over each quarter of the travel increases.
  double last = 0;
  for (int q = 0; q < 4; ++q) {
    const double f = MeanOver(s.displacement, s.force, q * o.travel / 4, (q + 1) * o.travel / 4);
    EXPECT_GT(f, last) << "quarter " << q;
    last = f;
  }
  // The energy is the integral of F dx over [0, travel]: integrate the written CSV here
  // (midpoint rule on the samples inside, which differs from the trapezoid only at O(h^2)).
  std::ifstream in(dir / "compression_curve.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,displacement_mm,force_N,stress_kPa");
  std::vector<double> x, f;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string a, b, c;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    std::getline(ss, c, ',');
    x.push_back(std::stod(b) / 1000.0);
    f.push_back(std::stod(c));
  }
  double energy = 0;
  const double h = x[1] - x[0];
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] > h / 2 && x[i] < o.travel - h / 2) energy += f[i] * h;
  }
  energy += 0.5 * h *
            (MeanOver(x, f, -h / 2, h / 2) + MeanOver(x, f, o.travel - h / 2, o.travel + h / 2));
  EXPECT_NEAR(s.compaction_energy_j, energy, 0.03 * energy);
  // The mean-stress bound: W <= F_max x travel.
  EXPECT_LE(s.compaction_energy_j, s.max_force_n * o.travel);
  EXPECT_NEAR(s.max_stress_kpa, s.max_force_n / (M_PI * 0.0105 * 0.0105) / 1000.0, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir / "compression_result.json"));
  EXPECT_GT(s.inertial_number, 0);
  EXPECT_LT(s.inertial_number, 0.1);
  std::printf("%s\n", s.ToString().c_str());
}

TEST(LabCompressionTest, StifferShearModulusGivesHigherMaximumStress) {
  SoilKnobs soft, stiff;
  soft.shear_modulus = 1e6;
  stiff.shear_modulus = 8e6;
  auto a = RunConfinedCompression(SoilModel(soft), CompressionTestOptions());
  auto b = RunConfinedCompression(SoilModel(stiff), CompressionTestOptions());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_GT(b->max_stress_kpa, 1.2 * a->max_stress_kpa);
  EXPECT_GT(b->compaction_energy_j, a->compaction_energy_j);
}

TEST(LabCompressionTest, SameInputsGiveIdenticalNumbersAndACachedBedReproducesThem) {
  CompressionOptions o = CompressionTestOptions();
  const auto cache = std::filesystem::path(::testing::TempDir()) / "compression_bed_cache";
  std::filesystem::remove_all(cache);
  o.bed.cache_directory = cache;
  auto first = RunConfinedCompression(SoilModel(), o);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_FALSE(first->bed_from_cache);
  auto second = RunConfinedCompression(SoilModel(), o);
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_TRUE(second->bed_from_cache);
  EXPECT_EQ(first->particles, second->particles);
  EXPECT_EQ(first->compaction_energy_j, second->compaction_energy_j);
  EXPECT_EQ(first->max_stress_kpa, second->max_stress_kpa);
  EXPECT_EQ(first->force, second->force);
  // Another soil model is another bed.
  SoilKnobs k;
  k.friction = 0.4;
  auto other = RunConfinedCompression(SoilModel(k), o);
  ASSERT_TRUE(other.ok()) << other.status().ToString();
  EXPECT_FALSE(other->bed_from_cache);
}

TEST(LabCompressionTest, InvalidOptionsAreRefusedWithTheReason) {
  CompressionOptions o = CompressionTestOptions();
  o.plunger_diameter = 0.1;
  auto r = RunConfinedCompression(SoilModel(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("plunger_diameter"), std::string::npos);
  o = CompressionTestOptions();
  o.roles.soil = "clay";
  r = RunConfinedCompression(SoilModel(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("clay"), std::string::npos) << r.status().ToString();
}

}  // namespace
}  // namespace soilbin::calibration_tests
