// Coarse graining (dem/coarse_graining.h, docs/resolution.md) on the confined compression
// virtual test: a soil with a plastic linear spring (k1 ~ s under the rules) calibrated at d0 and
// run at d0 and at 1.5 d0 gives the same curve (its end stiffness and largest stress) to within a
// tenth under the rules, and a curve a third softer without them (so the test can fail). Reduced
// apparatus: an oedometer-like column (the plunger covers 90 % of the section), three seeds per
// size. (The angle of repose at two sizes is not here: on a pile small enough for a test the
// 6 mm particles are too few for the surface fit; docs/resolution.md.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "soil_models.h"
#include "soilbin/calibration_tests/compression.h"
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

std::vector<Curve> CompressionAt(const dem::Scenario& calibrated, double d, bool rules) {
  dem::Scenario model = calibrated;
  if (rules) {
    auto cg = dem::CoarseGrain(d / kD0, &model);
    EXPECT_TRUE(cg.ok()) << cg.status().ToString();
  }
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

}  // namespace
}  // namespace soilbin::calibration_tests
