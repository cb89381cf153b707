// tool_adhesion: the effect is inert on particle-particle pairs when geometry_only = 1; the energy
// of a press-and-pull cycle is the loop of its force (the lift-off of a resting particle is in
// effect_tool_adhesion_long_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::EffectProbe;
using testing::kR;

TEST(DemToolAdhesionTest, ForceFollowsTheLargestContactArea) {
  const double sigma = 1e5;
  EffectProbe wall("tool_adhesion", {{"adhesion_stress", sigma}}, kR, 0.0);
  const double c = sigma * std::numbers::pi * kR;  // sigma pi R* (R* = r on a wall).
  ExpectClose(wall.At(2e-6).fn_extra, -c * 2e-6, 0, 1e-12, "loading: -sigma pi R* delta");
  ExpectClose(wall.At(4e-6).fn_extra, -c * 4e-6, 0, 1e-12, "loading");
  ExpectClose(wall.At(1e-6).fn_extra, -c * 4e-6, 0, 1e-12, "unloading keeps the largest patch");
  EXPECT_EQ(wall.At(-1e-7).fn_extra, 0.0) << "no force once separated";
  ExpectClose(wall.At(1e-6).fn_extra, -c * 1e-6, 0, 1e-12, "a new contact starts afresh");
  // geometry_only (default 1): nothing on a particle-particle contact; 0: it acts there too.
  EffectProbe pair("tool_adhesion", {{"adhesion_stress", sigma}}, kR, kR);
  EXPECT_EQ(pair.At(3e-6).fn_extra, 0.0);
  EffectProbe pair_on("tool_adhesion", {{"adhesion_stress", sigma}, {"geometry_only", 0}}, kR, kR);
  ExpectClose(pair_on.At(3e-6).fn_extra, -sigma * std::numbers::pi * 0.5 * kR * 3e-6, 0, 1e-12,
              "particle pair with geometry_only = 0");
}

TEST(DemToolAdhesionTest, PressAndPullCycleDissipatesTheLoopArea) {
  const double sigma = 2e5;
  EffectProbe wall("tool_adhesion", {{"adhesion_stress", sigma}}, kR, 0.0);
  // Press to delta_max and pull off along a path; integrate the work the particle does on the
  // effect, -F d(delta) (trapezoid), and compare with the ledger's stored energy.
  const double dmax = 5e-6, c = sigma * std::numbers::pi * kR;
  const int n = 4000;
  double work = 0, f_prev = 0, d_prev = 0;
  EffectEnergy en;
  for (int k = 1; k <= 2 * n; ++k) {
    const double d = k <= n ? dmax * k / n : dmax * (2 * n - k) / n + 1e-15;
    const double f = wall.At(d, 0.0, &en).fn_extra;
    work += -0.5 * (f + f_prev) * (d - d_prev) * -1.0;
    f_prev = f;
    d_prev = d;
    if (k == n) ExpectClose(en.stored, -0.5 * c * dmax * dmax, 0, 1e-9, "stored at delta_max");
  }
  // Work done by the particles on the effect over the cycle = loop area c dmax^2 / 2, and what
  // the effect still holds just before separation is that same amount (it is then dissipated).
  ExpectClose(work, 0.5 * c * dmax * dmax, 0, 1e-3, "loop area");
  ExpectClose(en.stored, 0.5 * c * dmax * dmax, 0, 1e-6, "stored before separation");
}

}  // namespace
}  // namespace soilbin::dem
