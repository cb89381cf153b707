// The diagnosis on sessions from other packings (issue 18): the shared bed offset and its
// generalised least squares, the gate's false-alarm rate against its nominal level, a shift
// beyond the bed-to-bed scatter caught, a mis-set parameter named as a recalibration, an effect
// outside the candidate list, two effects in two steps, a null session with its detectable
// sizes, and each stage of Diagnose() on its own.
//
// Every dataset here is synthetic (tests/diagnose/synthetic.h): the tables are drawn from the
// stated noise model (a shared offset per bed and output of CV bed_cv, an independent within-run
// CV dem_cv per cell, 3 replicates of 4 % CV), and the "lab" is a DEM run on its own packing,
// never the baseline's bed. They test the arithmetic against that model, not the DEM's noise:
// the DEM-made cases are the benchmark benchmarks/diagnose_e2e/other_packings.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "soilbin/diagnose/diagnosis.h"
#include "synthetic.h"

namespace soilbin::diagnose {
namespace {

using testing::MakeSynthetic;
using testing::SyntheticSpec;

// The noise model of the sessions below: a 6 % bed-to-bed offset, 3 % within-run scatter, four
// extra seeds of the baseline; the lab is another packing.
SyntheticSpec OtherPacking(unsigned seed) {
  SyntheticSpec spec;
  spec.seed = seed;
  spec.bed_cv = 0.06;
  spec.dem_cv = 0.03;
  spec.seed_runs = 4;
  spec.fingerprint_noise = false;
  spec.lab_on_other_packing = true;
  return spec;
}

DiagnosisOptions LabIsDem() {
  DiagnosisOptions o;
  o.uncertainty.reference_is_dem = true;
  o.leave_one_out = false;
  return o;
}

bool Named(const Diagnosis& d, const std::string& name) {
  for (const auto& n : d.statement.named)
    if (n == name) return true;
  return false;
}

// ---- Stages and primitives ---------------------------------------------------------------

TEST(DiagnoseNoiseModel, SharedOffsetAnovaRecoversBothParts) {
  // Many draws of 5 runs × 15 conditions: τ² and σ_w² are unbiased.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double tau = 0.08, within = 0.03;
  double tau2 = 0.0, w2 = 0.0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<std::vector<double>> runs(5, std::vector<double>(15));
    for (auto& r : runs) {
      const double off = tau * normal(rng);
      for (int c = 0; c < 15; ++c) r[c] = (10.0 + c) * (1.0 + off) * (1.0 + within * normal(rng));
    }
    const SharedOffsetEstimate e = EstimateSharedOffset(runs);
    EXPECT_EQ(e.runs, 5);
    EXPECT_EQ(e.conditions, 15);
    tau2 += (e.ms_run - e.ms_res) / 15.0;  // The unclipped estimator.
    w2 += e.ms_res;
  }
  EXPECT_NEAR(tau2 / trials, tau * tau, 0.12 * tau * tau);
  EXPECT_NEAR(w2 / trials, within * within, 0.05 * within * within);
  // No shared part: τ² ≈ 0; a condition missing in one run drops that condition.
  std::vector<std::vector<double>> flat{{1.0, 2.0, 3.0}, {1.0, 2.0, std::nan("")}};
  EXPECT_EQ(EstimateSharedOffset(flat).conditions, 2);
  EXPECT_EQ(EstimateSharedOffset({{1.0, 2.0}}).runs, 0);  // One run: nothing to estimate.
}

TEST(DiagnoseNoiseModel, WhiteningIsTheInverseSquareRootOfTheCovariance) {
  // Two outputs of three cells; V = I + a aᵀ per output. W V W = I column by column.
  const std::vector<double> a{0.5, 1.5, 2.0, 0.3, 0.0, 1.0};
  const std::vector<int> out{0, 0, 0, 1, 1, 1};
  for (int j = 0; j < 6; ++j) {
    std::vector<double> vj(6, 0.0);  // Column j of V.
    for (int i = 0; i < 6; ++i) vj[i] = (i == j) + (out[i] == out[j] ? a[i] * a[j] : 0.0);
    const std::vector<double> wv = Whiten(vj, a, out);
    // W (W V e_j) = e_j.
    const std::vector<double> wwv = Whiten(wv, a, out);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(wwv[i], i == j ? 1.0 : 0.0, 1e-12) << i << " " << j;
  }
  // a = 0: the identity.
  EXPECT_EQ(Whiten({1.0, 2.0}, {0.0, 0.0}, {0, 0}), (std::vector<double>{1.0, 2.0}));
}

TEST(DiagnoseNoiseModel, JointFitKeepsEffectsNonNegativeAndRecalibrationsFree) {
  const std::vector<double> f1{1, 0, 1, 0}, f2{0, 1, 0, 1}, f3{1, 1, 0, 0};
  std::vector<double> r(4);
  for (int i = 0; i < 4; ++i) r[i] = 2.0 * f1[i] - 1.5 * f2[i] + 0.5 * f3[i];
  const JointFit free = FitJointly({f1, f2, f3}, {1, 1, 1}, r);
  EXPECT_NEAR(free.theta[0], 2.0, 1e-12);
  EXPECT_NEAR(free.theta[1], -1.5, 1e-12);
  EXPECT_NEAR(free.theta[2], 0.5, 1e-12);
  EXPECT_NEAR(free.chi2, 0.0, 1e-12);
  // f2 as an effect (θ ≥ 0): held at 0, and the others refitted.
  const JointFit clipped = FitJointly({f1, f2, f3}, {1, 0, 1}, r);
  EXPECT_EQ(clipped.theta[1], 0.0);
  EXPECT_GT(clipped.chi2, 0.0);
  EXPECT_LE(clipped.chi2, [&] {
    double s = 0;
    for (double x : r) s += x * x;
    return s;
  }());
}

// The steps' strengths come with the joint fit's standard errors, √[(XᵀX)⁻¹]_jj: for two
// columns at cosine c, 1/(|f_j| √(1 − c²)) (each strength's error grows as the fingerprints
// become alike), whether or not the active set holds one at 0; one column alone, 1/|f|.
TEST(DiagnoseNoiseModel, JointFitStandardErrorsAreThoseOfTheTwoColumnTheory) {
  const std::vector<double> f1{2, 0, 1, 1}, f2{1, 1, 0, 2}, r{0.3, -0.2, 0.5, 0.1};
  double n1 = 0, n2 = 0, d12 = 0;
  for (int i = 0; i < 4; ++i) {
    n1 += f1[i] * f1[i];
    n2 += f2[i] * f2[i];
    d12 += f1[i] * f2[i];
  }
  const double c = d12 / std::sqrt(n1 * n2);
  for (const std::vector<char>& sg : {std::vector<char>{1, 1}, std::vector<char>{0, 0}}) {
    const JointFit j = FitJointly({f1, f2}, sg, r);
    ASSERT_EQ(j.theta_se.size(), 2u);
    EXPECT_NEAR(j.theta_se[0], 1.0 / std::sqrt(n1 * (1 - c * c)), 1e-12);
    EXPECT_NEAR(j.theta_se[1], 1.0 / std::sqrt(n2 * (1 - c * c)), 1e-12);
  }
  const JointFit one = FitJointly({f1}, {0}, r);
  EXPECT_NEAR(one.theta_se[0], 1.0 / std::sqrt(n1), 1e-12);
  // Identical columns: the joint strengths are not determined.
  const JointFit same = FitJointly({f1, f1}, {1, 1}, r);
  EXPECT_TRUE(std::isinf(same.theta_se[0]));
}

// Noisy fingerprints (errors in variables): each observed column is its true fingerprint plus
// the difference of two DEM runs' errors (its own and the baseline's, variance s² each in SE
// units), and r carries the baseline's error with the opposite sign. The joint moment estimator
// (JointNoise) is consistent where least squares is biased (diluted towards 0, or pulled by the
// shared baseline's noise), and its sandwich errors are the strengths' scatter over many draws,
// so θ ± 1.96 SE covers the truth at about 95 %.
TEST(DiagnoseNoiseModel, JointFitWithNoisyFingerprintsIsConsistentAndItsErrorsAreItsScatter) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 30, draws = 4000;
  const double s2 = 0.3, truth[2] = {1.5, 2.0};
  std::vector<double> t1(n), t2(n);
  for (int i = 0; i < n; ++i) {
    t1[i] = 3.0 + 1.5 * std::sin(0.7 * i);
    t2[i] = 2.5 * std::cos(0.4 * i) + 0.05 * i;
  }
  JointNoise noise;
  noise.v.assign(n, 2.0 * s2);
  noise.noisy = {1, 1};
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, se_sum[2] = {0, 0}, lin_sum[2] = {0, 0};
  int covered = 0, lin_covered = 0;
  for (int k = 0; k < draws; ++k) {
    std::vector<double> f1(n), f2(n), r(n);
    for (int i = 0; i < n; ++i) {
      const double e0 = std::sqrt(s2) * normal(rng);
      f1[i] = t1[i] + std::sqrt(s2) * normal(rng) - e0;
      f2[i] = t2[i] + std::sqrt(s2) * normal(rng) - e0;
      r[i] = truth[0] * t1[i] + truth[1] * t2[i] + std::sqrt(1.0 - s2) * normal(rng) - e0;
    }
    const JointFit j = FitJointly({f1, f2}, {0, 0}, r, noise);
    const JointFit lin = FitJointly({f1, f2}, {0, 0}, r);
    ASSERT_EQ(j.theta.size(), 2u);
    for (int c = 0; c < 2; ++c) {
      sum[c] += j.theta[c];
      sum2[c] += j.theta[c] * j.theta[c];
      se_sum[c] += j.theta_se[c];
      lin_sum[c] += lin.theta[c];
      covered += std::abs(j.theta[c] - truth[c]) <= 1.96 * j.theta_se[c];
      lin_covered += std::abs(lin.theta[c] - truth[c]) <= 1.96 * lin.theta_se[c];
    }
  }
  for (int c = 0; c < 2; ++c) {
    const double mean = sum[c] / draws, sd = std::sqrt(sum2[c] / draws - mean * mean);
    std::printf("θ%d: truth %.2f, mean %.3f (least squares %.3f), SD %.3f, mean SE %.3f\n", c + 1,
                truth[c], mean, lin_sum[c] / draws, sd, se_sum[c] / draws);
    // Consistent, with a small O(1/n) bias: at most half of least squares' on each strength.
    EXPECT_LT(std::abs(mean - truth[c]), 0.5 * std::abs(lin_sum[c] / draws - truth[c])) << c;
    EXPECT_NEAR(se_sum[c] / draws, sd, 0.05 * sd) << c;
  }
  const double rate = covered / (2.0 * draws), lin_rate = lin_covered / (2.0 * draws);
  std::printf("noisy columns: θ ± 1.96 SE covers %.3f (least squares %.3f)\n", rate, lin_rate);
  // Measured: θ₁ 1.504 (least squares 1.472), θ₂ 2.046 (1.699); SE 0.135 and 0.271 against the
  // SDs 0.135 and 0.278 (0.260 without Isserlis' cross term); coverage 0.955 against least
  // squares' 0.481.
  EXPECT_NEAR(rate, 0.95, 0.02);
  EXPECT_LT(lin_rate, 0.8);
  // Exact columns (v = 0) with the noise struct given: the linear fit to the bit.
  JointNoise zero = noise;
  zero.v.assign(n, 0.0);
  const JointFit a = FitJointly({t1, t2}, {0, 0}, t1, zero), b = FitJointly({t1, t2}, {0, 0}, t1);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.theta_se, b.theta_se);
  // A fingerprint within its own noise (XᵀX − S not positive definite): no error is claimed.
  JointNoise loud = noise;
  loud.v.assign(n, 50.0);
  const JointFit lost = FitJointly({t1, t2}, {0, 0}, t1, loud);
  EXPECT_TRUE(std::isinf(lost.theta_se[0]) && std::isinf(lost.theta_se[1]));
  EXPECT_EQ(lost.theta, b.theta);  // The linear fit's strengths.
}

