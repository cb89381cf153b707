// New effects on soil-geometry contacts and at zero strength: a liquid bridge to a triangle mesh
// (face interior and a flat seam) holds until its rupture distance and costs its work once; an
// effect enabled at strength zero leaves a settling bed bit-identical to one without it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::kR;

std::vector<std::pair<std::string, double>> Bridge() {
  return {{"surface_tension", 0.072},
          {"moisture_content", 0.1},
          {"coordination_number", 6},
          {"solid_density", 2650}};
}

// Speed of a sphere that leaves a two-triangle mesh plate at v after its bridge broke, and the
// rupture height it reached while still held.
double LeaveMesh(const Eigen::Vector2d& xy, double v, double* held_until) {
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = 2e-6;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 1.0, 0.0, 0.0,
                                      {{"liquid_bridge", Bridge()}}),
                 o);
  ParticleSpec p;
  p.radius = kR;
  p.position = Eigen::Vector3d(xy.x(), xy.y(), kR - 1e-9);
  p.velocity = Eigen::Vector3d(0, 0, v);
  EXPECT_TRUE(sim.AddParticle(p).ok());
  const double h = 0.02;
  const Eigen::Vector3d a(-h, -h, 0), b(h, -h, 0), c(h, h, 0), d(-h, h, 0);
  Geometry g;
  g.kind = Geometry::Kind::kMesh;
  g.name = "plate";
  g.mesh = std::make_shared<TriangleMesh>(
      TriangleMesh::FromTriangles({{{a, b, c}}, {{a, c, d}}}).value());
  EXPECT_TRUE(sim.AddGeometry(g).ok());
  EXPECT_TRUE(sim.Initialize().ok());
  *held_until = 0;
  for (int k = 0; k < 20000; ++k) {
    EXPECT_TRUE(sim.Step(1).ok());
    const double s = sim.particles().z[0] - kR;
    if (sim.geometry_loads()[0].force.z() > 0) *held_until = s;
    EXPECT_EQ(sim.geometry_loads()[0].contacts, sim.particles().contacts[0]);
  }
  return sim.particles().vz[0];
}

TEST(DemEffectGeometryTest, LiquidBridgeToAMeshHoldsToRuptureOnFacesAndSeams) {
  const double w = 0.1, rho_s = 2650, k = 6, gamma = 0.072;
  const double volume = w * rho_s / 1000 * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3) / k;
  const double s_c = std::cbrt(volume), r = 2 * kR, f0 = 2 * std::numbers::pi * r * gamma;
  auto force = [&](double s) {
    const double sh = 0.5 * s * std::sqrt(r / volume);
    return f0 / (1 + 2.1 * sh + 10 * sh * sh);
  };
  double work = 0;  // Simpson.
  const int n = 2000;
  for (int q = 0; q <= n; ++q) work += (q == 0 || q == n ? 1 : q % 2 ? 4 : 2) * force(s_c * q / n);
  work *= s_c / (3 * n);
  const double v = 0.2, m = testing::SphereMass();
  const double v_out = std::sqrt(v * v - 2 * work / m);
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0.003, -0.002), Eigen::Vector2d(0.002, 0.002)}) {
    double held = 0;
    const double speed = LeaveMesh(xy, v, &held);
    ExpectClose(speed, v_out, 0, 2e-3, "speed after the bridge to the mesh broke");
    EXPECT_GT(held, 0.95 * s_c);
    EXPECT_LT(held, s_c);
  }
}

// A 60-sphere bed settling in a box: each new effect at strength zero gives the same bits as the
// bed without it (what a strength sweep from zero relies on).
TEST(DemEffectGeometryTest, StrengthZeroIsBitIdenticalToOff) {
  auto build = [](std::vector<EffectSetting> effects) {
    SimulationOptions o;
    o.time_step = 2e-5;
    o.num_threads = 1;
    auto sim = std::make_unique<Simulation>(
        testing::OneMaterial(2177, 5.63e6, 0.32, 0.3, 0.5, 0.0, std::move(effects)), o);
    testing::AddOpenBox(sim.get(), 0.03, 0.03);
    testing::FillLattice(sim.get(), 0.03, 0.03, 60, 2.7e-3, 3.3e-3, 5);
    EXPECT_TRUE(sim->Initialize().ok());
    EXPECT_TRUE(sim->Step(1500).ok());
    return testing::State(*sim);
  };
  const auto off = build({});
  for (const EffectSetting& e : std::vector<EffectSetting>{
           {"liquid_bridge", {{"surface_tension", 0.0}}},
           {"tool_adhesion", {{"adhesion_stress", 0.0}, {"geometry_only", 0}}},
           {"rate_damping", {{"coefficient", 0.0}}}}) {
    const auto on = build({e});
    ASSERT_EQ(on.size(), off.size());
    EXPECT_EQ(std::memcmp(on.data(), off.data(), on.size() * sizeof(double)), 0) << e.name;
  }
}

// A moist bed (bridges between particles and to the walls, adhesion to the walls) settles
// bit-identically on 1 and 2 threads, and its energy budget closes.
TEST(DemEffectGeometryTest, MoistBedIsDeterministicAcrossThreadsAndItsBudgetCloses) {
  auto run = [](int threads, int steps, double g, double* balance, double* scale) {
    SimulationOptions o;
    o.time_step = 2e-5;
    o.num_threads = threads;
    o.min_particles_per_thread = 1;
    o.scatter_chunk = 64;  // Several chunks: local and cross-chunk pairs, split between threads.
    o.gravity = Eigen::Vector3d(0, 0, -g);
    auto sim = std::make_unique<Simulation>(
        testing::OneMaterial(
            2177, 5.63e6, 0.32, 0.3, 0.5, 0.0,
            {{"liquid_bridge", Bridge()}, {"tool_adhesion", {{"adhesion_stress", 2e4}}}}),
        o);
    testing::AddOpenBox(sim.get(), 0.03, 0.03);
    testing::FillLattice(sim.get(), 0.03, 0.03, 60, 2.7e-3, 3.3e-3, 7);
    EXPECT_TRUE(sim->Initialize().ok());
    EXPECT_TRUE(sim->Step(steps).ok());
    const EnergyBudget e = sim->Energy();
    int contacts = 0;
    for (int c : sim->particles().contacts) contacts += c;
    EXPECT_GT(contacts, 10) << "the bed must be in contact (bridges formed)";
    *balance = e.Total() - sim->initial_energy() - e.work_geometry;
    double dissipated = e.dissipated_damping + e.dissipated_friction;
    for (double x : e.effect_dissipated) dissipated += x;
    *scale = dissipated;
    return testing::State(*sim);
  };
  double b1 = 0, s1 = 0, b2 = 0, s2 = 0;
  // Threads: a short run under strong gravity (2 threads on 60 particles is all barrier, so keep
  // it short); the budget: a longer one on 1 thread.
  const auto one = run(1, 400, 100.0, &b1, &s1), two = run(2, 400, 100.0, &b2, &s2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
  run(1, 3000, 9.81, &b1, &s1);
  std::printf("moist bed: balance error %.3g J of %.3g J dissipated (%.2g %%)\n", b1, s1,
              100 * std::fabs(b1) / s1);
  EXPECT_LT(std::fabs(b1), 0.02 * s1) << "energy budget closes to 2 % of what was dissipated";
}

}  // namespace
}  // namespace soilbin::dem
