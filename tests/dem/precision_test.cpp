// Precision::kMixed (the pair loop's distance test in float, from separations formed at the last
// neighbour build): Hertz theory far from the origin, agreement with kDouble on a settling bed,
// and bit-identity across threads and checkpoints, as kDouble has.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::BoxBed;

constexpr double kRho = 2177, kG = 5.63e6, kNu = 0.32, kR = 1.5e-3;

// The head-on impact of two 3 mm spheres at 0.5 m/s, elastic, centred at x = x0.
testing::Impact HeadOnAt(double x0, Precision precision) {
  return testing::MeasureHeadOn(testing::OneMaterial(kRho, kG, kNu, 1.0, 0.0), kR, 0.5, 0.005, x0,
                                precision);
}

// BoxBed's options with this precision (and energy tracking).
std::function<void(SimulationOptions*)> With(Precision precision, bool track_energy = true) {
  return [=](SimulationOptions* o) {
    o->precision = precision;
    o->track_energy = track_energy;
  };
}

TEST(DemPrecisionTest, NamesRoundTripAndAnUnknownOneIsRefused) {
  for (Precision p : {Precision::kDouble, Precision::kMixed}) {
    EXPECT_EQ(PrecisionFromString(ToString(p)).value(), p);
  }
  const Result<Precision> bad = PrecisionFromString("single");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("expected double or mixed"), std::string::npos);
  SimulationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.precision = static_cast<Precision>(7);
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("precision"), std::string::npos) << error;
}

TEST(DemPrecisionTest, AnImpactNineHundredMillimetresFromTheOriginIsHertzAsInDouble) {
  // At x = 0.9 m a float coordinate is good to 3e-8 m, 0.06 % of this impact's 48 um peak
  // overlap: a distance test on absolute float positions would miss the 1e-4 below. The mixed
  // test's separations are formed from the 3 mm apart reference positions, good to 2e-10 m.
  const testing::Impact d = HeadOnAt(0.9, Precision::kDouble);
  const testing::Impact m = HeadOnAt(0.9, Precision::kMixed);
  const testing::Impact m0 = HeadOnAt(0.0, Precision::kMixed);
  const double E = 2 * kG * (1 + kNu), e_star = E / (2 * (1 - kNu * kNu)), r_star = kR / 2;
  const double m_star = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR / 2;
  const double v = 0.5;
  // Johnson (1985) 11.2: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
  const double dmax = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  ExpectClose(m.max_overlap, dmax, 0, 2e-3, "mixed max overlap against Hertz");
  ExpectClose(m.max_overlap, d.max_overlap, 0, 1e-4, "mixed against double at 0.9 m");
  ExpectClose(m.max_force, d.max_force, 0, 1e-4, "mixed force against double at 0.9 m");
  ExpectClose(m.max_overlap, m0.max_overlap, 0, 1e-4, "mixed at 0.9 m against at the origin");
  ExpectClose(m.restitution, 1.0, 1e-4, 0, "elastic restitution, mixed");
}

TEST(DemPrecisionTest, ASettlingBedAgreesWithDoubleAndIsNotItsBits) {
  auto d = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kDouble));
  auto m = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kMixed));
  ASSERT_TRUE(d->Step(3000).ok());
  ASSERT_TRUE(m->Step(3000).ok());
  ASSERT_GT(d->stats().touching_pairs, 100u);
  // The floor's load and the heights after 60 ms of falling and first impacts: the
  // same to a few parts in 10^4 (a pair within a float's rounding of touching may differ).
  const double fd = d->geometry_loads()[0].force.z(), fm = m->geometry_loads()[0].force.z();
  ExpectClose(fm, fd, 0, 1e-3, "floor load, mixed against double");
  const auto sd = testing::State(*d), sm = testing::State(*m);
  ASSERT_EQ(sd.size(), sm.size());
  // Trajectories of a granular bed diverge (a rounding's difference grows with each collision),
  // so the bed is compared by its mean height and the largest height difference, against the
  // 3 mm particles.
  double dz_max = 0, zd = 0, zm = 0;
  for (std::size_t k = 3; k < sd.size(); k += 10) {
    dz_max = std::max(dz_max, std::fabs(sd[k] - sm[k]));
    zd += sd[k];
    zm += sm[k];
  }
  EXPECT_LT(std::fabs(zd - zm) / 300, 1e-7) << "mean height difference (m)";
  EXPECT_LT(dz_max, 1e-5) << "largest height difference (m)";
  // Not the same bits: the option does change the arithmetic (so this test can tell it is on).
  EXPECT_NE(std::memcmp(sd.data(), sm.data(), sd.size() * sizeof(double)), 0);
  EXPECT_LT(m->stats().neighbor_pairs, 100000u);
}

