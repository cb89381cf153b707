// Coarse graining (dem/coarse_graining.h, docs/resolution.md) on two virtual tests, three seeds
// per size, at d0 and at 1.5 d0, each for a soil model whose answer depends on a parameter the
// rules scale:
//  - the confined compression of a soil with a plastic linear spring (k1 ~ s under the rules)
//    gives the same curve (its end stiffness and largest stress) to within a tenth under the
//    rules, and a curve a third softer without them. Reduced apparatus: an oedometer-like column
//    (the plunger covers 90 % of the section).
//  - the angle of repose of a cohesive soil (EEPA with a constant pull-off force, f0 ~ s^2 under
//    the rules) is the same within the seeds' scatter under the rules, and a third lower without
//    them (the bulk cohesion ~ f0 / d^2 then falls to 1 / s^2). Reduced apparatus: a 50 x 75 mm
//    lifted cylinder, the angle fitted on the pile's flank (height window).
// Both fail when the rules are switched off (docs/resolution.md has the measured tables).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "soil_models.h"
#include "soilbin/calibration_tests/compression.h"
#include "soilbin/calibration_tests/repose.h"
#include "soilbin/dem/coarse_graining.h"

namespace soilbin::calibration_tests {
namespace {

constexpr double kD0 = 0.004;  // The calibrated size.
constexpr double kS = 1.5;     // The coarse run: 6 mm.

struct Spread {
  double mean = 0, sd = 0;
  int n = 0;
};
Spread Of(const std::vector<double>& v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  for (double x : v) s.mean += x / s.n;
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean) / std::max(1, s.n - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}
// The difference of two means in units of its standard error (the seeds' scatter).
double Separation(const Spread& a, const Spread& b) {
  const double se = std::sqrt(a.sd * a.sd / a.n + b.sd * b.sd / b.n);
  return std::fabs(a.mean - b.mean) / std::max(se, 1e-12);
}

// Hertz particles with a plastic linear spring as the normal law (Walton-Braun): the stiffness
// k1 (N/m) is what a coarse graining must scale.
dem::Scenario SpringSoil() {
  testing::SoilKnobs k;
  k.eepa = false;
  k.rolling_friction = 0.2;
  k.friction = 0.4;
  k.restitution = 0.3;
  dem::Scenario s = testing::SoilModel(k);
  s.pairs[0].properties.effects.push_back(
      {"hysteretic_spring", {{"loading_stiffness", 2000.0}, {"plasticity_ratio", 0.5}}});
  return s;
}

CompressionOptions Oedometer(double d, std::uint64_t seed) {
  CompressionOptions o = CompressionOptions::Reduced();
  o.bed.particle_diameter = d;
  o.bed.container_diameter = 0.06;
  o.bed.bed_height = 0.045;
  o.bed.seed = seed;
  o.bed.fill_friction_scale = 0.0;  // Frictionless fill: every size packs near random close.
  o.plunger_diameter = 0.054;
  o.speed_up = 20;
  o.travel = 0.009;
  o.sample_spacing = 5e-5;
  o.numerics.num_threads = 1;
  o.write_figure = false;
  return o;
}

// A curve: stress against the plunger's depth below the bed surface.
struct Curve {
  std::vector<double> x, stress_kpa;  // Depth below the surface (m), kPa.
  double surface = 0;                 // m above the floor.
};

// Tangent stiffness (kPa per mm) of the curve over the last `fraction` of the travel
// (least-squares slope): the loaded packing's confined modulus x 1 / H.
double EndSlope(const Curve& c, double travel, double fraction) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (c.x[i] < (1 - fraction) * travel || c.x[i] > travel) continue;
    const double x = 1e3 * c.x[i], y = c.stress_kpa[i];
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  return n > 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : NAN;
}

// The calibrated model (at kD0) as run at diameter d: scaled by the rules, or as it is.
dem::Scenario ModelAt(const dem::Scenario& calibrated, double d, bool rules) {
  dem::Scenario model = calibrated;
  if (rules) {
    auto cg = dem::CoarseGrain(d / kD0, &model);
    EXPECT_TRUE(cg.ok()) << cg.status().ToString();
  }
  return model;
}

std::vector<Curve> CompressionAt(const dem::Scenario& calibrated, double d, bool rules) {
  const dem::Scenario model = ModelAt(calibrated, d, rules);
  std::vector<Curve> out;
  for (std::uint64_t seed : {1, 2, 3}) {
    const CompressionOptions o = Oedometer(d, seed);
    auto r = RunConfinedCompression(model, o);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    if (!r.ok()) return {};
    out.push_back({r->displacement, r->stress_kpa, r->bed_surface_height});
    std::printf(
        "compression d %.1f mm seed %d rules %d: %zu particles, surface %.2f mm, max %.3f "
        "kPa, end slope %.3f / %.3f kPa/mm, solid fraction %.3f\n",
        1e3 * d, static_cast<int>(seed), rules ? 1 : 0, r->particles, 1e3 * r->bed_surface_height,
        r->max_stress_kpa, EndSlope(out.back(), o.travel, 0.4),
        EndSlope(out.back(), o.travel, 0.25), r->solid_fraction);
  }
  return out;
}

TEST(ScaleInvarianceTest, ConfinedCompressionCurveKeepsItsValueUnderTheRulesOnly) {
  const dem::Scenario soil = SpringSoil();
  const double travel = Oedometer(kD0, 1).travel;
  struct Measures {
    Spread slope, max_stress;
  };
  auto measure = [&](double d, bool rules) {
    std::vector<double> slope, max_stress;
    for (const auto& c : CompressionAt(soil, d, rules)) {
      slope.push_back(EndSlope(c, travel, 0.4));
      double m = 0;
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        if (c.x[i] <= travel) m = std::max(m, c.stress_kpa[i]);
      }
      max_stress.push_back(m);
    }
    return Measures{Of(slope), Of(max_stress)};
  };
  const Measures fine = measure(kD0, true), coarse = measure(kS * kD0, true),
                 raw = measure(kS * kD0, false);
  ASSERT_EQ(fine.slope.n, 3);
  ASSERT_EQ(coarse.slope.n, 3);
  ASSERT_EQ(raw.slope.n, 3);
  // The curve's stiffness over its last 40 % and its end point. Under the rules they agree to
  // within 10 and 15 % (what is left is the coarse packing's looser wall layers, solid fraction
  // 0.564 against 0.584, which no contact rule scales); without them the coarse bed is softer by
  // about 1 - 1/s = 33 %, far outside the seeds' scatter.
  for (const auto& [name, a, b, c, tol] :
       {std::tuple{"end slope", fine.slope, coarse.slope, raw.slope, 0.10},
        std::tuple{"max stress", fine.max_stress, coarse.max_stress, raw.max_stress, 0.15}}) {
    const double dev_rules = b.mean / a.mean - 1, dev_raw = c.mean / a.mean - 1;
    std::printf(
        "%s: %.3f +/- %.3f (d0), %.3f +/- %.3f (1.5 d0, rules: %+.1f %%, %.1f SE), %.3f "
        "+/- %.3f (1.5 d0, no rules: %+.1f %%, %.1f SE)\n",
        name, a.mean, a.sd, b.mean, b.sd, 100 * dev_rules, Separation(a, b), c.mean, c.sd,
        100 * dev_raw, Separation(a, c));
    EXPECT_LT(std::fabs(dev_rules), tol) << name;
    EXPECT_LT(dev_raw, -0.25) << name;
    EXPECT_GT(Separation(a, c), 3.0) << name;
    EXPECT_GT(std::fabs(dev_raw), 2.5 * std::fabs(dev_rules)) << name;
  }
}

