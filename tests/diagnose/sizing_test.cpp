// Sizing the DEM work (sizing.h, docs/diagnose.md "Sizing the DEM work"): the baseline averaged
// over its seeds, the predicted detectable size at the pilot's own plan against what the
// diagnosis computes on the same data, the prediction against Monte Carlo sessions drawn from
// the stated noise model, the floor that no DEM work lowers, and the usage errors.
//
// The sessions are synthetic (tests/diagnose/synthetic.h): a 6 % bed-to-bed offset and 3 %
// within-run scatter per DEM table, fingerprints on their baseline's bed (common random
// numbers), 3 replicates of 4 % CV. They test the arithmetic against that model, not the DEM.
#include "soilbin/diagnose/sizing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "soilbin/diagnose/diagnosis.h"
#include "synthetic.h"

namespace soilbin::diagnose {
namespace {

using testing::MakeSynthetic;
using testing::SyntheticSpec;

// A real lab (its own replicates, no preparation offset in the truth) or, with other_packing, a
// session that is itself one DEM run on another packing (--reference-is-dem).
SyntheticSpec Noise(unsigned seed, int seeds, bool other_packing) {
  SyntheticSpec spec;
  spec.seed = seed;
  spec.bed_cv = 0.06;
  spec.dem_cv = 0.03;
  spec.seed_runs = seeds;
  spec.fingerprint_noise = false;
  spec.lab_on_other_packing = other_packing;
  return spec;
}

SizingOptions Target(double change_percent, bool reference_is_dem) {
  SizingOptions o;
  o.diagnosis.uncertainty.reference_is_dem = reference_is_dem;
  o.diagnosis.leave_one_out = false;
  o.target_change_percent = change_percent;
  return o;
}

const SizingRow* Row(const Sizing& s, const std::string& name, int seeds, int fp_seeds) {
  for (const auto& r : s.rows)
    if (r.name == name && r.seeds == seeds &&
        (r.kind == "shift" || r.fingerprint_seeds == fp_seeds))
      return &r;
  return nullptr;
}

const CandidateSizing* Item(const Sizing& s, const std::string& name) {
  for (const auto& c : s.candidates)
    if (c.name == name) return &c;
  return nullptr;
}

TEST(DiagnoseSizing, AveragingTheSeedsDividesTheDemPartsByTheRuns) {
  const Dataset d = MakeSynthetic(Noise(3, 4, false)).dataset;
  const Dataset a = AverageBaselineSeeds(d);
  ASSERT_EQ(a.baseline_runs.size(), 5u);
  const double mean = (d.baseline[0][2] + d.baseline_seeds[0][0][2] + d.baseline_seeds[1][0][2] +
                       d.baseline_seeds[2][0][2] + d.baseline_seeds[3][0][2]) /
                      5.0;
  EXPECT_NEAR(a.baseline[0][2], mean, 1e-12 * mean);
  // The fingerprint keeps its paired difference to seed 1's bed.
  EXPECT_NEAR(a.candidates[0].simulated[0][2] - a.baseline[0][2],
              d.candidates[0].simulated[0][2] - d.baseline[0][2], 1e-9);
  auto one = ComputeUncertainty(d);
  auto avg = ComputeUncertainty(a);
  ASSERT_TRUE(one.ok() && avg.ok());
  // The same runs give the same parts; the averaged baseline's scatter and offset are over √5.
  EXPECT_DOUBLE_EQ((*avg)[0].bed_cv, (*one)[0].bed_cv);
  EXPECT_DOUBLE_EQ((*avg)[0].within_dem_cv, (*one)[0].within_dem_cv);
  EXPECT_EQ((*avg)[0].runs_averaged[2], 5);
  EXPECT_EQ((*one)[0].runs_averaged[2], 1);
  EXPECT_NEAR((*avg)[0].s_dem[2], (*one)[0].within_dem_cv * a.baseline[0][2] / std::sqrt(5.0),
              1e-12);
  const double shared = (*avg)[0].bed_cv * a.baseline[0][2] / std::sqrt(5.0);
  EXPECT_NEAR((*avg)[0].shared_sd[2], std::abs(shared), 1e-12);
  // Averaged runs and the noisy-fingerprint correction do not go together (yet).
  DiagnosisOptions rho0;
  rho0.fingerprint_correlation = 0.0;
  EXPECT_EQ(Diagnose(a, rho0).status().code(), StatusCode::kInvalidArgument);
}

// The prediction at the pilot's own plan is what the diagnosis computes on that data: every
// candidate's and the shift's θ_det, its changes, and the fingerprint's S/N, for a real lab and
// for a session from another packing.
TEST(DiagnoseSizing, PilotPlanEqualsTheDiagnosis) {
  for (const bool other : {false, true}) {
    const Dataset pilot = MakeSynthetic(Noise(11, 4, other)).dataset;
    SizingOptions o = Target(5.0, other);
    o.seeds = {4};
    o.fingerprint_seeds = {1};
    auto s = SizeDiagnosis(pilot, o);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_EQ(s->pilot_seeds, 4);
    auto d = Diagnose(AverageBaselineSeeds(pilot), o.diagnosis);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    for (const auto& c : d->candidates) {
      const SizingRow* r = Row(*s, c.name, 4, 1);
      ASSERT_NE(r, nullptr) << c.name;
      EXPECT_NEAR(r->detectable_theta, c.detectable_theta, 1e-9 * c.detectable_theta) << c.name;
      EXPECT_NEAR(Item(*s, c.name)->pilot_theta, c.detectable_theta, 1e-9 * c.detectable_theta);
      for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(r->detectable_change_pct[k], c.detectable_change_pct[k], 1e-9) << c.name;
      EXPECT_NEAR(r->fingerprint_snr, c.fingerprint_norm / c.fingerprint_noise_norm,
                  1e-9 * r->fingerprint_snr)
          << c.name;
    }
    const SizingRow* shift = Row(*s, "shift:draft_N", 4, 0);
    ASSERT_NE(shift, nullptr);
    EXPECT_NEAR(shift->detectable_theta, d->shifts[0].detectable_theta,
                1e-9 * shift->detectable_theta);
  }
}

// Monte Carlo: sessions drawn from the noise model with S extra seeds and the hidden effect at
// the θ_det predicted for S, analysed as `analyze --average-seeds`: the effect's own test at the
// gate's level (its boundary p < α) fires at about the power; with no effect at about α. The
// prediction comes from a pilot with 40 seeds (its parts well estimated); each session estimates
// its own τ and σ_w from its S seeds, which the prediction does not model (docs).
TEST(DiagnoseSizing, PredictedSizeIsFoundAtThePowerInMonteCarlo) {
  Dataset pilot = MakeSynthetic(Noise(101, 400, false)).dataset;
  // The pilot knows the lab's CV (its SDs at the model's 4 %): the check is of the prediction,
  // not of the pilot's estimates (whose own scatter the docs state).
  for (int o2 = 0; o2 < 2; ++o2)
    for (int c = 0; c < pilot.num_conditions(); ++c)
      pilot.measured_sd[o2][c] = 0.04 * pilot.measured_mean[o2][c];
  SizingOptions o = Target(5.0, false);
  o.seeds = {4, 12};
  o.fingerprint_seeds = {1};
  auto s = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const int trials = 600;
  for (const std::string name : {"tool_adhesion", "liquid_bridge"})
    for (const int seeds : {4, 12}) {
      const double theta = Row(*s, name, seeds, 1)->detectable_theta;
      int found = 0, false_alarms = 0;
      double sum_t = 0.0, sum_t2 = 0.0, sum_se = 0.0;
      for (int t = 0; t < trials; ++t) {
        for (const bool hidden : {true, false}) {
          SyntheticSpec spec = Noise(5000 + 7 * t + seeds, seeds, false);
          if (hidden) {
            spec.hidden = name;
            spec.hidden_theta = theta;
          }
          const Dataset ds = AverageBaselineSeeds(MakeSynthetic(spec).dataset);
          Diagnosis d;
          d.options = o.diagnosis;
          ASSERT_TRUE(UncertaintyStage(ds, &d).ok());
          ASSERT_TRUE(FitStage(ds, &d).ok());
          const int k = ds.CandidateIndex(name);
          // θ_det is the gate's detectable size: the gate (omnibus and shift tests) must fire.
          const bool fired = !d.gate_passed;
          if (hidden) {
            const double th = d.candidates[k].theta_unclipped;
            sum_t += th;
            sum_t2 += th * th;
            sum_se += d.candidates[k].theta_se;
          }
          (hidden ? found : false_alarms) += fired ? 1 : 0;
        }
      }
      const double rate = static_cast<double>(found) / trials;
      // The scatter of θ̃ over the sessions against the SE each session states for it (their
      // mean): 1 when the diagnosis's own interval is honest (printed, not asserted).
      const double mean = sum_t / trials;
      const double sd_ratio = std::sqrt(sum_t2 / trials - mean * mean) / (sum_se / trials);
      const double alpha_rate = static_cast<double>(false_alarms) / trials;
      RecordProperty(fmt::format("{}_S{}_theta", name, seeds), fmt::format("{:.4f}", theta));
      RecordProperty(fmt::format("{}_S{}_rate", name, seeds), fmt::format("{:.3f}", rate));
      RecordProperty(fmt::format("{}_S{}_null", name, seeds), fmt::format("{:.3f}", alpha_rate));
      RecordProperty(fmt::format("{}_S{}_sd_ratio", name, seeds), fmt::format("{:.3f}", sd_ratio));
      std::printf(
          "%s S=%d: θ_det %.4f, found %.3f (power 0.8), null %.3f (α 0.05), mean θ̃ %.4f, "
          "sd(θ̃)/mean stated SE %.3f\n",
          name.c_str(), seeds, theta, rate, alpha_rate, mean, sd_ratio);
      // Each session estimates τ, σ_w and the lab's CV from its own runs, which the prediction
      // takes as known (the rate falls short of the power), and the gate's power is taken as its
      // strongest test's, a lower bound of the union's (the rate rises above it): docs.
      EXPECT_GT(rate, 0.65) << name << " S=" << seeds;
      EXPECT_LT(rate, 0.97) << name << " S=" << seeds;
      EXPECT_NEAR(mean, theta, 0.1 * theta) << name << " S=" << seeds;
      EXPECT_LT(alpha_rate, 0.14) << name << " S=" << seeds;
    }
  // More seeds, a smaller size.
  EXPECT_LT(Row(*s, "tool_adhesion", 12, 1)->detectable_theta,
            Row(*s, "tool_adhesion", 4, 1)->detectable_theta);
}

// S → ∞ leaves the lab's part: the size falls with S to the floor (the plan with no DEM part),
// and four times the replicates (SE_meas halved) about halve it (not exactly: the relative part
// of SE grows with the effect, θΔ/ȳ).
TEST(DiagnoseSizing, InfiniteSeedsLeaveTheLabsPart) {
  const Dataset pilot = MakeSynthetic(Noise(21, 4, false)).dataset;
  SizingOptions o = Target(5.0, false);
  o.seeds = {0, 1, 4, 16, 1000000};
  o.fingerprint_seeds = {1};
  auto s = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const CandidateSizing* c = Item(*s, "tool_adhesion");
  const double floor = c->floor_theta;
  ASSERT_TRUE(std::isfinite(floor) && floor > 0.0);
  double last = 1e300;
  for (int S : o.seeds) {
    const double t = Row(*s, "tool_adhesion", S, 1)->detectable_theta;
    EXPECT_LT(t, last) << S;
    EXPECT_GT(t, floor) << S;
    last = t;
  }
  EXPECT_NEAR(last, floor, 1e-3 * floor);
  o.lab_replicates = 12;  // n = 3 → 12: SE_meas halves.
  auto s12 = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s12.ok());
  EXPECT_NEAR(Item(*s12, "tool_adhesion")->floor_theta / floor, 0.5, 0.05);
}

// A target below the floor is said to be unreachable by DEM work, naming the lab's part; the
// plan offered then is the closest, not one that meets it.
TEST(DiagnoseSizing, UnreachableTargetNamesTheLabsPart) {
  const Dataset pilot = MakeSynthetic(Noise(31, 6, true)).dataset;
  SizingOptions o = Target(0.2, true);  // A 0.2 % change of draft: far below the lab's noise.
  auto s = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_FALSE(s->meets_all);
  for (const auto& c : s->candidates) {
    EXPECT_FALSE(c.reachable) << c.name;
    EXPECT_EQ(c.smallest_plan, -1) << c.name;
    EXPECT_GT(c.floor_theta, c.target_theta) << c.name;
  }
  const std::string text = FormatSizingText(pilot, *s);
  EXPECT_NE(text.find("unreachable by DEM work alone"), std::string::npos) << text;
  // The session is one DEM run on another packing: its preparation (bed) offset or its own run's
  // scatter sets the floor, whichever is larger on this draw; named either way.
  EXPECT_TRUE(text.find("the lab preparation's shared offset") != std::string::npos ||
              text.find("the reference's own DEM run") != std::string::npos)
      << text;
  // A reachable target: the chosen plan meets it for all and is the cheapest that does.
  // (The fingerprints here are exact, common random numbers at their best: no S/N asked.)
  o.target_change_percent = 80.0;
  o.min_fingerprint_snr = 0.0;
  auto ok = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(ok.ok());
  ASSERT_TRUE(ok->meets_all) << FormatSizingText(pilot, *ok);
  for (const auto& r : ok->rows) {
    bool all = true;
    for (const auto& r2 : ok->rows)
      if (r2.seeds == r.seeds &&
          (r2.kind == "shift" || r.kind == "shift" || r2.fingerprint_seeds == r.fingerprint_seeds))
        all = all && r2.meets;
    if (all && r.kind != "shift") {
      EXPECT_GE(r.dem_runs, ok->budget.total);
    }
  }
  EXPECT_EQ(ok->budget.total,
            ComputeRunBudget(15, ok->chosen_seeds, 4, 0, -1, ok->chosen_fingerprint_seeds).total);
}

// Paired fingerprint seeds do not move θ_det (the linear fit takes the fingerprint as exact) but
// lift it above its noise by √F; the "meets" rule asks for the S/N.
TEST(DiagnoseSizing, PairedFingerprintSeedsRaiseTheSignalToNoise) {
  const Dataset pilot = MakeSynthetic(Noise(41, 4, false)).dataset;
  SizingOptions o = Target(5.0, false);
  o.seeds = {8};
  o.fingerprint_seeds = {1, 4};
  o.min_fingerprint_snr = 1e6;  // Nothing meets it.
  auto s = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s.ok());
  const SizingRow* f1 = Row(*s, "rate_damping", 8, 1);
  const SizingRow* f4 = Row(*s, "rate_damping", 8, 4);
  EXPECT_DOUBLE_EQ(f1->detectable_theta, f4->detectable_theta);
  EXPECT_NEAR(f4->fingerprint_snr, 2.0 * f1->fingerprint_snr, 1e-9 * f4->fingerprint_snr);
  EXPECT_FALSE(f4->meets);
  EXPECT_EQ(f4->dem_runs, ComputeRunBudget(15, 8, 4, 0, -1, 4).total);
  EXPECT_EQ(f4->dem_runs - f1->dem_runs, 3 * 4 * 15);  // 3 more seeds × 4 candidates × 15.
  // F > 1 + S cannot pair: not offered.
  o.seeds = {0};
  auto s0 = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(s0.ok());
  EXPECT_EQ(Row(*s0, "rate_damping", 0, 4), nullptr);
}

