// The diagnosis on synthetic tables with a known truth: a hidden effect is named, its strength
// recovered, the error falls to the measurement noise; a null dataset needs no effect; look-alike
// fingerprints form a group; one dominating condition is caught by leave-one-out; the boundary
// p-value and the Bayes factor agree with Monte Carlo and quadrature.
#include "soilbin/diagnose/diagnosis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "soilbin/diagnose/outputs.h"
#include "soilbin/diagnose/plan.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/stats/metrics.h"
#include "synthetic.h"
#include "test_util.h"

namespace soilbin::diagnose {
namespace {

using testing::MakeSynthetic;
using testing::SyntheticSpec;

// AARE (%) of `sim` against the measured means of output o.
double Aare(const Dataset& d, const Grid& sim, int o) {
  std::vector<stats::PairedValue> pairs;
  for (int c = 0; c < d.num_conditions(); ++c) {
    stats::PairedValue p;
    p.measured = d.measured_mean[o][c];
    p.simulated = sim[o][c];
    pairs.push_back(p);
  }
  auto m = stats::ComputeMetrics(pairs);
  EXPECT_TRUE(m.ok());
  return m.ok() ? m.value().aare_pct : 1e9;
}

int IndexOf(const Dataset& d, const std::string& name) { return d.CandidateIndex(name); }

struct Tally {
  int named = 0, covered = 0, aare_ok = 0, trials = 0;
  double posterior_sum = 0.0, theta_sum = 0.0, aare_before = 0.0, aare_after = 0.0,
         aare_noise = 0.0;
};

Tally RunHidden(const std::string& hidden, double theta, int trials, unsigned first_seed) {
  Tally t;
  for (int s = 0; s < trials; ++s) {
    SyntheticSpec spec;
    spec.hidden = hidden;
    spec.hidden_theta = theta;
    spec.seed = first_seed + s;
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset);
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (!d.ok()) continue;
    const int k = IndexOf(syn.dataset, hidden);
    const Diagnosis& dx = d.value();
    ++t.trials;
    // Named: the chosen group contains the hidden effect, and it has the highest posterior.
    if (dx.chosen_group >= 0 && dx.chosen_group == dx.candidates[k].group &&
        dx.verdict != Verdict::kAgrees)
      ++t.named;
    const CandidateScore& sc = dx.candidates[k];
    t.posterior_sum += sc.posterior;
    t.theta_sum += sc.theta;
    if (theta >= sc.theta_ci_low && theta <= sc.theta_ci_high) ++t.covered;
    const double before = Aare(syn.dataset, syn.dataset.baseline, 0);
    const double after = Aare(syn.dataset, PredictedSimulation(syn.dataset, k, sc.theta), 0);
    const double noise = Aare(syn.dataset, syn.truth, 0);  // The truth against its measurement.
    t.aare_before += before;
    t.aare_after += after;
    t.aare_noise += noise;
    if (after <= 1.25 * noise + 0.25) ++t.aare_ok;
  }
  return t;
}

void Print(const std::string& what, const Tally& t) {
  std::printf(
      "%s: named %d/%d, mean posterior %.3f, mean theta %.3f, 95%% interval covers %d/%d, "
      "draft AARE before %.2f %% after %.2f %% noise %.2f %%, after within noise %d/%d\n",
      what.c_str(), t.named, t.trials, t.posterior_sum / t.trials, t.theta_sum / t.trials,
      t.covered, t.trials, t.aare_before / t.trials, t.aare_after / t.trials,
      t.aare_noise / t.trials, t.aare_ok, t.trials);
}

TEST(DiagnoseHiddenEffect, NamesRateDampingRecoversStrengthAndCutsTheError) {
  const Tally t = RunHidden("rate_damping", 0.5, 40, 100);
  Print("rate_damping theta=0.5", t);
  EXPECT_GE(t.named, 39);
  EXPECT_GT(t.posterior_sum / t.trials, 0.9);
  // A 95 % interval covers the truth in about 95 % of datasets (binomial: ≥ 34 of 40 at 1 %).
  EXPECT_GE(t.covered, 34);
  EXPECT_NEAR(t.theta_sum / t.trials, 0.5, 0.05);
  EXPECT_GE(t.aare_ok, 38);
  EXPECT_GT(t.aare_before / t.trials, 2.0 * t.aare_noise / t.trials);
}

TEST(DiagnoseHiddenEffect, NamesToolAdhesion) {
  const Tally t = RunHidden("tool_adhesion", 1.0, 40, 200);
  Print("tool_adhesion theta=1", t);
  EXPECT_GE(t.named, 38);
  EXPECT_GE(t.covered, 34);
  EXPECT_NEAR(t.theta_sum / t.trials, 1.0, 0.1);
  EXPECT_GE(t.aare_ok, 38);
}

// Noisy fingerprints (errors in variables). Every table is one DEM run with 6 % scatter, about
// the size of the effect's change per cell, so the linear fit (exact fingerprints, ρ = 1) is
// attenuated towards 0 and its interval too narrow; the deviance with the fingerprints' noise
// (ρ = 0) recovers the strength and covers it.
struct NoisyTally {
  int named = 0, covered = 0, trials = 0;
  double theta_sum = 0.0;
};

NoisyTally RunNoisy(double rho, int trials) {
  NoisyTally t;
  for (int s = 0; s < trials; ++s) {
    SyntheticSpec spec;
    spec.hidden = "rate_damping";
    spec.hidden_theta = 1.0;
    spec.dem_cv = 0.06;
    spec.seed_runs = 2;
    spec.seed = 500 + s;
    const auto syn = MakeSynthetic(spec);
    DiagnosisOptions options;
    options.fingerprint_correlation = rho;
    options.leave_one_out = false;
    // These tables have independent noise only (no bed offset), which is what this test's
    // estimator is checked against. With the shared-offset model on, the offset τ estimated from
    // three runs (2 dof) is spuriously positive about half the time, whitening takes the level
    // out of this near-uniform fingerprint and the corrected ratio estimator's skew shows: mean
    // θ̂ 1.20 instead of 0.99 (docs/diagnose.md).
    options.uncertainty.shared_offset = false;
    auto d = Diagnose(syn.dataset, options);
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (!d.ok()) continue;
    const int k = IndexOf(syn.dataset, spec.hidden);
    const CandidateScore& sc = d.value().candidates[k];
    ++t.trials;
    if (d.value().chosen_group == sc.group && d.value().verdict != Verdict::kAgrees) ++t.named;
    if (spec.hidden_theta >= sc.theta_ci_low && spec.hidden_theta <= sc.theta_ci_high) ++t.covered;
    t.theta_sum += sc.theta;
  }
  return t;
}

TEST(DiagnoseHiddenEffect, NoisyFingerprintsErrorsInVariablesRecoverTheStrength) {
  const int trials = 40;
  const NoisyTally eiv = RunNoisy(0.0, trials), linear = RunNoisy(1.0, trials);
  std::printf(
      "noisy fingerprints, rate_damping theta=1: errors-in-variables mean theta %.3f, covers "
      "%d/%d, named %d; linear mean theta %.3f, covers %d/%d, named %d\n",
      eiv.theta_sum / eiv.trials, eiv.covered, eiv.trials, eiv.named,
      linear.theta_sum / linear.trials, linear.covered, linear.trials, linear.named);
  ASSERT_EQ(eiv.trials, trials);
  EXPECT_NEAR(eiv.theta_sum / trials, 1.0, 0.08);
  EXPECT_GE(eiv.covered, 34);  // 95 % intervals: ≥ 34 of 40 at the 1 % level.
  // Named 34 of 40 (36 before the common shift became an explanation of its own: this
  // synthetic rate_damping fingerprint is a near-uniform +9 to +15 % draft rise, which a draft
  // shift explains nearly as well when the fingerprint is this noisy).
  EXPECT_GE(eiv.named, 33);
  // The linear fit is attenuated and over-confident on the same data.
  EXPECT_LT(linear.theta_sum / trials, 0.9);
  EXPECT_LT(linear.covered, eiv.covered);
}

TEST(DiagnosePrimitives, NoiseCorrectedFitReducesToTheLinearOneAsTheNoiseVanishes) {
  // With a DEM scatter of 10⁻⁵ the correction is negligible: θ, its interval and the Bayes
  // factor (quadrature of the likelihood against the prior) must match the closed forms.
  SyntheticSpec spec;
  spec.hidden = "rate_damping";
  spec.hidden_theta = 0.6;
  spec.dem_cv = 1e-5;
  spec.seed_runs = 2;
  spec.seed = 11;
  const auto syn = MakeSynthetic(spec);
  for (ThetaPrior prior : {ThetaPrior::kHalfNormal, ThetaPrior::kUniform}) {
    DiagnosisOptions exact, noisy;
    exact.prior = noisy.prior = prior;
    exact.prior_scale = noisy.prior_scale = prior == ThetaPrior::kUniform ? 3.0 : 1.0;
    noisy.fingerprint_correlation = 0.0;
    auto a = Diagnose(syn.dataset, exact), b = Diagnose(syn.dataset, noisy);
    ASSERT_TRUE(a.ok() && b.ok());
    for (std::size_t k = 0; k < a.value().candidates.size(); ++k) {
      const CandidateScore &x = a.value().candidates[k], &y = b.value().candidates[k];
      EXPECT_NEAR(y.theta, x.theta, 1e-6) << x.name;
      EXPECT_NEAR(y.theta_ci_high, x.theta_ci_high, 1e-6) << x.name;
      EXPECT_NEAR(y.log_bayes_factor, x.log_bayes_factor,
                  1e-4 * (1.0 + std::abs(x.log_bayes_factor)))
          << x.name << " " << ToString(prior);
    }
  }
}

TEST(DiagnosePrimitives, MisfitProfileWithFingerprintNoise) {
  // V = 1 + v·u(u − 1): 1 at the two runs (θ = 0 and θ = θ_unit), below between, above beyond.
  const std::vector<double> r{2.0, -1.0}, f{1.0, 0.5}, v{0.8, 0.0};
  EXPECT_DOUBLE_EQ(MisfitProfile(r, f, v, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(MisfitProfile(r, f, v, 1.0), 1.0 + 2.25);
  const double vh = 1.0 - 0.8 * 0.25;  // θ = ½.
  EXPECT_NEAR(MisfitProfile(r, f, v, 0.5), 2.25 / vh + 1.5625, 1e-12);
  const double v3 = 1.0 + 0.8 * 6.0;  // θ = 3.
  EXPECT_NEAR(MisfitProfile(r, f, v, 3.0), 1.0 / v3 + 6.25, 1e-12);
  // The likelihood adds ln V (0 at the runs).
  EXPECT_NEAR(Deviance(r, f, v, 3.0, 1.0, {}, true), 1.0 / v3 + std::log(v3) + 6.25, 1e-12);
  EXPECT_DOUBLE_EQ(Deviance(r, f, v, 1.0, 1.0, {}, true), 1.0 + 2.25);
  // θ_unit rescales the noise term (the secant chord through a rerun at θ_run = 2).
  EXPECT_NEAR(MisfitProfile(r, f, v, 1.0, 2.0), 1.0 / vh + 2.25, 1e-12);
  // The mask drops cells; without noise it is the plain Σ(r − θf)².
  EXPECT_DOUBLE_EQ(MisfitProfile(r, f, {}, 1.0, 1.0, {0, 1}), 2.25);
}

TEST(DiagnoseUncertainty, ReferenceIsDemAddsItsScatter) {
  SyntheticSpec spec;
  spec.dem_cv = 0.05;
  spec.seed_runs = 1;
  const auto syn = MakeSynthetic(spec);
  UncertaintyOptions plain, ref;
  ref.reference_is_dem = true;
  auto a = ComputeUncertainty(syn.dataset, plain), b = ComputeUncertainty(syn.dataset, ref);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int o = 0; o < 2; ++o)
    for (int c = 0; c < syn.dataset.num_conditions(); ++c) {
      // The reference's own scatter is the independent part σ_w (the shared part is its offset).
      const double s_ref = b.value()[o].within_dem_cv * syn.dataset.measured_mean[o][c];
      EXPECT_DOUBLE_EQ(a.value()[o].s_reference[c], 0.0);
      EXPECT_NEAR(b.value()[o].s_reference[c], s_ref, 1e-9 * s_ref);
      EXPECT_NEAR(b.value()[o].se[c], std::hypot(a.value()[o].se[c], s_ref), 1e-9 * s_ref);
    }
}

TEST(DiagnoseHiddenEffect, CollinearFingerprintsAreReportedAsOneGroup) {
  SyntheticSpec spec;
  spec.hidden = "liquid_bridge";
  spec.hidden_theta = 0.4;
  spec.seed = 7;
  const auto syn = MakeSynthetic(spec);
  auto d = Diagnose(syn.dataset);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const Diagnosis& dx = d.value();
  const int lb = IndexOf(syn.dataset, "liquid_bridge"),
            hs = IndexOf(syn.dataset, "hysteretic_spring");
  EXPECT_GT(dx.similarity[lb][hs], 0.9);
  EXPECT_EQ(dx.candidates[lb].group, dx.candidates[hs].group);
  EXPECT_EQ(dx.verdict, Verdict::kGroup);
  EXPECT_EQ(dx.chosen_group, dx.candidates[lb].group);
  EXPECT_GT(dx.groups[dx.chosen_group].posterior, 0.95);
  // Neither member is confidently the winner on its own.
  EXPECT_LT(dx.candidates[lb].posterior, 0.9);
  EXPECT_LT(dx.candidates[hs].posterior, 0.9);
  EXPECT_NE(dx.summary.find("cannot tell apart"), std::string::npos) << dx.summary;
  std::printf("group posterior %.3f (liquid_bridge %.3f, hysteretic_spring %.3f), cos %.4f\n",
              dx.groups[dx.chosen_group].posterior, dx.candidates[lb].posterior,
              dx.candidates[hs].posterior, dx.similarity[lb][hs]);
}

TEST(DiagnoseNull, NoHiddenEffectEndsInNoEffectNeeded) {
  int no_effect = 0, gate = 0;
  double none_post = 0.0;
  const int trials = 40;
  for (int s = 0; s < trials; ++s) {
    SyntheticSpec spec;
    spec.seed = 500 + s;
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    const Diagnosis& dx = d.value();
    if (dx.verdict == Verdict::kAgrees || dx.verdict == Verdict::kNoneExplains) ++no_effect;
    if (dx.gate_passed) ++gate;
    none_post += dx.posterior_none;
    if (dx.verdict == Verdict::kAgrees) {
      EXPECT_EQ(dx.chosen, -1);
      EXPECT_NE(dx.summary.find("no effect is needed"), std::string::npos);
    }
  }
  std::printf("null: no effect %d/%d (gate passed %d/%d), mean posterior of none %.3f\n", no_effect,
              trials, gate, trials, none_post / trials);
  // The gate alone errs in about alpha = 5 % of datasets; "none" catches most of those.
  EXPECT_GE(no_effect, 38);
  EXPECT_GE(gate, 33);
}

// Missing cells: a condition whose run found no rupture (empty baseline cell) and one the lab did
// not photograph (empty measured cell) are left out of every stage, named in the notes, and the
// diagnosis still names the hidden effect on the cells it has.
TEST(DiagnoseMissingCells, AreLeftOutNamedAndTheRestIsDiagnosed) {
  SyntheticSpec spec;
  spec.hidden = "tool_adhesion";
  spec.hidden_theta = 1.0;
  spec.seed = 901;
  auto syn = MakeSynthetic(spec);
  Dataset& ds = syn.dataset;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ds.baseline[1][3] = nan;       // The baseline run found no rupture here.
  ds.measured_mean[1][7] = nan;  // The lab has no photograph here.
  ds.measured_sd[1][7] = nan;
  ASSERT_TRUE(ds.Validate().ok());
  EXPECT_FALSE(ds.HasCell(1, 3));
  EXPECT_FALSE(ds.HasCell(1, 7));
  auto d = Diagnose(ds);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->cells.size(), 2u * ds.num_conditions() - 2u);
  for (const auto& c : d->cells)
    EXPECT_FALSE(c.output == 1 && (c.condition == 3 || c.condition == 7));
  EXPECT_TRUE(std::isfinite(d->chi2_baseline));
  EXPECT_TRUE(std::isfinite(d->chi2_gls));
  const int k = IndexOf(ds, "tool_adhesion");
  EXPECT_NE(d->verdict, Verdict::kAgrees);
  EXPECT_EQ(d->chosen_group, d->candidates[k].group);
  EXPECT_NEAR(d->candidates[k].theta, 1.0, 0.3);
  for (const auto& b : d->budget) EXPECT_TRUE(std::isfinite(b.residual));
  // An output with no cell left is refused by name.
  for (int c = 0; c < ds.num_conditions(); ++c) ds.baseline[1][c] = nan;
  const Status st = ds.Validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("rupture_mm2: no condition has both"), std::string::npos)
      << st.message();
}