// A cohesive soil: Hertz-Mindlin with EEPA's constant pull-off force f0 = -3 mN at d0 (4.2 x
// the weight of a 4 mm particle; no surface energy, a low plasticity ratio for a long step),
// sliding friction 0.5, EPSD rolling 0.2, G = 0.25 MPa (a soft model: the step is 2x that at
// 1 MPa; Hertz keeps its value under the rules). Its angle rises steeply with the cohesion:
// 42.5 deg here against 30.9 at f0 / 2.25 (measured, docs/resolution.md), so a rule that loses
// the cohesion shows.
dem::Scenario CohesiveSoil() {
  testing::SoilKnobs k;
  k.shear_modulus = 2.5e5;
  k.pull_off_force = -0.003;
  k.surface_energy = 0;
  k.plasticity = 0.3;
  k.friction = 0.5;
  k.rolling_friction = 0.2;
  k.restitution = 0.3;
  return testing::SoilModel(k);
}

// A 50 mm tube of a 75 mm column (2,567 particles at 4 mm, 761 at 6 mm) lifted at 0.1 m/s. The
// core of a cohesive column stands as a plateau, so the angle is fitted on the flank (the bins
// outward of the peak between 20 and 80 % of its height), on bins of d/2 so that the coarse
// pile's flank (about 20 mm, three 6 mm particles) still gives six points per sector.
ReposeOptions LiftedCylinder(double d, std::uint64_t seed) {
  ReposeOptions o = ReposeOptions::Reduced();
  o.bed.particle_diameter = d;
  o.bed.container_diameter = 0.05;
  o.bed.bed_height = 0.075;
  o.bed.seed = seed;
  o.lift_speed = 0.1;
  o.max_time = 1.0;
  o.fit_window = FitWindow::kHeight;
  o.bin_width = 0.5;
  o.numerics.num_threads = 1;
  o.write_figure = false;
  return o;
}