TEST(DemPrecisionTest, OneStepFromTheSameStateDiffersByRoundingAndWithoutBias) {
  // The trajectories of the two modes diverge (the test above), so what the option does to a
  // force is measured on one step from one state: a bed settled for 60 ms in double, loaded into
  // a double and a mixed run. Each particle's force then differs by the float rounding of its
  // contacts' separations (about 1e-10 m against micrometre overlaps), of either sign.
  soilbin::testing::ScratchDir dir;
  auto settle = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kDouble, false));
  ASSERT_TRUE(settle->Step(3000).ok());
  SOILBIN_ASSERT_OK(settle->SaveCheckpoint(dir / "bed.ckpt", 0x5));
  auto d = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kDouble, false));
  auto m = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kMixed, false));
  SOILBIN_ASSERT_OK(d->LoadCheckpoint(dir / "bed.ckpt", 0x5));
  SOILBIN_ASSERT_OK(m->LoadCheckpoint(dir / "bed.ckpt", 0x5));
  ASSERT_TRUE(d->Step().ok());
  ASSERT_TRUE(m->Step().ok());
  ASSERT_EQ(d->stats().touching_pairs, m->stats().touching_pairs);
  const ParticleArrays &pd = d->particles(), &pm = m->particles();
  double signed_sum = 0, abs_sum = 0, largest = 0, scale = 0;
  int n = 0;
  for (std::size_t i = 0; i < pd.size(); ++i) {
    const double fd = std::hypot(pd.fx[i], pd.fy[i], pd.fz[i]);
    const double fm = std::hypot(pm.fx[i], pm.fy[i], pm.fz[i]);
    if (pd.contacts[i] == 0) continue;
    signed_sum += fm - fd;
    abs_sum += std::fabs(fm - fd);
    largest = std::max(largest, std::fabs(fm - fd));
    scale += fd;
    ++n;
  }
  ASSERT_GT(n, 100);
  largest /= scale / n;  // Against the mean force (a net force can be near zero).
  EXPECT_LT(largest, 3e-3) << "largest change of a particle's force against the mean force";
  EXPECT_LT(abs_sum / scale, 3e-4) << "mean absolute relative change";
  // No bias: the signed changes cancel to well below their absolute sum (measured: mean
  // |dF| / F 9.3e-5, signed 7.3e-6, the largest 5.7e-4 of the mean force, 186 particles).
  EXPECT_LT(std::fabs(signed_sum), 0.3 * abs_sum) << "signed " << signed_sum << " abs " << abs_sum;
}

TEST(DemPrecisionTest, MixedIsBitIdenticalOnOneAndTwoThreadsAndAcrossACheckpoint) {
  // With the ledger on (the scalar contact law) and off (the vector kernel).
  for (bool energy : {true, false}) {
    SCOPED_TRACE(energy ? "ledger on" : "ledger off");
    soilbin::testing::ScratchDir dir;
    auto a = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kMixed, energy));
    auto b = BoxBed(300, 2, 0.3, 0.5, 50, With(Precision::kMixed, energy));
    ASSERT_TRUE(a->Step(1500).ok());
    ASSERT_TRUE(b->Step(1500).ok());
    SOILBIN_ASSERT_OK(b->SaveCheckpoint(dir / "bed.ckpt", 0x77));
    ASSERT_TRUE(a->Step(1500).ok());
    ASSERT_TRUE(b->Step(1500).ok());
    EXPECT_GT(a->stats().resorts, 1);
    EXPECT_GT(a->stats().touching_pairs, 100u);
    auto c = BoxBed(300, 1, 0.3, 0.5, 50, With(Precision::kMixed, energy));
    SOILBIN_ASSERT_OK(c->LoadCheckpoint(dir / "bed.ckpt", 0x77));
    ASSERT_TRUE(c->Step(1500).ok());
    const auto sa = testing::State(*a), sb = testing::State(*b), sc = testing::State(*c);
    ASSERT_EQ(sa.size(), sb.size());
    ASSERT_EQ(sa.size(), sc.size());
    EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0) << "threads";
    EXPECT_EQ(std::memcmp(sa.data(), sc.data(), sa.size() * sizeof(double)), 0) << "restart";
    EXPECT_EQ(a->Energy().Total(), c->Energy().Total());
  }
}

}  // namespace
}  // namespace soilbin::dem