// From the tables: empty cells of the experiment and of the baseline become missing cells with
// a note naming the file and line.
TEST(DiagnoseMissingCells, EmptyTableCellsBecomeMissingCellsWithANote) {
  auto exp = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n,rupture_mm2_mean,rupture_mm2_sd,"
      "rupture_mm2_n\n"
      "350,100,10,1,3,1000,50,3\n350,150,20,1,3,,,\n400,100,12,1,3,1100,50,3\n"
      "400,150,23,1,3,2100,60,3\n",
      "exp.csv");
  auto base = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,11,1050\n350,150,19,1900\n"
      "400,100,12.5,\n400,150,22,2000\n",
      "base.csv");
  ASSERT_TRUE(exp.ok() && base.ok());
  auto ds = LoadBaseline(*exp, *base, {"speed_mm_s", "depth_mm"}, {"draft_N", "rupture_mm2"});
  ASSERT_TRUE(ds.ok()) << ds.status().ToString();
  ASSERT_EQ(ds->num_conditions(), 4);
  int missing = 0;
  for (int o = 0; o < 2; ++o)
    for (int c = 0; c < 4; ++c) missing += ds->HasCell(o, c) ? 0 : 1;
  EXPECT_EQ(missing, 2);
  EXPECT_TRUE(ds->HasCell(0, 1));  // The draft of the condition without a photograph is kept.
  std::string notes;
  for (const auto& n : ds->notes) notes += n + "\n";
  EXPECT_NE(notes.find("rupture_mm2 at speed_mm_s=350 depth_mm=150: no measured value (exp.csv:3)"),
            std::string::npos)
      << notes;
  EXPECT_NE(
      notes.find("rupture_mm2 at speed_mm_s=400 depth_mm=100: no baseline value (base.csv:4)"),
      std::string::npos)
      << notes;
  auto u = ComputeUncertainty(*ds, {});
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  EXPECT_TRUE(std::isnan((*u)[1].se[1]));
  EXPECT_TRUE(std::isfinite((*u)[1].se[0]));
  EXPECT_TRUE(std::isfinite((*u)[1].cv_pooled));
}