// The strengths' degrees of freedom when the bed's τ is estimated from ν runs: one column f and
// a whitened bed loading b give θ̂ = f·r/|f|² with the bed's share w = (f·b)²/|f|² of its
// variance 1/|f|², so ν_θ = ν/w² (Satterthwaite), the gate's shift-test formula; without a bed
// (or τ known) the normal's.
TEST(DiagnoseNoiseModel, JointFitDegreesOfFreedomAreTheBedsSatterthwaite) {
  const std::vector<double> f{2.0, 1.0, 0.5, 1.5}, b{0.3, 0.4, 0.2, 0.1}, r{1, 0, 1, 0};
  JointNoise noise;
  noise.bed = {b};
  noise.bed_dof = {4.0};
  double ff = 0, fb = 0;
  for (int i = 0; i < 4; ++i) {
    ff += f[i] * f[i];
    fb += f[i] * b[i];
  }
  const double w = fb * fb / ff;
  const JointFit j = FitJointly({f}, {1}, r, noise);
  EXPECT_NEAR(j.theta_dof[0], 4.0 / (w * w), 1e-9 * 4.0 / (w * w));
  EXPECT_NEAR(j.theta_se[0], 1.0 / std::sqrt(ff), 1e-12);
  EXPECT_TRUE(std::isinf(FitJointly({f}, {1}, r).theta_dof[0]));
  noise.bed_dof = {std::numeric_limits<double>::infinity()};
  EXPECT_TRUE(std::isinf(FitJointly({f}, {1}, r, noise).theta_dof[0]));
}

