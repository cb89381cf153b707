// The active zone (SimulationOptions::active_zone): particles at rest far from the moving mesh
// freeze, the mesh's approach and a moving particle's touch wake them, and the run stays
// bit-identical for 1 and 2 threads and across a checkpoint with frozen particles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

constexpr double kLx = 0.060, kLy = 0.024;

// A 300-sphere bed (3 mm, lattice from x = 16 mm, clear of the bar) in a 60 x 24 mm box and a
// small raked bar (6 x 6 mm, tip at x = 6 mm) that waits `wait` s while the bed settles, then
// moves along +x at 0.5 m/s. Optionally one sphere dropped from 80 mm over the far end.
std::unique_ptr<Simulation> Bin(int threads, bool zone, bool drop = false, double wait = 0.08,
                                Precision precision = Precision::kDouble) {
  SimulationOptions o;
  o.time_step = 2e-5;
  o.precision = precision;
  o.num_threads = threads;
  o.min_particles_per_thread = 1;
  o.scatter_chunk = 64;  // Several chunks: local and cross-chunk pairs, split between threads.
  o.sort_interval = 200;
  o.domain_min = Eigen::Vector3d(-0.01, -0.01, -0.01);
  o.domain_max = Eigen::Vector3d(0.1, 0.05, 0.2);
  o.active_zone.enabled = zone;
  o.active_zone.rest_speed = 0.01;
  o.active_zone.wake_distance = 0.008;
  o.active_zone.interval = 10;
  auto sim = std::make_unique<Simulation>(testing::OneMaterial(2177, 5.63e6, 0.32, 0.3, 0.5), o);
  testing::AddOpenBox(sim.get(), kLx, kLy);
  {
    testing::TestRng rng(11);
    const double a = 3.3e-3 * 1.13, x0 = 0.016;
    const int nx = static_cast<int>((kLx - x0 - a) / a) + 1;
    const int ny = static_cast<int>((kLy - a) / a) + 1;
    for (int k = 0; k < 300; ++k) {
      const int layer = k / (nx * ny), r = k % (nx * ny);
      ParticleSpec p;
      p.radius = 0.5 * (2.7e-3 + 0.6e-3 * rng.Uniform());
      p.position =
          Eigen::Vector3d(x0 + a * (r % nx) + 0.5 * a + 1e-5 * rng.Uniform(),
                          a * (r / nx) + 0.5 * a + 1e-5 * rng.Uniform(), a * layer + 0.5 * a);
      EXPECT_TRUE(sim->AddParticle(p).ok());
    }
  }
  if (drop) {
    ParticleSpec p;
    p.radius = 1.5e-3;
    p.position = Eigen::Vector3d(0.052, 0.012, 0.08);
    EXPECT_TRUE(sim->AddParticle(p).ok());
  }
  ShankParameters sp;
  sp.thickness = 0.006;
  sp.fore_aft_width = 0.006;
  sp.length = 0.03;
  sp.tip = Eigen::Vector3d(0.006, 0.012, 0.004);
  auto mesh = TriangleMesh::FromTriangles(GenerateShank(sp));
  EXPECT_TRUE(mesh.ok());
  Geometry g;
  g.name = "bar";
  g.kind = Geometry::Kind::kMesh;
  g.mesh = std::make_shared<const TriangleMesh>(std::move(*mesh));
  auto motion = MotionProfile::FromKnots(
      {0.0, wait, wait + 0.002},
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0)});
  EXPECT_TRUE(motion.ok());
  g.motion = *motion;
  EXPECT_TRUE(sim->AddGeometry(g).ok());
  EXPECT_TRUE(sim->Initialize().ok());
  return sim;
}

std::size_t Frozen(const Simulation& s) {
  return static_cast<std::size_t>(std::count(s.frozen().begin(), s.frozen().end(), 1));
}

TEST(DemActiveZoneTest, FarParticlesAtRestFreezeAndTheMovingMeshWakesThem) {
  auto sim = Bin(1, true);
  // Settling (the bar at rest): nothing frozen while the bed falls (released at rest, not in
  // equilibrium), most of it once at rest.
  SOILBIN_ASSERT_OK(sim->Step(100));
  EXPECT_EQ(Frozen(*sim), 0u);
  SOILBIN_ASSERT_OK(sim->Step(3900));
  const std::size_t at_rest = Frozen(*sim);
  EXPECT_GT(at_rest, 150u);
  EXPECT_EQ(sim->stats().frozen_particles, at_rest);
  // Frozen particles do not move: position kept exactly, velocity zero.
  const ParticleArrays& p = sim->particles();
  std::vector<std::pair<std::int64_t, double>> held;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (sim->frozen()[i] && p.x[i] > 0.045) held.push_back({p.id[i], p.z[i]});
  }
  ASSERT_GT(held.size(), 30u);
  // The bar moves 20 mm in 0.04 s; the particles it passes wake.
  SOILBIN_ASSERT_OK(sim->Step(2000));
  std::size_t near_frozen = 0, near = 0;
  const double bar_x = 0.006 + 0.5 * (sim->time() - 0.081);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Next to the bar's lower end (within its wake distance of 8 mm from the surface).
    if (std::abs(p.x[i] - bar_x) < 0.004 && std::abs(p.y[i] - 0.012) < 0.006 && p.z[i] < 0.01) {
      ++near;
      near_frozen += sim->frozen()[i];
    }
  }
  ASSERT_GT(near, 3u);
  EXPECT_EQ(near_frozen, 0u) << "bar at x = " << bar_x;
  // The far end stayed frozen and did not move by a bit.
  std::size_t same = 0;
  for (const auto& [id, z] : held) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.id[i] == id && sim->frozen()[i] && p.z[i] == z && p.vx[i] == 0) ++same;
    }
  }
  EXPECT_GT(same, held.size() / 2);
  EXPECT_GT(sim->stats().frozen_particle_steps, 0);
}