// A cell the lab lacks says nothing about the DEM runs: the baseline's and the seed runs' values
// there still measure the DEM's scatter and the bed's offset (seen on a DEM-made session whose
// truth found no rupture at 4 of 15 conditions: the rupture's τ fell from 4.4 % to 0 and its
// shift test fired on a null session).
TEST(DiagnoseMissingCells, TheDemScatterIsEstimatedOnEveryConditionTheRunsCover) {
  const std::string head =
      "speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n,rupture_mm2_mean,rupture_mm2_sd,"
      "rupture_mm2_n\n";
  auto full = io::ParseCsv(head +
                               "350,100,10,1,3,1000,50,3\n350,150,20,1,3,2000,60,3\n"
                               "400,100,12,1,3,1100,50,3\n400,150,23,1,3,2100,60,3\n",
                           "full.csv");
  auto gap = io::ParseCsv(head +
                              "350,100,10,1,3,1000,50,3\n350,150,20,1,3,,,\n"
                              "400,100,12,1,3,1100,50,3\n400,150,23,1,3,2100,60,3\n",
                          "gap.csv");
  auto base = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,11,1050\n350,150,19,1900\n"
      "400,100,12.5,1150\n400,150,22,2000\n",
      "base.csv");
  auto seed = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N,rupture_mm2_mean\n350,100,12,900\n350,150,21,2500\n"
      "400,100,11.5,1200\n400,150,24,2150\n",
      "seed.csv");
  ASSERT_TRUE(full.ok() && gap.ok() && base.ok() && seed.ok());
  const std::vector<std::string> factors{"speed_mm_s", "depth_mm"},
      outputs{"draft_N", "rupture_mm2"};
  std::vector<OutputUncertainty> u[2];
  int k = 0;
  for (const io::CsvTable* exp : {&*full, &*gap}) {
    auto ds = LoadBaseline(*exp, *base, factors, outputs);
    ASSERT_TRUE(ds.ok()) << ds.status().ToString();
    auto g = AlignSimulation(*ds, *exp, *seed, nullptr);
    ASSERT_TRUE(g.ok()) << g.status().ToString();
    ds->baseline_seeds.push_back(*g);
    EXPECT_EQ(ds->HasCell(1, 1), exp == &*full);  // The cell itself stays out of the diagnosis.
    EXPECT_DOUBLE_EQ(ds->baseline[1][1], 1900.0);
    EXPECT_DOUBLE_EQ(ds->baseline_seeds[0][1][1], 2500.0);
    auto uk = ComputeUncertainty(*ds, {});
    ASSERT_TRUE(uk.ok()) << uk.status().ToString();
    u[k++] = *uk;
  }
  EXPECT_EQ(u[1][1].dem_dof, 4);
  EXPECT_EQ(u[1][1].dem_dof, u[0][1].dem_dof);
  EXPECT_DOUBLE_EQ(u[1][1].dem_cv, u[0][1].dem_cv);
  EXPECT_DOUBLE_EQ(u[1][1].bed_cv, u[0][1].bed_cv);
  EXPECT_DOUBLE_EQ(u[1][1].within_dem_cv, u[0][1].within_dem_cv);
}

