// A settling bed: determinism across threads, checkpoints, inert effects (the packing fraction
// and energy balance of a fully settled bed are in bed_packing_long_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <utility>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::BoxBed;

constexpr double kRho = 2177, kG = 5.63e6, kNu = 0.32;
constexpr double kLx = testing::kBedLx, kLy = testing::kBedLy;

TEST(DemBedTest, BitIdenticalOnOneAndTwoThreadsWithResorting) {
  auto a = BoxBed(300, 1, 0.3, 0.5, 50);
  auto b = BoxBed(300, 2, 0.3, 0.5, 50);
  ASSERT_TRUE(a->Step(800).ok());
  ASSERT_TRUE(b->Step(800).ok());
  EXPECT_GT(a->stats().resorts, 1);
  const auto sa = testing::State(*a), sb = testing::State(*b);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
  EXPECT_EQ(a->Energy().dissipated_friction, b->Energy().dissipated_friction);
}

TEST(DemBedTest, CheckpointRestartIsBitIdentical) {
  soilbin::testing::ScratchDir dir;
  auto a = BoxBed(300, 1, 0.3, 0.5, 50);
  ASSERT_TRUE(a->Step(400).ok());
  SOILBIN_ASSERT_OK(a->SaveCheckpoint(dir / "bed.ckpt", 0x1234));
  ASSERT_TRUE(a->Step(600).ok());
  auto b = BoxBed(300, 1, 0.3, 0.5, 50);
  std::uint64_t stored = 0;
  SOILBIN_ASSERT_OK(b->LoadCheckpoint(dir / "bed.ckpt", 0x1234, &stored));
  EXPECT_EQ(stored, 0x1234u);
  EXPECT_EQ(b->step_count(), 400);
  ASSERT_TRUE(b->Step(600).ok());
  const auto sa = testing::State(*a), sb = testing::State(*b);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
  EXPECT_EQ(a->Energy().Total(), b->Energy().Total());
  // A checkpoint of another scenario is refused.
  auto c = BoxBed(300, 1);
  const Status s = c->LoadCheckpoint(dir / "bed.ckpt", 0x9999);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("scenario hash"), std::string::npos) << s.message();
}

TEST(DemBedTest, ScatterChunksChangeOnlyTheOrderOfEachSum) {
  // The pair loop adds j's side of a pair within one scatter chunk to j directly and sends a
  // pair across chunks through the reverse lists (neighbor_list.h). Whatever the chunks, every
  // particle gets the same terms, so one step from one settled state with every pair through the
  // reverse lists (chunks of 1), the tests' chunks (64), and every pair local (one chunk), on
  // one and two threads, gives each particle the same force and torque to rounding and the same
  // contact count exactly. A term lost or added twice is a whole contact force off.
  soilbin::testing::ScratchDir dir;
  auto settle = BoxBed(300, 1, 0.3, 0.5, 50);
  ASSERT_TRUE(settle->Step(3000).ok());
  SOILBIN_ASSERT_OK(settle->SaveCheckpoint(dir / "bed.ckpt", 0x7));
  const auto chunked = [](int chunk) {
    return [chunk](SimulationOptions* o) { o->scatter_chunk = chunk; };
  };
  auto ref = BoxBed(300, 1, 0.3, 0.5, 50, chunked(1));
  SOILBIN_ASSERT_OK(ref->LoadCheckpoint(dir / "bed.ckpt", 0x7));
  ASSERT_TRUE(ref->Step().ok());
  const ParticleArrays& pr = ref->particles();
  double scale = 0;
  int touching = 0;
  for (std::size_t i = 0; i < pr.size(); ++i) {
    scale += std::hypot(pr.fx[i], pr.fy[i], pr.fz[i]);
    touching += pr.contacts[i] > 0;
  }
  ASSERT_GT(touching, 150);
  scale /= static_cast<double>(pr.size());  // The mean force (a net force can be near zero).
  for (const auto& [chunk, threads] : {std::pair{64, 1}, {64, 2}, {1 << 20, 1}, {1, 2}}) {
    auto b = BoxBed(300, threads, 0.3, 0.5, 50, chunked(chunk));
    SOILBIN_ASSERT_OK(b->LoadCheckpoint(dir / "bed.ckpt", 0x7));
    ASSERT_TRUE(b->Step().ok());
    const ParticleArrays& pb = b->particles();
    double largest = 0;
    for (std::size_t i = 0; i < pr.size(); ++i) {
      ASSERT_EQ(pb.contacts[i], pr.contacts[i]) << "particle " << i << ", chunks of " << chunk;
      // Torques divided by the radius: a force too.
      const double r = pr.radius[i];
      largest = std::max({largest, std::fabs(pb.fx[i] - pr.fx[i]), std::fabs(pb.fy[i] - pr.fy[i]),
                          std::fabs(pb.fz[i] - pr.fz[i]), std::fabs(pb.tx[i] - pr.tx[i]) / r,
                          std::fabs(pb.ty[i] - pr.ty[i]) / r, std::fabs(pb.tz[i] - pr.tz[i]) / r});
    }
    EXPECT_LT(largest / scale, 1e-10) << "chunks of " << chunk << ", " << threads << " thread(s)";
  }
}

