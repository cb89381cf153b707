// hysteretic_spring: the loading-unloading-reloading curve against Walton & Braun / Luding, the
// restitution of an undamped two-sphere impact against sqrt(k1/k2), and the energy: what a
// cycle dissipates is the loop area.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::EffectProbe;
using testing::kR;

TEST(DemHystereticSpringTest, LoadingUnloadingReloadingFollowsTheModel) {
  const double k1 = 2e4, lp = 0.6, k2 = k1 / (1 - lp);
  EffectProbe probe("hysteretic_spring", {{"loading_stiffness", k1}, {"plasticity_ratio", lp}}, kR,
                    kR);
  // Independent statement: virgin loading k1 d; from d_max unloading/reloading along
  // k2 (d - d0), d0 = (1 - k1/k2) d_max; no tension; back on k1 d beyond d_max.
  double dmax = 0;
  auto model = [&](double d) {
    dmax = std::max(dmax, d);
    const double d0 = (1 - k1 / k2) * dmax;
    if (d >= dmax) return k1 * d;
    return std::max(0.0, k2 * (d - d0));
  };
  const double path[] = {1e-5, 3e-5, 2e-5, 1.2e-5, 0.5e-5, 2.5e-5, 3e-5, 4e-5, 1e-5, 2e-6};
  for (double d : path) {
    const double expected = model(d);
    const ContactTerms t = probe.At(d);
    ExpectClose(t.fn_elastic, expected, 1e-15, 1e-12, "normal force");
    // The stored energy is what unloading from here gives back.
    const double d0 = (1 - k1 / k2) * dmax;
    ExpectClose(t.stored_normal, d > d0 ? 0.5 * k2 * (d - d0) * (d - d0) : 0.0, 1e-18, 1e-12,
                "stored");
  }
  EXPECT_EQ(probe.At(1e-6).fn_elastic, 0.0) << "below the plastic overlap: no force";
}

TEST(DemHystereticSpringTest, CycleDissipatesTheLoopArea) {
  const double k1 = 5e4, lp = 0.4, dmax = 3e-5;
  EffectProbe probe("hysteretic_spring", {{"loading_stiffness", k1}, {"plasticity_ratio", lp}}, kR,
                    kR);
  // Load to dmax and unload to 0 in small steps; integrate F d(delta) with the trapezoid rule.
  const int n = 20000;
  double work = 0, f_prev = 0, d_prev = 0;
  for (int k = 1; k <= 2 * n; ++k) {
    const double d = k <= n ? dmax * k / n : dmax * (2 * n - k) / n + 1e-18;
    const double f = probe.At(d).fn_elastic;
    work += 0.5 * (f + f_prev) * (d - d_prev);
    f_prev = f;
    d_prev = d;
  }
  ExpectClose(work, 0.5 * k1 * dmax * dmax * lp, 0, 1e-3, "loop area k1 dmax^2 lambda_p / 2");
}

// Head-on impacts with the base damping off (restitution 1) and no friction: the rebound speed
// is sqrt(k1/k2) = sqrt(1 - lambda_p) of the impact speed at any speed, and the ledger books the
// lost kinetic energy to the effect.
TEST(DemHystereticSpringTest, ImpactRestitutionIsTheSquareRootOfTheStiffnessRatio) {
  for (double lp : {0.19, 0.75}) {
    for (double v : {0.2, 1.0}) {
      const testing::ImpactResult r = testing::HeadOnImpact(
          {{"hysteretic_spring", {{"loading_stiffness", 1e4}, {"plasticity_ratio", lp}}}}, v, 1e-6,
          1e-6);
      std::printf(
          "hysteretic_spring lambda_p %.2f v %.1f: e = %.5f vs sqrt(1 - lambda_p) = %.5f; "
          "dissipated %.5g J, kinetic lost %.5g J, loop area %.5g J, balance error %.2g J\n",
          lp, v, r.restitution, std::sqrt(1 - lp), r.effect_dissipated, r.kinetic_lost,
          lp * 0.25 * testing::SphereMass() * v * v, r.balance_error);
      ExpectClose(r.restitution, std::sqrt(1 - lp), 0, 2e-3, "restitution vs sqrt(k1/k2)");
      ExpectClose(r.effect_dissipated, r.kinetic_lost, 0, 2e-3, "dissipated = kinetic lost");
      // Loop area with delta_max from 1/2 m* v^2 = 1/2 k1 delta_max^2.
      const double m_eff = 0.5 * testing::SphereMass();
      ExpectClose(r.effect_dissipated, lp * 0.5 * m_eff * v * v, 0, 2e-3, "loop area");
      EXPECT_LT(r.balance_error, 1e-3 * r.kinetic_lost);
    }
  }
}

}  // namespace
}  // namespace soilbin::dem