// A fingerprint's run that found no value of an output at any condition the lab measured it (seen
// on the lengthened bin: liquid bridges found a rupture at 3 of 15 conditions, none of them where
// a truth with bridges and a shank adhesion had one) makes that output all missing in its grid,
// said cell by cell, not an error; the diagnosis goes on with the cells every candidate has.
TEST(DiagnoseMissingCells, AFingerprintWithNoValueWhereTheLabMeasuredLeavesThatOutputOut) {
  const std::string head =
      "speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n,rupture_mm2_mean,rupture_mm2_sd,"
      "rupture_mm2_n\n";
  auto exp = io::ParseCsv(head +
                              "350,100,10,1,3,1000,50,3\n350,150,20,1,3,,,\n"
                              "400,100,12,1,3,,,\n400,150,23,1,3,2100,60,3\n",
                          "exp.csv");
  auto base = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,11,1050\n350,150,19,1900\n"
      "400,100,12.5,1150\n400,150,22,2000\n",
      "base.csv");
  auto fp = io::ParseCsv(
      "speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,13,\n350,150,25,1800\n"
      "400,100,15,1300\n400,150,28,\n",
      "fp.csv");
  ASSERT_TRUE(exp.ok() && base.ok() && fp.ok());
  auto ds = LoadBaseline(*exp, *base, {"speed_mm_s", "depth_mm"}, {"draft_N", "rupture_mm2"});
  ASSERT_TRUE(ds.ok()) << ds.status().ToString();
  std::vector<std::string> notes;
  auto g = AlignSimulation(*ds, *exp, *fp, &notes);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_DOUBLE_EQ((*g)[0][0], 13.0);
  EXPECT_DOUBLE_EQ((*g)[0][3], 28.0);
  EXPECT_TRUE(std::isnan((*g)[1][0]));
  EXPECT_TRUE(std::isnan((*g)[1][3]));
  EXPECT_DOUBLE_EQ((*g)[1][1], 1800.0);  // Where only the lab is empty the run's value is kept.
  std::string all;
  for (const auto& n : notes) all += n + "\n";
  EXPECT_NE(all.find("fp.csv:2: no rupture_mm2 value"), std::string::npos) << all;
  EXPECT_NE(all.find("fp.csv:5: no rupture_mm2 value"), std::string::npos) << all;

  // The diagnosis on such a fingerprint: a hidden tool adhesion, one candidate's rupture gone at
  // every measured cell. Only the draft's cells are scored, and the draft still finds it.
  SyntheticSpec spec;
  spec.hidden = "tool_adhesion";
  spec.hidden_theta = 1.0;
  spec.seed = 902;
  auto syn = MakeSynthetic(spec);
  Dataset& sd = syn.dataset;
  const int lb = IndexOf(sd, "liquid_bridge");
  for (int c = 0; c < sd.num_conditions(); ++c)
    sd.candidates[lb].simulated[1][c] = std::numeric_limits<double>::quiet_NaN();
  auto d = Diagnose(sd);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  ASSERT_GT(d->num_cells, 0);
  for (int i : d->scoring_cells) EXPECT_EQ(d->cells[i].output, 0);
  EXPECT_EQ(d->num_cells, sd.num_conditions());
  EXPECT_FALSE(d->screening);
  EXPECT_EQ(static_cast<int>(d->no_value_cells.size()), sd.num_conditions());
  EXPECT_NE(d->verdict, Verdict::kAgrees);
}

