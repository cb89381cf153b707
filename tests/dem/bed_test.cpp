// A settled bed: packing fraction, energy balance, determinism across threads, checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::OneMaterial;

constexpr double kRho = 2177, kG = 5.63e6, kNu = 0.32;
constexpr double kLx = 0.024, kLy = 0.024;

std::unique_ptr<Simulation> Bed(int n, int threads, double e = 0.3, double mu = 0.5,
                                int sort_interval = 1000) {
  SimulationOptions o;
  o.time_step = 2e-5;
  o.num_threads = threads;
  o.min_particles_per_thread = 1;
  o.sort_interval = sort_interval;
  auto sim = std::make_unique<Simulation>(OneMaterial(kRho, kG, kNu, e, mu), o);
  testing::AddOpenBox(sim.get(), kLx, kLy);
  testing::FillLattice(sim.get(), kLx, kLy, n, 2.7e-3, 3.3e-3, 7);
  EXPECT_TRUE(sim->Initialize().ok());
  return sim;
}

// Solid fraction of the box [lo, hi] by sampling points on a fine grid.
double SolidFraction(const Simulation& sim, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const auto& p = sim.particles();
  const int n = 40;
  int inside = 0, total = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d x =
            lo + (hi - lo).cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) / n);
        ++total;
        for (std::size_t q = 0; q < p.size(); ++q) {
          const double dx = x.x() - p.x[q], dy = x.y() - p.y[q], dz = x.z() - p.z[q];
          if (dx * dx + dy * dy + dz * dz < p.radius[q] * p.radius[q]) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) / total;
}

// Settles 900 spheres (d uniform in [2.7, 3.3] mm) into a 24 x 24 mm box and measures the solid
// fraction of the core; checks the energy ledger on the way. Every force's work is booked with
// the trapezoidal rule on the half-step velocity (the work velocity Verlet gives the particles),
// the tangential spring is incremental and its stiffness change booked as friction loss, so the
// ledger closes to the integration error of the Hertz force: below 1 % of the released energy.
void SettleAndMeasure(double mu, double phi_lo, double phi_hi, double ledger_tol) {
  auto sim = Bed(900, 1, 0.3, mu);
  const EnergyBudget e0 = sim->Energy();
  ASSERT_TRUE(sim->Step(12000).ok());
  const EnergyBudget e = sim->Energy();
  const double ke = e.kinetic_translational + e.kinetic_rotational;
  const double released = e0.potential_gravity - e.potential_gravity;
  EXPECT_LT(ke, 1e-3 * released) << "bed not settled";
  ExpectClose(e.Total() - e.work_geometry, e0.Total(), ledger_tol * released, 0, "energy balance");
  EXPECT_GT(e.dissipated_damping, 0.1 * released);
  if (mu > 0) {
    EXPECT_GT(e.dissipated_friction, 0.01 * released);
  }
  double top = 0;
  for (std::size_t i = 0; i < sim->particles().size(); ++i) {
    top = std::max(top, sim->particles().z[i]);
  }
  // Core of the bed: two diameters from every wall and from the surface.
  const double phi = SolidFraction(*sim, {0.006, 0.006, 0.006}, {0.018, 0.018, top - 0.008});
  EXPECT_GT(phi, phi_lo);
  EXPECT_LT(phi, phi_hi);
  std::printf("mu %.2f: packing fraction %.4f, energy ledger error %.3g of released %.4g J\n", mu,
              phi, (e.Total() - e.work_geometry - e0.Total()) / released, released);
}

TEST(DemBedTest, FrictionalBedSettlesToPouredPacking) {
  // Poured frictional (mu = 0.5) spheres: between random loose and poured packing.
  SettleAndMeasure(0.5, 0.56, 0.63, 0.01);
}

TEST(DemBedTest, FrictionlessBedSettlesToRandomClosePacking) {
  // Frictionless spheres settle to random close packing, about 0.64 (Scott & Kilgour 1969).
  SettleAndMeasure(0.0, 0.625, 0.66, 0.015);
}

TEST(DemBedTest, BitIdenticalOnOneAndTwoThreadsWithResorting) {
  auto a = Bed(300, 1, 0.3, 0.5, 50);
  auto b = Bed(300, 2, 0.3, 0.5, 50);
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
  auto a = Bed(300, 1, 0.3, 0.5, 50);
  ASSERT_TRUE(a->Step(400).ok());
  SOILBIN_ASSERT_OK(a->SaveCheckpoint(dir / "bed.ckpt", 0x1234));
  ASSERT_TRUE(a->Step(600).ok());
  auto b = Bed(300, 1, 0.3, 0.5, 50);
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
  auto c = Bed(300, 1);
  const Status s = c->LoadCheckpoint(dir / "bed.ckpt", 0x9999);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("scenario hash"), std::string::npos) << s.message();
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

}  // namespace
}  // namespace soilbin::dem