TEST(DiagnoseNoiseModel, NoncentralChiSquareTailMatchesTheNormalForOneDof) {
  // χ²_1(λ) is (Z + √λ)²: P(> x) = Φ(−√x − √λ) + Φ(√λ − √x), in closed form.
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  for (double lambda : {0.0, 0.5, 4.0, 25.0, 100.0})
    for (double x : {0.1, 1.0, 3.84, 10.0, 40.0}) {
      const double exact =
          phi(-std::sqrt(x) - std::sqrt(lambda)) + phi(std::sqrt(lambda) - std::sqrt(x));
      EXPECT_NEAR(NoncentralChiSquareUpperTail(x, 1, lambda), exact, 1e-9)
          << "x " << x << " lambda " << lambda;
    }
  // Its mean is k + λ: at many dof the tail at the mean is near ½ (the skew puts it below).
  const double t = NoncentralChiSquareUpperTail(30.0 + 33.0, 30, 33.0);
  EXPECT_GT(t, 0.40);
  EXPECT_LT(t, 0.50);
}

TEST(DiagnoseNoiseModel, SignedBayesFactorMatchesQuadrature) {
  for (double a : {-1.2, -0.3, 0.0, 0.4, 1.5})
    for (double s : {0.1, 0.5, 1.0}) {
      const int n = 400000;
      const double lo = -12.0, hi = 12.0;
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double th = lo + (i + 0.5) * (hi - lo) / n;
        const double pi = std::exp(-th * th / 2.0) / std::sqrt(2.0 * M_PI);
        sum += pi * std::exp((a * a - (th - a) * (th - a)) / (2.0 * s * s)) * (hi - lo) / n;
      }
      EXPECT_NEAR(LogBayesFactorSigned(a, s, ThetaPrior::kHalfNormal, 1.0), std::log(sum), 1e-4)
          << a << " " << s;
    }
}

TEST(DiagnoseStages, EachStageOnItsOwn) {
  SyntheticSpec spec = OtherPacking(5);
  spec.hidden = "rate_damping";
  spec.hidden_theta = 1.2;
  const auto syn = MakeSynthetic(spec);
  Diagnosis d;
  d.options = LabIsDem();
  // 1. Uncertainty: the bed's τ is estimated and whitening lowers the χ² of a shared offset.
  ASSERT_TRUE(UncertaintyStage(syn.dataset, &d).ok());
  EXPECT_EQ(d.cells.size(), 30u);
  EXPECT_GT(d.uncertainty[0].bed_cv, 0.0);
  EXPECT_EQ(d.uncertainty[0].preparation_source, "reference is DEM");
  EXPECT_LE(d.chi2_gls, d.chi2_baseline + 1e-9);
  EXPECT_EQ(d.shift_t.size(), 2u);
  // 2. Fits: candidates and one shift per output, with detectable sizes.
  ASSERT_TRUE(FitStage(syn.dataset, &d).ok());
  ASSERT_EQ(d.candidates.size(), 4u);
  ASSERT_EQ(d.shifts.size(), 2u);
  for (const auto& s : d.candidates) {
    EXPECT_GT(s.detectable_theta, 0.0) << s.name;
    EXPECT_TRUE(std::isfinite(s.detectable_theta)) << s.name;
  }
  EXPECT_TRUE(d.shifts[0].is_signed);
  // 3. Evidence: one distribution over none, the candidates and the shifts.
  EvidenceStage(&d);
  double total = d.posterior_none;
  for (const auto& s : d.candidates) total += s.posterior;
  for (const auto& s : d.shifts) total += s.posterior;
  EXPECT_NEAR(total, 1.0, 1e-12);
  // 4. Groups: liquid_bridge and hysteretic_spring alike, the others alone.
  GroupStage(syn.dataset, &d);
  EXPECT_EQ(d.candidates[0].group, d.candidates[1].group);
  EXPECT_NE(d.candidates[2].group, d.candidates[3].group);
  // 5. Verdict, structured and in words.
  ASSERT_TRUE(VerdictStage(syn.dataset, &d).ok());
  EXPECT_EQ(d.statement.verdict, d.verdict);
  EXPECT_EQ(d.summary, d.statement.text);
  EXPECT_EQ(d.summary, FormatVerdictText(syn.dataset, d));
  // The same as the whole.
  auto whole = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole.value().summary, d.summary);
}

TEST(DiagnoseStages, WithoutTheSharedOffsetTheGlsIsThePlainChiSquare) {
  const auto syn = MakeSynthetic(OtherPacking(9));
  DiagnosisOptions o = LabIsDem();
  o.uncertainty.shared_offset = false;
  auto d = Diagnose(syn.dataset, o);
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(d.value().chi2_gls, d.value().chi2_baseline, 1e-9);
  EXPECT_EQ(d.value().uncertainty[0].bed_cv, 0.0);
}

// ---- The gate on null sessions from other packings -----------------------------------------