TEST(DiagnoseScreening, CornersAndCentreFindTheLeadersAndListTheRunsToComplete) {
  SyntheticSpec spec;
  spec.hidden = "rate_damping";
  spec.hidden_theta = 0.6;
  spec.seed = 21;
  auto syn = MakeSynthetic(spec);
  Dataset& ds = syn.dataset;
  const std::vector<int> screen = ScreeningConditions(ds.conditions);
  ASSERT_EQ(screen.size(), 5u);
  for (auto& c : ds.candidates)
    for (int cond = 0; cond < ds.num_conditions(); ++cond)
      if (std::find(screen.begin(), screen.end(), cond) == screen.end())
        for (int o = 0; o < 2; ++o) c.simulated[o][cond] = std::nan("");
  auto d = Diagnose(ds);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const Diagnosis& dx = d.value();
  EXPECT_TRUE(dx.screening);
  EXPECT_EQ(dx.num_cells, 10);  // 5 conditions × 2 outputs.
  const int k = ds.CandidateIndex("rate_damping");
  EXPECT_EQ(dx.chosen, k);
  ASSERT_FALSE(dx.leading.empty());
  EXPECT_NE(std::find(dx.leading.begin(), dx.leading.end(), k), dx.leading.end());
  EXPECT_LT(dx.leading.size(), ds.candidates.size());  // Some candidates can be dropped.
  // The runs to complete: the 10 missing conditions of each leading candidate.
  auto runs = io::ParseCsv(FormatNextRunsCsv(ds, dx), "next_runs.csv");
  ASSERT_TRUE(runs.ok());
  EXPECT_EQ(runs.value().num_rows(), 10u * dx.leading.size());
  EXPECT_EQ(runs.value().cell(0, 0), "complete-fingerprint");
  EXPECT_EQ(FormatEffectOverrideJson(ds, dx, "", ""), "");  // Not before the completion.
}