// A fingerprint whose paired seeds measured no scatter (common random numbers at their best)
// stands above any noise: S/N ∞, in the sizing and in the diagnosis's "below DEM noise" flag.
TEST(DiagnoseSizing, MeasuredPairedScatterReplacesTheAssumedOne) {
  Dataset pilot = MakeSynthetic(Noise(41, 4, false)).dataset;
  SizingOptions o = Target(10.0, false);
  o.seeds = {4};
  o.fingerprint_seeds = {1, 2};
  auto assumed = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(assumed.ok());
  const int k = pilot.CandidateIndex("tool_adhesion");
  pilot.candidates[k].paired_noise_cv = 0.0;  // The paired seeds agreed exactly.
  auto exact = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(exact.ok());
  EXPECT_TRUE(std::isinf(Row(*exact, "tool_adhesion", 4, 1)->fingerprint_snr));
  // θ_det ≤ θ_T at S = 4 on this pilot: met now, where the assumed noise failed it.
  ASSERT_LE(Row(*exact, "tool_adhesion", 4, 1)->detectable_theta,
            Item(*exact, "tool_adhesion")->target_theta);
  EXPECT_TRUE(Row(*exact, "tool_adhesion", 4, 1)->meets);
  EXPECT_FALSE(Row(*assumed, "tool_adhesion", 4, 1)->meets);
  EXPECT_FALSE(std::isinf(Row(*assumed, "tool_adhesion", 4, 1)->fingerprint_snr));
  EXPECT_DOUBLE_EQ(Row(*exact, "tool_adhesion", 4, 1)->detectable_theta,
                   Row(*assumed, "tool_adhesion", 4, 1)->detectable_theta);
  auto d = Diagnose(AverageBaselineSeeds(pilot), o.diagnosis);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->candidates[k].fingerprint_noise_norm, 0.0);
  EXPECT_NE(d->candidates[k].verdict, "below DEM noise");
  // A measured scatter c gives the noise norm of D = diag((c ŷ)²/SE²), whitened.
  pilot.candidates[k].paired_noise_cv = 0.05;
  auto d5 = Diagnose(AverageBaselineSeeds(pilot), o.diagnosis);
  auto s5 = SizeDiagnosis(pilot, o);
  ASSERT_TRUE(d5.ok() && s5.ok());
  EXPECT_NEAR(Row(*s5, "tool_adhesion", 4, 1)->fingerprint_snr,
              d5->candidates[k].fingerprint_norm / d5->candidates[k].fingerprint_noise_norm,
              1e-9 * Row(*s5, "tool_adhesion", 4, 1)->fingerprint_snr);
}