TEST(DemBedTest, EffectOnAnAbsentPairLeavesResultsBitIdentical) {
  // The same bed with EEPA and rolling resistance enabled only between soil and a material no
  // body uses: the soil-soil contacts must not change by a bit.
  auto build = [](bool with_effects) {
    MaterialTable t;
    Material m{"soil", kRho, kG, kNu}, s{"steel", 7800, 7e10, 0.3};
    const int a = t.AddMaterial(m).value(), b = t.AddMaterial(s).value();
    PairProperties pp{0.3, 0.5, 0.2, {}};
    EXPECT_TRUE(t.SetPair(a, a, pp).ok());
    EXPECT_TRUE(t.SetPair(b, b, pp).ok());
    if (with_effects)
      pp.effects = {{"eepa", {{"constant_pull_off_force", -0.005}}}, {"rolling_epsd", {}}};
    EXPECT_TRUE(t.SetPair(a, b, pp).ok());
    EXPECT_TRUE(t.Finalize(DampingCalibration::kEdem).ok());
    SimulationOptions o;
    o.time_step = 2e-5;
    o.num_threads = 1;
    auto sim = std::make_unique<Simulation>(std::move(t), o);
    testing::AddOpenBox(sim.get(), kLx, kLy);
    testing::FillLattice(sim.get(), kLx, kLy, 200, 2.7e-3, 3.3e-3, 3);
    EXPECT_TRUE(sim->Initialize().ok());
    EXPECT_TRUE(sim->Step(800).ok());
    return testing::State(*sim);
  };
  const auto a = build(false), b = build(true);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(DemBedTest, LedgerOffGivesTheSameBitsThroughTheVectorKernel) {
  // With the energy ledger off, plain Hertz-Mindlin pairs and pairs whose one effect is EPSD run
  // in the vectorised pair kernel (libs/dem/src/pair_kernel.h); with it on, every pair runs the
  // scalar contact law. The ledger only books work, so the trajectories must be the same bits:
  // a settling bed of two materials (soil-soil with EPSD, the rest plain), sliding and rolling
  // springs capped, contacts forming and releasing, on 1 and 2 threads.
  auto run = [](bool track_energy, int threads) {
    MaterialTable t;
    const int a = t.AddMaterial(Material{"soil", kRho, kG, kNu}).value();
    const int b = t.AddMaterial(Material{"grit", 2650, 2 * kG, 0.25}).value();
    PairProperties plain{0.3, 0.5, 0.2, {}};
    PairProperties epsd = plain;
    epsd.effects = {{"rolling_epsd", {}}};
    EXPECT_TRUE(t.SetPair(a, a, epsd).ok());
    EXPECT_TRUE(t.SetPair(a, b, plain).ok());
    EXPECT_TRUE(t.SetPair(b, b, plain).ok());
    EXPECT_TRUE(t.Finalize(DampingCalibration::kEdem).ok());
    SimulationOptions o;
    o.time_step = 2e-5;
    o.num_threads = threads;
    o.min_particles_per_thread = 1;
    o.scatter_chunk = 64;  // Several chunks: local and cross-chunk pairs, split between threads.
    o.track_energy = track_energy;
    auto sim = std::make_unique<Simulation>(std::move(t), o);
    testing::AddOpenBox(sim.get(), kLx, kLy);
    // Every third particle grit: soil-soil, soil-grit and grit-grit pairs share the kernel's
    // blocks.
    testing::FillLattice(sim.get(), kLx, kLy, 200, 2.7e-3, 3.3e-3, 11,
                         [&](int k) { return k % 3 == 0 ? b : a; });
    EXPECT_TRUE(sim->Initialize().ok());
    EXPECT_TRUE(sim->Step(1500).ok());  // 30 ms: the lower layers have landed.
    EXPECT_GT(sim->stats().touching_pairs, 50u);
    return testing::State(*sim);
  };
  const auto with_ledger = run(true, 1), off_1 = run(false, 1), off_2 = run(false, 2);
  ASSERT_EQ(with_ledger.size(), off_1.size());
  EXPECT_EQ(std::memcmp(with_ledger.data(), off_1.data(), off_1.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(off_1.data(), off_2.data(), off_1.size() * sizeof(double)), 0);
}

}  // namespace
}  // namespace soilbin::dem