// A fingerprint that ran at every condition but found no rupture at some (issue 18: the CI bin's
// tool_adhesion at 10 MPa found a rupture at 5 of 15 conditions) is not a screening pass: a rerun
// gives the same empty cell, so next_runs.csv asks for none, and the verdict says which cells
// were left out and why. Before, such a table was taken for a screening and its "missing"
// conditions were listed as runs to complete.
TEST(DiagnoseScreening, AFingerprintRunWithoutOneOutputIsNotAScreening) {
  SyntheticSpec spec;
  spec.hidden = "liquid_bridge";
  spec.hidden_theta = 2.0;
  spec.seed = 23;
  auto syn = MakeSynthetic(spec);
  Dataset& ds = syn.dataset;
  const int k = ds.CandidateIndex("tool_adhesion");
  ASSERT_GE(k, 0);
  ASSERT_EQ(ds.outputs[1], "rupture_mm2");
  for (int cond : {0, 3, 5}) ds.candidates[k].simulated[1][cond] = std::nan("");
  auto d = Diagnose(ds);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const Diagnosis& dx = d.value();
  EXPECT_FALSE(dx.screening);
  EXPECT_EQ(dx.num_cells, static_cast<int>(dx.cells.size()) - 3);  // Still left out.
  ASSERT_EQ(dx.no_value_cells.size(), 3u);
  EXPECT_NE(dx.no_value_cells[0].find("tool_adhesion: rupture_mm2 at"), std::string::npos);
  for (const auto& w : dx.statement.warnings) EXPECT_NE(w, "screening");
  auto runs = io::ParseCsv(FormatNextRunsCsv(ds, dx), "next_runs.csv");
  ASSERT_TRUE(runs.ok());
  for (std::size_t i = 0; i < runs.value().num_rows(); ++i)
    EXPECT_NE(runs.value().cell(i, 0), "complete-fingerprint");
  EXPECT_NE(dx.summary.find("Not scored (3 of"), std::string::npos) << dx.summary;
  EXPECT_EQ(dx.summary.find("Screening"), std::string::npos) << dx.summary;
  // Not run at a condition (both outputs empty): still a screening, still completed.
  ds.candidates[k].simulated[0][0] = std::nan("");
  auto d2 = Diagnose(ds);
  ASSERT_TRUE(d2.ok());
  EXPECT_TRUE(d2.value().screening);
  EXPECT_EQ(d2.value().no_value_cells.size(), 2u);
}

TEST(DiagnoseLeaveOneOut, FlagsASingleDominatingCondition) {
  // A null dataset, except that one condition is off by 10 SE in draft, and a candidate whose
  // fingerprint sits almost entirely on that condition.
  SyntheticSpec spec;
  spec.seed = 11;
  spec.candidates = {"rate_damping", "tool_adhesion"};
  auto syn = MakeSynthetic(spec);
  Dataset& ds = syn.dataset;
  const int bad = 4;  // 350 mm/s, 250 mm.
  auto u = ComputeUncertainty(ds);
  ASSERT_TRUE(u.ok());
  ds.measured_mean[0][bad] += 10.0 * u.value()[0].se[bad];
  Candidate spike;
  spike.name = "spike";
  spike.parameter = "strength";
  spike.simulated = ds.baseline;
  spike.simulated[0][bad] += 10.0 * u.value()[0].se[bad];
  for (int c = 0; c < ds.num_conditions(); ++c) spike.simulated[1][c] += 0.02 * u.value()[1].se[c];
  ds.candidates.push_back(spike);
  auto d = Diagnose(ds);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const Diagnosis& dx = d.value();
  ASSERT_EQ(dx.chosen, ds.CandidateIndex("spike"));
  ASSERT_EQ(dx.influential_conditions.size(), 1u);
  EXPECT_EQ(dx.influential_conditions[0], bad);
  for (const auto& l : dx.loo) {
    if (l.condition == bad) {
      EXPECT_EQ(l.winner, "none");
    }
  }
  EXPECT_NE(dx.summary.find("changes the winner"), std::string::npos);
  // The spike predicts the left-out condition no better than "none".
  EXPECT_GE(dx.candidates[dx.chosen].loo_rms, 0.9 * dx.loo_rms_none);
}