TEST(DiagnoseGate, FalseAlarmRateOnNullSessionsFromOtherPackingsIsNearNominal) {
  const int trials = 600;
  int alarms = 0, alarms_independent = 0, effect_named = 0;
  for (int t = 0; t < trials; ++t) {
    const auto syn = MakeSynthetic(OtherPacking(10000 + t));
    DiagnosisOptions o = LabIsDem();
    auto d = Diagnose(syn.dataset, o);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    if (!d.value().gate_passed) ++alarms;
    if (d.value().verdict == Verdict::kEffect || d.value().verdict == Verdict::kGroup)
      ++effect_named;
    // The model before issue 18 (independent cells, total CV) on the same sessions.
    o.uncertainty.shared_offset = false;
    auto old = Diagnose(syn.dataset, o);
    ASSERT_TRUE(old.ok());
    if (!old.value().gate_passed) ++alarms_independent;
  }
  const double rate = alarms / double(trials);
  std::printf(
      "false alarms on %d null sessions (bed 6 %%, within 3 %%, 4 extra seeds): shared-offset "
      "gate %.3f (nominal 0.05), independent-cell gate %.3f; an effect named in %d\n",
      trials, rate, alarms_independent / double(trials), effect_named);
  // Binomial SD at 5 % over 600: 0.9 %. The τ estimated from 4 seeds is noisy, so allow up to
  // 1.6× nominal; below nominal by Bonferroni is expected.
  EXPECT_LE(rate, 0.08);
  EXPECT_GE(rate, 0.01);
  EXPECT_LE(effect_named, trials / 20);
}

TEST(DiagnoseGate, AShiftLargerThanTheBedToBedScatterIsCaught) {
  // The residual's shared part scatters by √(τ² + τ_lab²) = 8.5 % of the draft (two beds of
  // 6 %); a shift of the lab's draft by 1, 2, 3, 5 and 8 times that. (The lab's own offset is
  // relative to its shifted draft, so the shared part of the residual grows with the shift:
  // at a 68 % shift it is 11.8 %, and t ≈ 5.8.)
  // With 4 extra seeds τ has 4 degrees of freedom and the shift test is a t with about 4: its
  // power is what the seeds allow; with 12 it is the normal's.
  const int trials = 60;
  int caught_at_8[2] = {0, 0}, named_at_8 = 0;
  for (int seeds : {4, 12})
    for (double k : {1.0, 2.0, 3.0, 5.0, 8.0}) {
      int caught = 0, shift_named = 0;
      for (int t = 0; t < trials; ++t) {
        SyntheticSpec spec = OtherPacking(20000 + t);
        spec.seed_runs = seeds;
        spec.lab_draft_shift = k * 0.06 * std::sqrt(2.0);
        const auto syn = MakeSynthetic(spec);
        auto d = Diagnose(syn.dataset, LabIsDem());
        ASSERT_TRUE(d.ok());
        if (!d.value().gate_passed) ++caught;
        if (d.value().verdict == Verdict::kShift ||
            (d.value().verdict == Verdict::kLookAlike && Named(d.value(), "shift:draft_N")))
          ++shift_named;
      }
      std::printf(
          "%d seeds: draft shift %.0f %% (%.0f× the bed-to-bed scatter of the residual): "
          "caught %d/%d, the shift named %d\n",
          seeds, 100.0 * k * 0.06 * std::sqrt(2.0), k, caught, trials, shift_named);
      if (k == 8.0) {
        caught_at_8[seeds == 12] = caught;
        if (seeds == 12) named_at_8 = shift_named;
      }
    }
  EXPECT_GE(caught_at_8[1], 57);
  EXPECT_GE(caught_at_8[0], 48);
  EXPECT_GE(named_at_8, 36);  // The others: look-alike or rate_damping, a near-uniform draft rise.
}

// ---- The cases ---------------------------------------------------------------------------

std::vector<std::string> WithRecalibrations() {
  std::vector<std::string> c = testing::CandidateNames();
  c.push_back("soil_friction");
  c.push_back("tool_friction");
  return c;
}

TEST(DiagnoseCases, MisSetFrictionIsARecalibrationNotAnEffect) {
  const int trials = 30;
  int recal = 0, effect = 0;
  double theta = 0.0;
  std::string example;
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(30000 + t);
    spec.candidates = WithRecalibrations();
    spec.hidden = "soil_friction";  // The friction 30 % above the baseline's.
    spec.hidden_theta = 3.0;
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    const Diagnosis& dx = d.value();
    if (dx.verdict == Verdict::kRecalibration && Named(dx, "soil_friction")) {
      ++recal;
      theta += dx.candidates[syn.dataset.CandidateIndex("soil_friction")].theta;
      if (example.empty()) example = dx.summary;
    }
    if (dx.verdict == Verdict::kEffect || dx.verdict == Verdict::kGroup) ++effect;
  }
  std::printf(
      "friction +30 %%: recalibration named %d/%d (mean theta %.2f of +10 %%), effect "
      "named %d\n  e.g. %s\n",
      recal, trials, recal ? theta / recal : 0.0, effect, example.c_str());
  EXPECT_GE(recal, 24);
  EXPECT_EQ(effect, 0);
  EXPECT_NE(example.find("recalibrate"), std::string::npos);
  EXPECT_NEAR(theta / std::max(recal, 1), 3.0, 0.6);
}

TEST(DiagnoseCases, ARecalibrationThatBreaksTheCalibrationIsMarked) {
  SyntheticSpec spec = OtherPacking(31000);
  spec.candidates = WithRecalibrations();
  spec.hidden = "soil_friction";
  spec.hidden_theta = 3.0;
  auto syn = MakeSynthetic(spec);
  // The repose angle: 31.5° at the calibrated friction, 33.5° at +10 %, target 32 ± 2°: θ ≈ 3
  // gives about 37.5°, beyond the tolerance.
  CalibrationTarget repose{"repose_deg", 32.0, 2.0, 31.5, 33.5};
  syn.dataset.candidates[syn.dataset.CandidateIndex("soil_friction")].calibration = {repose};
  auto d = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d.ok());
  const Diagnosis& dx = d.value();
  ASSERT_EQ(dx.verdict, Verdict::kRecalibration) << dx.summary;
  EXPECT_TRUE(dx.candidates[dx.chosen].breaks_calibration);
  EXPECT_NE(dx.summary.find("break the calibration (repose_deg"), std::string::npos) << dx.summary;
}

