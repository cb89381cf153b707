// Shared set-ups of the effect tests: a head-on two-sphere impact without gravity.
#ifndef SOILBIN_TESTS_DEM_EFFECT_TEST_UTIL_H_
#define SOILBIN_TESTS_DEM_EFFECT_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"
#include "soilbin/dem/effect.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::testing {

// Soil-like spheres: r = 5 mm, rho = 2000 kg/m3, G = 10 MPa, nu = 0.3.
inline constexpr double kR = 5e-3, kRho = 2000, kG = 1e7, kNu = 0.3;
inline double SphereMass(double r = kR) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
// E* of two spheres (or a sphere and a wall) of that material.
inline double EStar() { return 2 * kG * (1 + kNu) / (2 * (1 - kNu * kNu)); }

struct ImpactResult {
  double restitution = 0;        // Separation speed / approach speed.
  double kinetic_lost = 0;       // J.
  double effect_dissipated = 0;  // J, the ledger's share of the (only) effect.
  double effect_stored = 0;      // J, at the end.
  double balance_error = 0;      // |Total - initial| (J).
};

// Two equal spheres approaching head-on at relative speed v (no gravity, restitution 1 unless
// `e` says otherwise, no friction), run until they are `end_gap` apart again.
inline ImpactResult HeadOnImpact(const std::vector<EffectSetting>& effects, double v, double dt,
                                 double end_gap, double e = 1.0) {
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = dt;
  o.num_threads = 1;
  Simulation sim(OneMaterial(kRho, kG, kNu, e, 0.0, 0.0, effects), o);
  AddHeadOnPair(&sim, kR, v, 1e-7);
  EXPECT_TRUE(sim.Initialize().ok());
  const ParticleArrays& p = sim.particles();
  auto separation = [&] { return std::fabs(p.x[1] - p.x[0]) - 2 * kR; };
  bool touched = false;
  for (int k = 0; k < 2000000; ++k) {
    EXPECT_TRUE(sim.Step(1).ok());
    if (separation() < 0) touched = true;
    if (touched && separation() > end_gap) break;
  }
  EXPECT_TRUE(touched);
  ImpactResult r;
  const double va = p.x[0] < p.x[1] ? p.vx[0] : p.vx[1], vb = p.x[0] < p.x[1] ? p.vx[1] : p.vx[0];
  r.restitution = (vb - va) / v;
  const double m = SphereMass();
  r.kinetic_lost = 0.25 * m * v * v - 0.5 * m * (va * va + vb * vb);
  const EnergyBudget en = sim.Energy();
  if (!en.effect_dissipated.empty()) {
    r.effect_dissipated = en.effect_dissipated[0];
    r.effect_stored = en.effect_stored[0];
  }
  r.balance_error = std::fabs(en.Total() - sim.initial_energy());
  return r;
}

// Calls one effect's Apply on a hand-made frame (n = z, no spin).
class EffectProbe {
 public:
  EffectProbe(const char* name, const std::vector<std::pair<std::string, double>>& given,
              double r_i, double r_j)
      : effect_(*EffectCatalogue::Get().Find(name)) {
    EXPECT_TRUE(ResolveEffectParameters(effect_, given, params_).ok());
    frame_.n = Eigen::Vector3d::UnitZ();
    frame_.omega_rel.setZero();
    frame_.r_i = r_i;
    frame_.r_j = r_j;
    frame_.r_eff = r_j > 0 ? r_i * r_j / (r_i + r_j) : r_i;
    frame_.e_star = EStar();
    frame_.g_star = kG;
    frame_.dt = 1e-6;
  }
  // Evaluates at `overlap` with normal velocity `vn`; returns the terms and fills `energy`.
  ContactTerms At(double overlap, double vn = 0.0, EffectEnergy* energy = nullptr) {
    frame_.overlap = overlap;
    frame_.vn = vn;
    ContactTerms t;
    t.torque_i.setZero();
    EffectEnergy en;
    effect_.Apply(frame_, params_, state_, &t, &en);
    if (energy) *energy = en;
    return t;
  }
  double Range() const { return effect_.InteractionRange(params_, frame_); }
  double* state() { return state_; }
  const double* params() const { return params_; }

 private:
  const ContactEffect& effect_;
  double params_[kMaxEffectParams] = {0};
  double state_[kMaxEffectState] = {0};
  ContactFrame frame_;
};

}  // namespace soilbin::dem::testing

#endif  // SOILBIN_TESTS_DEM_EFFECT_TEST_UTIL_H_