TEST(DiagnoseConfirmation, SecantCorrectsANonlinearResponse) {
  // The true response to the effect is θ^1.5 times the fingerprint, so the linear model
  // over-estimates the gain of a rerun at θ̂ < 1, and the secant through the rerun corrects it.
  SyntheticSpec spec;
  spec.seed = 3;
  spec.candidates = {"rate_damping", "tool_adhesion"};
  auto syn = MakeSynthetic(spec);  // A null dataset: measured = baseline + noise.
  Dataset& ds = syn.dataset;
  const int k = ds.CandidateIndex("rate_damping");
  // The reference run at twice the synthetic fingerprint, so that the nonlinearity stands out
  // from the noise.
  for (int o = 0; o < 2; ++o)
    for (int c = 0; c < ds.num_conditions(); ++c)
      ds.candidates[k].simulated[o][c] =
          ds.baseline[o][c] + 2.0 * (ds.candidates[k].simulated[o][c] - ds.baseline[o][c]);
  const double theta_true = 0.5;
  const double gain = std::pow(theta_true, 1.5);  // The truth is baseline + gain·Δ.
  for (int o = 0; o < 2; ++o)
    for (int c = 0; c < ds.num_conditions(); ++c)
      ds.measured_mean[o][c] += gain * (ds.candidates[k].simulated[o][c] - ds.baseline[o][c]);
  auto d0 = Diagnose(ds);
  ASSERT_TRUE(d0.ok());
  const double theta_hat = d0.value().candidates[k].theta;  // ≈ gain = 0.354.
  EXPECT_NEAR(theta_hat, gain, 0.05);
  Confirmation conf;
  conf.candidate = "rate_damping";
  conf.value = theta_hat;
  conf.simulated = ds.baseline;
  const double response = std::pow(theta_hat, 1.5);
  for (int o = 0; o < 2; ++o)
    for (int c = 0; c < ds.num_conditions(); ++c)
      conf.simulated[o][c] += response * (ds.candidates[k].simulated[o][c] - ds.baseline[o][c]);
  ds.confirmation = conf;
  auto d = Diagnose(ds);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const ConfirmationCheck& cc = *d.value().confirmation;
  EXPECT_FALSE(cc.agrees);
  EXPECT_GT(cc.chi2_actual, cc.chi2_predicted);
  EXPECT_TRUE(cc.rerun_recommended);
  // The secant's θ' makes the chord response θ'·(θ̂^1.5/θ̂) equal to the needed gain.
  EXPECT_NEAR(cc.theta_corrected * std::sqrt(theta_hat), gain, 0.03);
  EXPECT_GT(cc.theta_corrected, theta_hat);
  EXPECT_LT(std::abs(cc.theta_corrected - theta_true), std::abs(theta_hat - theta_true));
  std::printf("confirmation: chi2 predicted %.1f actual %.1f; theta %.3f -> %.3f (truth %.3f)\n",
              cc.chi2_predicted, cc.chi2_actual, theta_hat, cc.theta_corrected, theta_true);
  EXPECT_EQ(d.value().summary.find("covers"), std::string::npos) << d.value().summary;
  // A rerun that failed at one condition: the summary says the comparison is partial.
  ds.confirmation->simulated[0][4] = ds.confirmation->simulated[1][4] =
      std::numeric_limits<double>::quiet_NaN();
  auto partial = Diagnose(ds);
  ASSERT_TRUE(partial.ok()) << partial.status().ToString();
  EXPECT_NE(partial.value().summary.find("covers 28 of the 30 scored cells"), std::string::npos)
      << partial.value().summary;
}

TEST(DiagnosePrimitives, BoundaryPValueMatchesMonteCarlo) {
  // Under θ = 0, Δχ² of the clipped fit is a 50:50 mixture of 0 and χ²_1.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 12, trials = 40000;
  std::vector<double> f(n);
  for (int i = 0; i < n; ++i) f[i] = 0.5 + 0.3 * i;
  double F = 0.0;
  for (double v : f) F += v * v;
  int below_05 = 0, below_01 = 0, zero = 0;
  for (int t = 0; t < trials; ++t) {
    double b = 0.0;
    for (int i = 0; i < n; ++i) b += f[i] * normal(rng);
    const double theta = std::max(0.0, b / F);
    const double dchi2 = F * theta * theta;
    const double p = BoundaryPValue(dchi2);
    if (dchi2 == 0.0) ++zero;
    if (p < 0.05) ++below_05;
    if (p < 0.01) ++below_01;
  }
  // Binomial SDs: 0.0025 (50 %), 0.0011 (5 %), 0.0005 (1 %); tolerances of 4 SD.
  EXPECT_NEAR(zero / double(trials), 0.5, 0.01);
  EXPECT_NEAR(below_05 / double(trials), 0.05, 0.0045);
  EXPECT_NEAR(below_01 / double(trials), 0.01, 0.002);
  // The naive χ²_1 p-value would reject only half as often.
  EXPECT_NEAR(stats::ChiSquareUpperTail(2.705543, 1), 0.10, 1e-4);
  EXPECT_NEAR(BoundaryPValue(2.705543), 0.05, 1e-4);
}

