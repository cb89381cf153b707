// Coarse graining (coarse_graining.h): under geometric similarity (radii, overlaps and the time
// step x s, masses x s^3, angular speeds / s, the same normal speed) every effect of the
// catalogue, with its parameters scaled by CoarseGrain, gives s^2 times the normal force and s^3
// times the torque along a whole loading-unloading history; the effects that scale parameters
// do not without the rules (so the rules are what makes the check pass). Plus the scenario-level
// contract: the pairs' given lists, the time step, the refusals.
#include "soilbin/dem/coarse_graining.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "soilbin/dem/effect.h"

namespace soilbin::dem {
namespace {

// A strength for every built-in so that each acts (the catalogue's defaults switch some off).
const std::map<std::string, std::vector<std::pair<std::string, double>>>& TestParameters() {
  static const std::map<std::string, std::vector<std::pair<std::string, double>>> m = {
      {"rolling_constant_torque", {{"coefficient", 0.3}, {"regularisation_speed", 2.0}}},
      {"rolling_epsd", {{"coefficient", 0.3}}},
      {"eepa", {{"constant_pull_off_force", -0.005}, {"surface_energy", 0.4}}},
      {"linear_cohesion", {{"energy_density", 2e5}}},
      {"liquid_bridge", {{"surface_tension", 0.072}, {"moisture_content", 0.1}}},
      {"tool_adhesion", {{"adhesion_stress", 2e4}, {"geometry_only", 0.0}}},
      {"hysteretic_spring", {{"loading_stiffness", 2e4}, {"plasticity_ratio", 0.5}}},
      {"rate_damping", {{"coefficient", 1e5}, {"exponent", 0.5}}},
  };
  return m;
}

struct Trace {
  std::vector<double> fn, torque;
};

// Overlap history (in radii): approach from a gap, load to 2 %, unload into tension, separate.
// Spinning (omega ~ 1/r) so that rolling effects act; the normal speed is the same at both sizes.
Trace History(const ContactEffect& e, const double* params, double r, double s) {
  const std::vector<double> delta_over_r = {-0.004, 0.0005, 0.004,   0.01,   0.02,  0.015,
                                            0.008,  0.002,  -0.0005, -0.002, -0.006};
  std::array<double, kMaxEffectState> state{};
  Trace t;
  for (std::size_t k = 0; k < delta_over_r.size(); ++k) {
    ContactFrame f;
    f.n = Eigen::Vector3d::UnitZ();
    f.r_i = f.r_j = s * r;
    f.r_eff = 0.5 * s * r;
    f.overlap = delta_over_r[k] * s * r;
    f.m_eff = 0.5 * 2000 * 4.19 * std::pow(s * r, 3);
    f.e_star = 1e7;
    f.g_star = 4e6;
    f.vn = k < 5 ? -0.2 : 0.15;
    f.omega_rel = Eigen::Vector3d(3.0, -1.0, 0.5) / (s * r) * 1e-3;
    f.dt = 1e-6 * s;
    ContactTerms terms;
    terms.torque_i.setZero();
    if (f.overlap > 0) {  // The Hertz base law at this overlap (an effect may replace it).
      terms.fn_elastic = 4.0 / 3.0 * f.e_star * std::sqrt(f.r_eff) * std::pow(f.overlap, 1.5);
      terms.sn = 2 * f.e_star * std::sqrt(f.r_eff * f.overlap);
      terms.st = 8 * f.g_star * std::sqrt(f.r_eff * f.overlap);
    }
    terms.coulomb_normal = std::max(0.0, terms.fn_elastic);
    EffectEnergy energy;
    e.Apply(f, params, state.data(), &terms, &energy);
    t.fn.push_back(terms.fn_elastic + terms.fn_extra);
    t.torque.push_back(terms.torque_i.norm());
  }
  return t;
}

// Largest relative deviation of b from factor x a over the history (where a is not ~0).
double Deviation(const std::vector<double>& a, const std::vector<double>& b, double factor) {
  double scale = 0;
  for (double v : a) scale = std::max(scale, std::fabs(v));
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::fabs(a[k]) < 1e-9 * scale) continue;
    worst = std::max(worst, std::fabs(b[k] / (factor * a[k]) - 1.0));
  }
  return worst;
}