TEST(DiagnoseCases, AnEffectOutsideTheListIsSaidToBeMissing) {
  const int trials = 30;
  int misses = 0, confident_effect = 0;
  std::string example;
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(40000 + t);
    spec.candidates = WithRecalibrations();
    spec.hidden = "hardpan";  // Not among the candidates.
    spec.hidden_theta = 2.0;  // +30 % draft at 175 mm.
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok());
    const Diagnosis& dx = d.value();
    if (dx.statement.misses_something) {
      ++misses;
      if (example.empty()) example = dx.summary;
    } else if (dx.verdict == Verdict::kEffect) {
      ++confident_effect;
    }
  }
  std::printf(
      "hardpan (unlisted): 'misses something' %d/%d, an effect named without it %d\n  "
      "e.g. %s\n",
      misses, trials, confident_effect, example.c_str());
  EXPECT_GE(misses, 25);
  EXPECT_NE(example.find("none of the offered candidates explains"), std::string::npos);
  EXPECT_NE(example.find("What is left"), std::string::npos);
}

// An unlisted effect that looks like a listed one on one output (issue 18: on the CI bin a linear
// cohesion was named liquid_bridge 2/2 without a warning). viscous_cohesion raises the draft as
// rate_damping does and the rupture area where rate_damping lowers it: rate_damping wins the
// posterior (the draft carries most of the evidence) and, before the outside-the-list check, was
// named with nothing said in most sessions. Now the outputs' ratio test says that the draft and
// the rupture area ask for different strengths. The same check on rate_damping itself (the true
// effect at the same strength) fires at about its level α.
TEST(DiagnoseCases, AnUnlistedLookAlikeIsNamedWithTheWarning) {
  const int trials = 30;
  int told = 0, warned = 0, silent_effect = 0, false_warnings = 0, true_named = 0;
  int silent_without_check = 0;  // What the diagnosis said before the check: an effect, no more.
  std::string example;
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(45000 + t);
    spec.candidates = WithRecalibrations();
    spec.hidden = "viscous_cohesion";  // Not among the candidates.
    spec.hidden_theta = 3.0;
    auto syn = MakeSynthetic(spec);
    syn.dataset.not_offered = {{"viscous_cohesion", ""}};
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    const Diagnosis& dx = d.value();
    const bool warning = std::find(dx.statement.warnings.begin(), dx.statement.warnings.end(),
                                   "unlisted-look-alike") != dx.statement.warnings.end();
    if (warning) {
      ++warned;
      if (example.empty()) example = dx.summary;
    }
    if ((dx.verdict == Verdict::kEffect || dx.verdict == Verdict::kGroup) &&
        !dx.statement.misses_something)
      ++silent_without_check;
    if (warning || dx.statement.misses_something || dx.verdict == Verdict::kNoneExplains)
      ++told;
    else if (dx.verdict == Verdict::kEffect || dx.verdict == Verdict::kGroup)
      ++silent_effect;

    // The listed effect itself at the same strength: named, and the warning at about α.
    SyntheticSpec truth = OtherPacking(46000 + t);
    truth.candidates = WithRecalibrations();
    truth.hidden = "rate_damping";
    truth.hidden_theta = 3.0;
    auto syn2 = MakeSynthetic(truth);
    auto d2 = Diagnose(syn2.dataset, LabIsDem());
    ASSERT_TRUE(d2.ok());
    if (Named(d2.value(), "rate_damping")) ++true_named;
    const auto& w2 = d2.value().statement.warnings;
    if (std::find(w2.begin(), w2.end(), "unlisted-look-alike") != w2.end()) ++false_warnings;
  }
  std::printf(
      "viscous_cohesion (unlisted) 3: warned %d/%d, told (warning, misses or none-explains) "
      "%d/%d, an effect named silently %d (without the check %d); rate_damping 3 (listed): "
      "named %d/%d, warned %d\n  e.g. %s\n",
      warned, trials, told, trials, silent_effect, silent_without_check, true_named, trials,
      false_warnings, example.c_str());
  EXPECT_GE(silent_without_check, 4);  // The case the check is for.
  // Measured over 200 sessions (45000+, 46000+): warned 121, told 153, named silently 9 (54
  // without the check); the listed rate_damping named 178, warned 10 (0.05 against α = 0.05; 16,
  // 0.08, before the steps went on past a passing misfit left: τ and σ_w come from five runs).
  EXPECT_GE(told, 18);
  EXPECT_LE(silent_effect, 4);
  EXPECT_GE(true_named, 24);
  EXPECT_LE(false_warnings, 5);
  EXPECT_NE(example.find("only as a look-alike"), std::string::npos) << example;
  EXPECT_NE(example.find("viscous_cohesion"), std::string::npos) << example;
}

// Without evidence against the named effect, the catalogue's effects on its pair that were not
// offered are still named: the data cannot tell them apart from it. A value beyond the
// catalogue's range is said (no rerun can be made there); a whole interval beyond it is evidence.
TEST(DiagnoseCases, UnofferedEffectsOnTheSamePairAndTheCatalogueRangeAreSaid) {
  SyntheticSpec spec = OtherPacking(47000);
  spec.candidates = WithRecalibrations();
  spec.hidden = "tool_adhesion";
  spec.hidden_theta = 4.0;
  auto syn = MakeSynthetic(spec);
  const int k = syn.dataset.CandidateIndex("tool_adhesion");
  syn.dataset.candidates[k].pair = "particle-tool";
  syn.dataset.not_offered = {{"linear_cohesion", "particle-particle"},
                             {"tool_cohesion", "particle-tool"}};
  auto d = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d.ok());
  const Diagnosis& dx = d.value();
  ASSERT_TRUE(Named(dx, "tool_adhesion")) << dx.summary;
  const OutsideListCheck& x = dx.statement.outside;
  ASSERT_TRUE(x.checked);
  EXPECT_EQ(x.unoffered_alike, std::vector<std::string>{"tool_cohesion"});  // Its pair only.
  EXPECT_FALSE(x.value_beyond_range);                                       // No range given.
  EXPECT_NE(dx.summary.find("cannot tell tool_adhesion from the catalogue's effects on its pair"),
            std::string::npos)
      << dx.summary;
  // The range: a maximum below θ̂'s value (θ̂ ≈ 4, interval ± ~1): said, and evidence once the
  // whole interval is beyond it.
  const CandidateScore& s = dx.candidates[k];
  syn.dataset.candidates[k].value_max = 0.5 * (s.value + s.value_ci_low);
  auto d2 = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d2.ok());
  EXPECT_TRUE(d2.value().statement.outside.value_beyond_range);
  EXPECT_FALSE(d2.value().statement.outside.interval_beyond_range);
  EXPECT_NE(d2.value().summary.find("no rerun can be made at it"), std::string::npos);
  syn.dataset.candidates[k].value_max = 0.5 * s.value_ci_low;
  auto d3 = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d3.ok());
  EXPECT_TRUE(d3.value().statement.outside.interval_beyond_range);
  EXPECT_TRUE(d3.value().statement.outside.evidence);
  EXPECT_NE(d3.value().summary.find("no tool_adhesion can be that strong"), std::string::npos)
      << d3.value().summary;
}