// ln BF by brute-force quadrature of ∫ π(θ) L(θ)/L(0) dθ.
double QuadratureLogBf(double a, double s, ThetaPrior prior, double scale) {
  const double hi = prior == ThetaPrior::kUniform ? scale : 12.0 * scale;
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double th = (i + 0.5) * hi / n;
    const double pi =
        prior == ThetaPrior::kUniform
            ? 1.0 / scale
            : 2.0 / (scale * std::sqrt(2.0 * M_PI)) * std::exp(-th * th / (2.0 * scale * scale));
    sum += pi * std::exp((a * a - (th - a) * (th - a)) / (2.0 * s * s)) * hi / n;
  }
  return std::log(sum);
}

TEST(DiagnosePrimitives, BayesFactorMatchesQuadrature) {
  for (auto prior : {ThetaPrior::kHalfNormal, ThetaPrior::kUniform})
    for (double a : {-0.4, 0.0, 0.2, 0.8, 1.5})
      for (double s : {0.1, 0.3, 1.0}) {
        const double exact = LogBayesFactor(a, s, prior, 1.0);
        const double quad = QuadratureLogBf(a, s, prior, 1.0);
        EXPECT_NEAR(exact, quad, 1e-4) << ToString(prior) << " a=" << a << " s=" << s;
      }
  // Far in the tail: ln Φ(−40) ≈ −804.608 (the asymptotic branch), no underflow to −∞.
  EXPECT_NEAR(LogNormalCdf(-40.0), -804.6084420137538, 1e-6);
  EXPECT_NEAR(LogNormalCdf(-19.9), std::log(0.5 * std::erfc(19.9 / std::sqrt(2.0))), 1e-9);
  // An effect with a strongly negative estimate is evidence for "none": BF < 1.
  EXPECT_LT(LogBayesFactor(-3.0, 0.2, ThetaPrior::kHalfNormal, 1.0), std::log(0.05));
  EXPECT_EQ(Aicc(10.0, 0, 20), 10.0);
  EXPECT_NEAR(Aicc(10.0, 1, 20), 10.0 + 2.0 + 4.0 / 18.0, 1e-12);
}

TEST(DiagnoseUncertainty, PooledCvAndDemScatter) {
  Dataset d;
  d.factors = {"x"};
  d.outputs = {"y"};
  for (int c = 0; c < 3; ++c) {
    Condition cond;
    cond.factor_values = {std::to_string(c)};
    cond.label = "x=" + std::to_string(c);
    d.conditions.push_back(cond);
  }
  d.measured_mean = {{100.0, 200.0, 50.0}};
  d.measured_sd = {{2.0, 8.0, 1.0}};  // CVs 2 %, 4 %, 2 %.
  d.measured_n = {{3, 3, 5}};         // dof 2, 2, 4.
  d.baseline = {{100.0, 200.0, 50.0}};
  d.baseline_seeds = {{{102.0, 196.0, 50.0}}};  // CVs of the pairs: √2 %, 2√2 %, 0.
  UncertaintyOptions independent;               // The independent-cell model (no shared offset).
  independent.shared_offset = false;
  auto u = ComputeUncertainty(d, independent);
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  const double cv = std::sqrt((2 * 0.0004 + 2 * 0.0016 + 4 * 0.0004) / 8.0);
  EXPECT_NEAR(u.value()[0].cv_pooled, cv, 1e-12);
  EXPECT_EQ(u.value()[0].cv_dof, 8);
  // Pairs (100, 102), (200, 196), (50, 50): var/mean² = 2/101², 8/198², 0.
  const double dem = std::sqrt((2.0 / (101.0 * 101.0) + 8.0 / (198.0 * 198.0)) / 3.0);
  EXPECT_NEAR(u.value()[0].dem_cv, dem, 1e-12);
  const double se1 = std::hypot(cv * 200.0 / std::sqrt(3.0), dem * 200.0);
  EXPECT_NEAR(u.value()[0].se[1], se1, 1e-12);
  // Without replicates there is no uncertainty, and the error says which output.
  // With the shared offset: the ANOVA over the two runs. e = (−1, +1)/101, (+2, −2)/198, 0;
  // ē = (−1/101 + 2/198)/3 for the baseline, its negative for the seed.
  auto shared = ComputeUncertainty(d);
  ASSERT_TRUE(shared.ok());
  {
    const double e1 = 1.0 / 101.0, e2 = 2.0 / 198.0;
    const double bar = (-e1 + e2) / 3.0;
    const double ms_run = 3.0 * 2.0 * bar * bar;
    const double ms_res =
        (2.0 * (e1 + bar) * (e1 + bar) + 2.0 * (e2 - bar) * (e2 - bar) + 2.0 * bar * bar) / 2.0;
    EXPECT_NEAR(shared.value()[0].within_dem_cv, std::sqrt(ms_res), 1e-12);
    EXPECT_NEAR(shared.value()[0].bed_cv, std::sqrt(std::max(0.0, (ms_run - ms_res) / 3.0)), 1e-12);
    EXPECT_NEAR(shared.value()[0].s_dem[1], std::sqrt(ms_res) * 200.0, 1e-9);
  }
  d.measured_n = {{1, 1, 1}};
  auto bad = ComputeUncertainty(d);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("y: no condition"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::diagnose