Spread ReposeAt(const dem::Scenario& calibrated, double d, bool rules) {
  const dem::Scenario model = ModelAt(calibrated, d, rules);
  std::vector<double> angles;
  for (std::uint64_t seed : {1, 2, 3}) {
    auto r = RunAngleOfRepose(model, LiftedCylinder(d, seed));
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    if (!r.ok()) return {};
    std::printf("repose d %.1f mm seed %d rules %d: %s\n", 1e3 * d, static_cast<int>(seed),
                rules ? 1 : 0, r->ToString().c_str());
    EXPECT_TRUE(r->at_rest);
    EXPECT_EQ(r->method, "sector_fit");
    angles.push_back(r->repose_deg);
  }
  return Of(angles);
}

TEST(ScaleInvarianceTest, CohesiveAngleOfReposeKeepsItsValueUnderTheRulesOnly) {
  const dem::Scenario soil = CohesiveSoil();
  const Spread fine = ReposeAt(soil, kD0, true), coarse = ReposeAt(soil, kS * kD0, true),
               raw = ReposeAt(soil, kS * kD0, false);
  ASSERT_EQ(fine.n, 3);
  ASSERT_EQ(coarse.n, 3);
  ASSERT_EQ(raw.n, 3);
  const double dev_rules = coarse.mean / fine.mean - 1, dev_raw = raw.mean / fine.mean - 1;
  std::printf(
      "angle of repose: %.2f +/- %.2f deg (d0), %.2f +/- %.2f (1.5 d0, rules: %+.1f %%, %.1f "
      "SE), %.2f +/- %.2f (1.5 d0, no rules: %+.1f %%, %.1f SE)\n",
      fine.mean, fine.sd, coarse.mean, coarse.sd, 100 * dev_rules, Separation(fine, coarse),
      raw.mean, raw.sd, 100 * dev_raw, Separation(fine, raw));
  // Under the rules the bulk cohesion ~ f0 / d^2 keeps its value, and so does the angle: within
  // two standard errors of the seeds' scatter, and within 10 % (the cap for a model the rules
  // scale exactly; what they cannot scale, the particle Bond number f0 / (m g) ~ 1 / s, and the
  // coarser surface are left). Without them the cohesion falls to 1 / s^2 = 0.44 of its value
  // and the angle toward the cohesionless pile's: more than a fifth lower, more than 3 seed SEs.
  EXPECT_LT(Separation(fine, coarse), 2.0);
  EXPECT_LT(std::fabs(dev_rules), 0.10);
  EXPECT_LT(dev_raw, -0.20);
  EXPECT_GT(Separation(fine, raw), 3.0);
  EXPECT_GT(std::fabs(dev_raw), 2.5 * std::fabs(dev_rules));
}

}  // namespace
}  // namespace soilbin::calibration_tests