// The two-sided 95 % critical value of Student's t with ν dof (the normal's 1.96 at ν = ∞).
double TCritical95(double dof) {
  double lo = 0.0, hi = 1.0;
  while (StudentTwoSidedP(hi, dof) > 0.05) hi *= 2.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (StudentTwoSidedP(mid, dof) > 0.05 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// What the last step of a two-effect session shows: were both found, and do its joint 95 %
// intervals (θ ± t_ν·SE, the step's own dof; and θ ± 1.96 SE, τ taken as known) cover the truth.
struct TwoStepTally {
  int both = 0, intervals = 0, covered_t = 0, covered_normal = 0;
  std::string example;
  void Add(const Diagnosis& dx, const std::vector<std::pair<std::string, double>>& truth) {
    std::vector<bool> found(truth.size(), false);
    for (const auto& s : dx.steps)
      for (std::size_t k = 0; k < truth.size(); ++k)
        found[k] = found[k] || s.name == truth[k].first;
    if (dx.steps.size() < 2 || std::find(found.begin(), found.end(), false) != found.end()) return;
    ++both;
    if (example.empty()) example = dx.summary;
    const DiagnosisStep& last = dx.steps.back();
    ASSERT_EQ(last.theta_dof.size(), last.names.size());
    for (std::size_t j = 0; j < last.names.size(); ++j) {
      double value = 0.0;
      for (const auto& [name, theta] : truth)
        if (last.names[j] == name) value = theta;
      const double miss = std::abs(last.theta[j] - value);
      ++intervals;
      // An unbounded interval (the strengths within the fingerprints' noise) counts as a miss.
      const double se = last.theta_se[j];
      if (!std::isfinite(se)) continue;
      if (miss <= TCritical95(last.theta_dof[j]) * se) ++covered_t;
      if (miss <= 1.96 * se) ++covered_normal;
    }
  }
};

TEST(DiagnoseCases, TwoEffectsAreFoundInTwoSteps) {
  const int trials = 30;
  TwoStepTally tally;
  const std::vector<std::pair<std::string, double>> truth{{"tool_adhesion", 4.0},
                                                          {"rate_damping", 3.0}};
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(50000 + t);
    spec.candidates = WithRecalibrations();
    spec.hidden = truth[0].first;
    spec.hidden_theta = truth[0].second;
    spec.hidden_more = {truth[1]};
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok());
    tally.Add(d.value(), truth);
  }
  std::printf(
      "tool_adhesion 4 + rate_damping 3: both found in steps %d/%d; the last step's 95 %% "
      "intervals cover the truth %d/%d with the bed's dof (%d/%d with the normal's 1.96)\n"
      "  e.g. %s\n",
      tally.both, trials, tally.covered_t, tally.intervals, tally.covered_normal, tally.intervals,
      tally.example.c_str());
  // Measured: 28/30 found; the intervals cover the truth 48/60 with 1.96 SE (τ taken as known;
  // it has 4 dof here) and more with t_ν. What stays below the nominal 95 % is a spurious further
  // step (a shift) that pulls the others. The bounds are floors against a gross error.
  EXPECT_GE(tally.both, 24);
  EXPECT_GE(tally.covered_normal, 0.7 * tally.intervals);
  EXPECT_NE(tally.example.find("step 2"), std::string::npos);
  EXPECT_NE(tally.example.find(" dof)"), std::string::npos) << tally.example;
}

// The same two effects when the fingerprints carry their own DEM noise (each fingerprint run
// scatters like a run on another seed, ρ = 0): the steps' joint strengths come from the
// errors-in-variables estimator and its sandwich errors (FitJointly with JointNoise). The linear
// joint fit on those fingerprints (ρ = 1 on the same sessions) is diluted towards 0 and its
// errors leave out the fingerprints' noise, so its intervals miss the truth far more often.
TEST(DiagnoseCases, TwoEffectsWithNoisyFingerprintsHaveJointErrorsThatCarryTheirNoise) {
  const int trials = 30;
  TwoStepTally corrected, linear;
  const std::vector<std::pair<std::string, double>> truth{{"liquid_bridge", 1.5},
                                                          {"rate_damping", 1.5}};
  DiagnosisOptions rho0 = LabIsDem();
  rho0.fingerprint_correlation = 0.0;
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(52000 + t);
    // Without hysteretic_spring, liquid_bridge's look-alike (the steps would name either).
    spec.candidates = {"liquid_bridge", "rate_damping", "tool_adhesion", "soil_friction",
                       "tool_friction"};
    spec.fingerprint_noise = true;
    spec.dem_cv = 0.01;  // Fingerprints well above their noise: where ρ = 0 is meant for.
    spec.hidden = truth[0].first;
    spec.hidden_theta = truth[0].second;
    spec.hidden_more = {truth[1]};
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, rho0);
    ASSERT_TRUE(d.ok());
    corrected.Add(d.value(), truth);
    auto dl = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(dl.ok());
    linear.Add(dl.value(), truth);
  }
  std::printf(
      "noisy fingerprints, liquid_bridge 1.5 + rate_damping 1.5: errors-in-variables found %d/%d, "
      "intervals cover %d/%d (t) %d/%d (1.96); linear found %d/%d, cover %d/%d (t) %d/%d (1.96)\n"
      "  e.g. %s\n",
      corrected.both, trials, corrected.covered_t, corrected.intervals, corrected.covered_normal,
      corrected.intervals, linear.both, trials, linear.covered_t, linear.intervals,
      linear.covered_normal, linear.intervals, corrected.example.c_str());
  EXPECT_GE(corrected.both, 20);
  ASSERT_GT(corrected.intervals, 0);
  ASSERT_GT(linear.intervals, 0);
  const double rate = static_cast<double>(corrected.covered_t) / corrected.intervals;
  const double rate_linear = static_cast<double>(linear.covered_t) / linear.intervals;
  // Measured (seeds 52000+): found 26/30 both ways; the intervals cover 49/58 (0.84) against
  // the linear fit's 27/58 (0.47), whose strengths are diluted towards 0.
  EXPECT_GE(rate, 0.75);
  EXPECT_GE(rate, rate_linear + 0.2);
}

