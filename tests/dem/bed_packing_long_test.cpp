// A fully settled bed (900 spheres, 12,000 steps): the packing fraction of the core against the
// known random packings and the energy ledger on the way. Label `long`: seconds in the optimised
// build, beyond the sanitizer build's time limit.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::BoxBed;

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
  auto sim = BoxBed(900, 1, 0.3, mu);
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

}  // namespace
}  // namespace soilbin::dem