TEST(DemActiveZoneTest, AMovingParticleWakesTheFrozenBedItHits) {
  // The bar never moves; a sphere falls onto the frozen far end of the bed. The particles it hits
  // must wake and take the impact: the sphere sinks into the loose bed, not stopped on a frozen
  // surface.
  auto run = [](bool zone, std::size_t* frozen_under, double* top, double* z_before,
                std::size_t* fewest) {
    auto sim = Bin(1, zone, /*drop=*/true, /*wait=*/10.0);
    const ParticleArrays& p = sim->particles();
    auto find = [&] {
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == 300) return i;
      return p.size();
    };
    EXPECT_TRUE(sim->Step(4500).ok());  // 90 ms: the bed at rest (frozen), the sphere falling.
    *top = 0;
    *frozen_under = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.id[i] == 300) continue;
      if (std::abs(p.x[i] - 0.052) < 0.005 && std::abs(p.y[i] - 0.012) < 0.005) {
        *top = std::max(*top, p.z[i] + p.radius[i]);
        *frozen_under += sim->frozen()[i];
      }
    }
    *z_before = p.z[find()];
    // Impact and rest; the fewest frozen particles under the impact meanwhile.
    *fewest = *frozen_under;
    for (int k = 0; k < 50; ++k) {
      EXPECT_TRUE(sim->Step(100).ok());
      std::size_t f = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (std::abs(p.x[i] - 0.052) < 0.005 && std::abs(p.y[i] - 0.012) < 0.005) {
          f += sim->frozen()[i];
        }
      }
      *fewest = std::min(*fewest, f);
    }
    return Eigen::Vector3d(p.x[find()], p.y[find()], p.z[find()]);
  };
  std::size_t frozen_on = 0, fewest_on = 0;
  double top_on = 0, z_on = 0;
  const Eigen::Vector3d on = run(true, &frozen_on, &top_on, &z_on, &fewest_on);
  EXPECT_GT(frozen_on, 5u);
  EXPECT_GT(z_on, top_on + 0.005) << "already landed";
  EXPECT_LT(fewest_on, frozen_on / 2) << "the impact woke too few";
  // Sunk below the surface (a frozen surface would hold it on top, z > top - r; without the zone
  // it sinks 5-9 mm into this loose bed, where across depends on its bounces).
  EXPECT_LT(on.z(), top_on - 1.5e-3) << on.transpose() << ", surface " << top_on;
  EXPECT_GT(on.z(), 0.0);
}

// One run of the bit-identity test below.
void ZoneBitIdentity(Precision precision) {
  auto a = Bin(1, true, false, 0.08, precision), b = Bin(2, true, false, 0.08, precision);
  SOILBIN_ASSERT_OK(a->Step(4000));
  SOILBIN_ASSERT_OK(b->Step(4000));
  ASSERT_GT(Frozen(*a), 100u);
  soilbin::testing::ScratchDir dir;
  SOILBIN_ASSERT_OK(a->SaveCheckpoint(dir / "zone.ckpt", 0x77));
  SOILBIN_ASSERT_OK(a->Step(1500));
  SOILBIN_ASSERT_OK(b->Step(1500));
  EXPECT_GT(a->stats().resorts, 2);
  const auto sa = testing::State(*a), sb = testing::State(*b);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
  EXPECT_EQ(a->frozen(), b->frozen());
  EXPECT_EQ(a->Energy().Total(), b->Energy().Total());
  EXPECT_EQ(a->geometry_loads().back().force, b->geometry_loads().back().force);
  // Restarted from the checkpoint (taken with particles frozen), on two threads.
  auto c = Bin(2, true, false, 0.08, precision);
  SOILBIN_ASSERT_OK(c->LoadCheckpoint(dir / "zone.ckpt", 0x77));
  SOILBIN_ASSERT_OK(c->Step(1500));
  const auto sc = testing::State(*c);
  ASSERT_EQ(sa.size(), sc.size());
  EXPECT_EQ(std::memcmp(sa.data(), sc.data(), sa.size() * sizeof(double)), 0);
  EXPECT_EQ(a->frozen(), c->frozen());
  EXPECT_EQ(a->geometry_loads().back().force, c->geometry_loads().back().force);
}

TEST(DemActiveZoneTest, BitIdenticalOnOneAndTwoThreadsAndAcrossACheckpoint) {
  // Both precisions (docs/dem-engine.md "Precision"): the frozen particles keep their packed
  // records, in double positions or float offsets, until the next build.
  for (Precision precision : {Precision::kDouble, Precision::kMixed}) {
    SCOPED_TRACE(ToString(precision));
    ZoneBitIdentity(precision);
  }
}

TEST(DemActiveZoneTest, OffChangesNothingAndOptionsAreChecked) {
  // With the zone off nothing freezes (and the other dem tests pin the results).
  auto off = Bin(1, false);
  SOILBIN_ASSERT_OK(off->Step(1500));
  EXPECT_EQ(Frozen(*off), 0u);
  EXPECT_EQ(off->stats().frozen_particle_steps, 0);
  SimulationOptions o;
  std::string error;
  o.active_zone.enabled = true;
  EXPECT_TRUE(o.IsValid(&error));
  o.active_zone.rest_speed = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("active_zone"), std::string::npos);
  o.active_zone.rest_speed = 0.01;
  o.active_zone.interval = 0;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace soilbin::dem