// The second step when the misfit left after the first passes the omnibus test (issue 18's DEM
// case: liquid bridges with a mis-set friction left χ² 14 over 28 dof, p 0.99, after the bridges,
// and the friction removed 8.2 of it at p 0.004). The omnibus test over N − 1 dof misses a
// remainder along one fingerprint; the step's own test (α/tried) sees it. Before, the steps
// stopped at a passing misfit left, so the second explanation was never found in such a session.
TEST(DiagnoseCases, ASecondExplanationIsFoundWhenTheMisfitLeftPassesTheOmnibus) {
  const int trials = 30;
  int both = 0, beyond_omnibus = 0, spurious = 0;
  std::string example;
  for (int t = 0; t < trials; ++t) {
    SyntheticSpec spec = OtherPacking(55000 + t);
    spec.candidates = WithRecalibrations();
    spec.hidden = "liquid_bridge";
    spec.hidden_theta = 2.0;
    spec.hidden_more = {{"soil_friction", -1.5}};  // The friction 15 % below the baseline's.
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok());
    const Diagnosis& dx = d.value();
    const auto bridge = [](const std::string& n) {
      return n == "liquid_bridge" || n == "hysteretic_spring";  // Look-alikes on these outputs.
    };
    if (dx.steps.size() >= 2 &&
        ((bridge(dx.steps[0].name) && dx.steps[1].name == "soil_friction") ||
         (dx.steps[0].name == "soil_friction" && bridge(dx.steps[1].name)))) {
      ++both;
      if (dx.steps[0].p_left > 0.05) {  // The old rule would have stopped here.
        ++beyond_omnibus;
        if (example.empty()) example = dx.summary;
      }
    }
    // The null of the second step: liquid bridges alone, a second step is spurious.
    SyntheticSpec one = OtherPacking(56000 + t);
    one.candidates = WithRecalibrations();
    one.hidden = "liquid_bridge";
    one.hidden_theta = 2.0;
    auto d1 = Diagnose(MakeSynthetic(one).dataset, LabIsDem());
    ASSERT_TRUE(d1.ok());
    if (d1.value().steps.size() >= 2) ++spurious;
  }
  std::printf(
      "liquid_bridge 2 + soil_friction -1.5: both in steps %d/%d, %d of them after a misfit left "
      "that passed the omnibus; liquid_bridge 2 alone: a second step in %d/%d\n  e.g. %s\n",
      both, trials, beyond_omnibus, spurious, trials, example.c_str());
  // Measured over 200 sessions (55000+, 56000+): both in steps 196 (159 with the old rule), 37 of
  // them after a passing misfit left (0 with the old rule, by construction); liquid bridges alone:
  // a second step in 18 (0.09 against α = 0.05; 5 with the old rule): the price of the rule, τ
  // and σ_w being estimated from five runs and taken as known.
  EXPECT_GE(beyond_omnibus, 2);
  EXPECT_GE(both, 25);
  EXPECT_LE(spurious, 6);
  EXPECT_NE(example.find("step 2: "), std::string::npos) << example;
}

TEST(DiagnoseCases, NullSessionAgreesAndStatesWhatItCouldNotSee) {
  SyntheticSpec spec = OtherPacking(60001);
  spec.candidates = WithRecalibrations();
  const auto syn = MakeSynthetic(spec);
  auto d = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d.ok());
  const Diagnosis& dx = d.value();
  ASSERT_EQ(dx.verdict, Verdict::kAgrees) << dx.summary;
  EXPECT_NE(dx.summary.find("cannot be told from the model's own scatter"), std::string::npos);
  for (const auto& s : dx.candidates) {
    std::printf("null: %s detectable θ %.3f (draft %+.1f %%, rupture %+.1f %%)\n", s.name.c_str(),
                s.detectable_theta, s.detectable_change_pct[0], s.detectable_change_pct[1]);
    EXPECT_TRUE(std::isfinite(s.detectable_theta));
    EXPECT_NE(dx.summary.find(s.name + " "), std::string::npos);
  }
  // The detectable size is the gate's (AnEffectAtItsDetectableSizeMakesTheGateFireWithThePower).
  const double shift_det = dx.shifts[0].detectable_theta * 10.0;
  std::printf("null: a common draft shift detectable from %.1f %%\n", shift_det);
  EXPECT_GT(shift_det, 6.0);  // Never below the bed-to-bed scatter it has to beat.
}

// The detectable size is what the verdict promises: "effects smaller than these cannot be told
// from the model's own scatter here (found at the gate's level with 80 % probability)". The
// diagnosis only goes on when the gate fires, so an effect hidden at θ_det must make the gate fire
// in about 80 % of the sessions (not only the candidate's own one-sided test, whose size is
// 2.49/|Wf|: the omnibus χ² over all N cells at α/(1 + O) needs a noncentrality several times
// larger, the detectable θ about 2.3 times larger on this grid), and the effect raises the SEs
// that are relative to the measured means (the session's, not the null's).
TEST(DiagnoseCases, AnEffectAtItsDetectableSizeMakesTheGateFireWithThePower) {
  SyntheticSpec null_spec = OtherPacking(61001);
  const auto null_syn = MakeSynthetic(null_spec);
  auto null_d = Diagnose(null_syn.dataset, LabIsDem());
  ASSERT_TRUE(null_d.ok());
  const int trials = 200;
  for (const char* name : {"liquid_bridge", "tool_adhesion", "rate_damping"}) {
    double theta_det = 0.0;
    for (const auto& s : null_d.value().candidates)
      if (s.name == name) theta_det = s.detectable_theta;
    ASSERT_GT(theta_det, 0.0) << name;
    ASSERT_TRUE(std::isfinite(theta_det)) << name;
    int fired = 0;
    for (int t = 0; t < trials; ++t) {
      SyntheticSpec spec = OtherPacking(62000 + t);
      spec.hidden = name;
      spec.hidden_theta = theta_det;
      const auto syn = MakeSynthetic(spec);
      auto d = Diagnose(syn.dataset, LabIsDem());
      ASSERT_TRUE(d.ok());
      if (!d.value().gate_passed) ++fired;
    }
    const double power = fired / double(trials);
    std::printf("%s hidden at its detectable θ %.3f: the gate fires in %d/%d (promised %.0f %%)\n",
                name, theta_det, fired, trials, 100.0 * LabIsDem().detect_power);
    // Binomial SD at 80 % over 200: 2.8 %; the SEs and τ are estimated per session, and the
    // gate's power is taken as the largest of its tests' (a lower bound of the union's: for a
    // near-uniform fingerprint the shift test adds to the omnibus), so a wider band: measured
    // 0.705, 0.935, 0.80 for these three (the candidate's own test's size gave 0.11, 0.18, 0.165).
    EXPECT_GE(power, 0.65) << name;
    EXPECT_LE(power, 0.97) << name;
  }
}