TEST(DiagnoseSizing, BadTargetsAreUsageErrors) {
  const Dataset pilot = MakeSynthetic(Noise(51, 2, false)).dataset;
  auto code = [&](const SizingOptions& o) { return SizeDiagnosis(pilot, o).status().code(); };
  SizingOptions none = Target(0.0, false);
  EXPECT_EQ(code(none), StatusCode::kInvalidArgument);
  SizingOptions both = Target(5.0, false);
  both.target_theta = 1.0;
  EXPECT_EQ(code(both), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(Target(-5.0, false)), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(Target(std::nan(""), false)), StatusCode::kInvalidArgument);
  SizingOptions output = Target(5.0, false);
  output.target_output = "vertical_N";
  EXPECT_EQ(code(output), StatusCode::kInvalidArgument);
  SizingOptions seeds = Target(5.0, false);
  seeds.seeds = {-1};
  EXPECT_EQ(code(seeds), StatusCode::kInvalidArgument);
  SizingOptions fps = Target(5.0, false);
  fps.fingerprint_seeds = {0};
  EXPECT_EQ(code(fps), StatusCode::kInvalidArgument);
  SizingOptions power = Target(5.0, false);
  power.diagnosis.detect_power = 1.0;
  EXPECT_EQ(code(power), StatusCode::kInvalidArgument);
  SizingOptions who = Target(5.0, false);
  who.candidates = {"gravity"};
  EXPECT_EQ(code(who), StatusCode::kInvalidArgument);
  // A strength target sizes the candidates only (a shift has no strength).
  SizingOptions theta;
  theta.target_theta = 1.0;
  auto s = SizeDiagnosis(pilot, theta);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->candidates.size(), 4u);
  for (const auto& c : s->candidates) EXPECT_DOUBLE_EQ(c.target_theta, 1.0);
  // A pilot without seeds cannot be sized: a data error, not a usage error.
  const Dataset bare = MakeSynthetic(Noise(51, 0, false)).dataset;
  EXPECT_EQ(SizeDiagnosis(bare, Target(5.0, false)).status().code(), StatusCode::kDataError);
}

}  // namespace
}  // namespace soilbin::diagnose