TEST(CoarseGrainingTest, EveryEffectScalesForcesAsSizeSquaredAndTorquesAsSizeCubed) {
  constexpr double kS = 2.5, kR = 0.002;
  for (const auto& effect : EffectCatalogue::Get().effects()) {
    const EffectInfo& info = effect->info();
    SCOPED_TRACE(info.name);
    ASSERT_TRUE(TestParameters().count(info.name)) << "add the new effect to TestParameters";
    Scenario model;
    model.pairs.push_back({"soil", "soil", {}});
    model.pairs[0].properties.effects.push_back({info.name, TestParameters().at(info.name)});
    std::array<double, kMaxEffectParams> p1{}, p2{};
    ASSERT_TRUE(
        ResolveEffectParameters(*effect, model.pairs[0].properties.effects[0].given, p1.data())
            .ok());
    auto sum = CoarseGrain(kS, &model);
    ASSERT_TRUE(sum.ok()) << sum.status().ToString();
    ASSERT_TRUE(
        ResolveEffectParameters(*effect, model.pairs[0].properties.effects[0].given, p2.data())
            .ok());
    const Trace small = History(*effect, p1.data(), kR, 1.0);
    const Trace big = History(*effect, p2.data(), kR, kS);
    const Trace big_unscaled = History(*effect, p1.data(), kR, kS);
    EXPECT_LT(Deviation(small.fn, big.fn, kS * kS), 1e-9);
    EXPECT_LT(Deviation(small.torque, big.torque, kS * kS * kS), 1e-9);
    if (!info.size_exponents.empty()) {
      // Without the rules the same history is not similar: the check can fail.
      EXPECT_GT(std::max(Deviation(small.fn, big_unscaled.fn, kS * kS),
                         Deviation(small.torque, big_unscaled.torque, kS * kS * kS)),
                0.05);
      // Every listed parameter that is not zero (a zero bridge_volume means "from the
      // moisture", and stays zero).
      EXPECT_GE(sum->scaled.size(), 1u);
      EXPECT_LE(sum->scaled.size(), info.size_exponents.size());
    } else {
      EXPECT_TRUE(sum->scaled.empty());
    }
  }
}

TEST(CoarseGrainingTest, ScalesGivenAndDefaultValuesTheTimeStepAndNothingAtFactorOne) {
  Scenario model;
  model.options.time_step = 2e-6;
  model.pairs.push_back({"soil", "soil", {}});
  model.pairs[0].properties.friction = 0.4;
  model.pairs[0].properties.rolling_friction = 0.2;
  // f0 given, surface energy at its default (0: stays 0), k1 of a spring on its default 1e5.
  model.pairs[0].properties.effects.push_back({"eepa", {{"constant_pull_off_force", -0.004}}});
  model.pairs.push_back({"soil", "steel", {}});
  model.pairs[1].properties.effects.push_back({"hysteretic_spring", {}});
  Scenario same = model;
  ASSERT_TRUE(CoarseGrain(1.0, &same).ok());
  EXPECT_EQ(same.CanonicalText(), model.CanonicalText());

  auto sum = CoarseGrain(2.0, &model);
  ASSERT_TRUE(sum.ok()) << sum.status().ToString();
  const auto& eepa = model.pairs[0].properties.effects[0].given;
  ASSERT_EQ(eepa.size(), 1u);  // surface_energy 0 x 2 = 0: not written.
  EXPECT_DOUBLE_EQ(eepa[0].second, -0.016);
  const auto& spring = model.pairs[1].properties.effects[0].given;
  ASSERT_EQ(spring.size(), 1u);
  EXPECT_EQ(spring[0].first, "loading_stiffness");
  EXPECT_DOUBLE_EQ(spring[0].second, 2e5);
  EXPECT_DOUBLE_EQ(model.options.time_step, 4e-6);
  EXPECT_DOUBLE_EQ(model.pairs[0].properties.friction, 0.4);
  EXPECT_DOUBLE_EQ(model.pairs[0].properties.rolling_friction, 0.2);
  EXPECT_EQ(sum->scaled.size(), 3u);
  EXPECT_NE(sum->ToString().find("eepa.constant_pull_off_force"), std::string::npos);
}

TEST(CoarseGrainingTest, RefusesOutOfRangeValuesNonHertzianEepaAndBadFactors) {
  Scenario model;
  model.pairs.push_back({"soil", "soil", {}});
  model.pairs[0].properties.effects.push_back({"eepa", {{"constant_pull_off_force", -1.0}}});
  Scenario too_big = model;
  const auto r = CoarseGrain(4.0, &too_big);  // -16 N is below the range's -10 N.
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("soil-soil"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("constant_pull_off_force"), std::string::npos);
  Scenario linear;
  linear.pairs.push_back({"soil", "soil", {}});
  linear.pairs[0].properties.effects.push_back({"eepa", {{"slope_exponent", 1.0}}});
  const auto l = CoarseGrain(2.0, &linear);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.status().message().find("slope_exponent"), std::string::npos) << l.status().message();
  EXPECT_FALSE(CoarseGrain(0.0, &model).ok());
  EXPECT_FALSE(CoarseGrain(-2.0, &model).ok());
}

}  // namespace
}  // namespace soilbin::dem