// A fingerprint that is one DEM run owes part of its norm to that run's own scatter (with
// --fingerprint-correlation 0 the diagnosis knows how much): its detectable size comes from the
// signal's part, and a "fingerprint" that is only scatter (a seed run offered as a candidate)
// has none: the verdict says it could not be seen at any strength instead of a small θ.
// A relative shift, or an effect, whose change grows the SEs with it (the replicate scatter and
// the lab's preparation offset are relative) has a gate power that levels off: with a large bed
// offset it never reaches the target, and the detectable size is "not at any size", not the
// search's cap. (Seen on issue 18's lengthened bin: the rupture area with τ = 22 % on 4 dof was
// said to need a common shift of ±4.8·10¹³ %.)
TEST(DiagnoseCases, ADetectableSizeIsNeverTheSearchCap) {
  int saturated = 0, finite = 0;
  std::string example;
  for (int t = 0; t < 10; ++t) {
    SyntheticSpec spec = OtherPacking(56000 + t);
    spec.bed_cv = 0.3;
    spec.dem_cv = 0.25;
    const auto syn = MakeSynthetic(spec);
    auto d = Diagnose(syn.dataset, LabIsDem());
    ASSERT_TRUE(d.ok());
    const Diagnosis& dx = d.value();
    std::vector<const CandidateScore*> all;
    for (const auto& c : dx.candidates) all.push_back(&c);
    for (const auto& c : dx.shifts) all.push_back(&c);
    for (const CandidateScore* c : all) {
      if (std::isfinite(c->detectable_theta)) {
        ++finite;
        for (double x : c->detectable_change_pct) EXPECT_LT(std::abs(x), 1e6) << c->name;
      } else if (c->detectable_saturated) {
        ++saturated;
        for (double x : c->detectable_change_pct) EXPECT_TRUE(std::isnan(x)) << c->name;
      }
    }
    if (example.empty() && dx.summary.find("not at any size") != std::string::npos)
      example = dx.summary;
  }
  std::printf("detectable sizes: %d finite, %d levelling off below the power\n  e.g. %s\n", finite,
              saturated, example.c_str());
  // Measured: 18 finite (the largest +16,000 %, real crossings), 42 levelling off; the search's
  // cap, which the old code returned, is 10¹² / |Wf|, changes of 10¹⁰ % and more.
  EXPECT_GT(saturated, 0);
  EXPECT_GT(finite, 0);
  EXPECT_FALSE(example.empty());
}

TEST(DiagnoseCases, ANoisyFingerprintIsNotCalledDetectableByItsNoise) {
  SyntheticSpec spec = OtherPacking(63001);
  spec.fingerprint_noise = true;
  auto syn = MakeSynthetic(spec);
  // The last candidate's table replaced by the baseline's seed run on the same bed: no effect.
  Dataset& ds = syn.dataset;
  ASSERT_FALSE(ds.baseline_seeds.empty());
  Grid pure_noise = ds.baseline;
  for (int o = 0; o < ds.num_outputs(); ++o)
    for (int c = 0; c < ds.num_conditions(); ++c)
      pure_noise[o][c] *= 1.0 + 0.03 * std::sin(7.0 * c + 3.0 * o);  // 3 % scatter, no effect.
  ds.candidates.back().simulated = pure_noise;
  DiagnosisOptions exact = LabIsDem(), noisy = LabIsDem();
  noisy.fingerprint_correlation = 0.0;
  auto de = Diagnose(ds, exact), dn = Diagnose(ds, noisy);
  ASSERT_TRUE(de.ok() && dn.ok());
  for (std::size_t k = 0; k < ds.candidates.size(); ++k) {
    const CandidateScore& a = de.value().candidates[k];
    const CandidateScore& b = dn.value().candidates[k];
    std::printf("%s: detectable θ %.3f as exact, %.3f as one noisy run (|f| %.2f, noise %.2f)\n",
                a.name.c_str(), a.detectable_theta, b.detectable_theta, a.fingerprint_norm,
                b.fingerprint_noise_norm);
    EXPECT_GE(b.detectable_theta, a.detectable_theta) << a.name;
  }
  const CandidateScore& fake = dn.value().candidates.back();
  EXPECT_TRUE(std::isinf(fake.detectable_theta)) << fake.detectable_theta;
  EXPECT_TRUE(std::isfinite(de.value().candidates.back().detectable_theta));
  if (dn.value().verdict == Verdict::kAgrees) {
    EXPECT_NE(dn.value().summary.find("within its own DEM scatter"), std::string::npos)
        << dn.value().summary;
  }
}

TEST(DiagnoseCases, TheResolutionLineSaysWhenTheModelIsNotResolved) {
  SyntheticSpec spec = OtherPacking(61000);
  spec.hidden = "tool_adhesion";
  spec.hidden_theta = 5.0;
  auto syn = MakeSynthetic(spec);
  // A second resolution that moves the draft by 20 %: as much as the residual.
  Grid res = syn.dataset.baseline;
  for (double& x : res[0]) x *= 0.8;
  syn.dataset.baseline_resolution = res;
  syn.dataset.resolution_label = "8 mm particles";
  auto d = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d.value().statement.resolution_limited);
  EXPECT_NEAR(d.value().budget[0].resolution, 0.2, 1e-9);
  EXPECT_NE(d.value().summary.find("not resolved enough"), std::string::npos);
  // Within 1 %: resolved.
  for (double& x : res[0]) x = x / 0.8 * 1.01;
  syn.dataset.baseline_resolution = res;
  auto fine = Diagnose(syn.dataset, LabIsDem());
  ASSERT_TRUE(fine.ok());
  EXPECT_FALSE(fine.value().statement.resolution_limited);
}

}  // namespace
}  // namespace soilbin::diagnose
