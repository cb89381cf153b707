// Synthetic calibrations with known truth on the analytic model of synthetic_model.h: targets are
// the model's responses at known parameters, so what each method recovers is checked against
// the truth, and the identifiability verdicts against the model's known structure (x_1, x_2
// pinned by repose and compaction energy; x_3, x_4, x_5 only as one combination through the cone
// index).
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/calib/design_calibration.h"
#include "soilbin/calib/identifiability.h"
#include "soilbin/calib/sequential.h"
#include "soilbin/calib/synthetic_model.h"

namespace soilbin::calib {
namespace {

const std::vector<double> kTruth = {0.1, -0.3, 0.2, 0.0, 0.1};

// The analytic model on the free parameters' coded values (fixed ones filled in).
CodedModel AnalyticCoded(const CalibrationProblem& p, bool fourth) {
  return [p, fourth](const Eigen::VectorXd& x) {
    const std::vector<double> full =
        p.FullFromCoded(std::vector<double>(x.data(), x.data() + x.size()));
    std::vector<double> all(5);
    for (int j = 0; j < 5; ++j) all[j] = p.parameters[j].AsFactor().ToCoded(full[j]);
    return SyntheticResponses(all, fourth);
  };
}

TEST(CalibSynthetic, DesignCalibrationHitsTheTargetsAtTheVerificationRun) {
  const CalibrationProblem problem = SyntheticProblem(kTruth);
  SyntheticModel model(problem, false);
  CountingModel counting(&model);
  auto s = RunDesignCalibration(problem, &counting, {});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->design.num_runs(), 28);  // The article's half-fraction face-centred CCD.
  EXPECT_EQ(s->model_runs, 29);
  EXPECT_EQ(counting.evaluations(), 29);
  ASSERT_EQ(s->verified.size(), 3u);
  // A quadratic fit of a smooth non-quadratic model: the verified errors are small but not zero.
  for (double re : s->relative_error_pct) EXPECT_LT(std::abs(re), 3.0);
  // The ANOVA picks the parameters the model is built from.
  EXPECT_EQ(s->influence[0].first, 1);   // Repose: static friction.
  EXPECT_EQ(s->influence[1].first, 0);   // Energy: shear modulus.
  EXPECT_EQ(s->influence[2].first, 0);   // Cone: shear modulus (0.2 x_1) ...
  EXPECT_EQ(s->influence[2].second, 2);  // ... then rolling friction (0.15 x_3).
  // x_1 and x_2 are pinned, so the desirability optimum finds them close to the truth.
  const std::vector<double> coded = problem.FreeCodedFromFull(s->chosen);
  EXPECT_NEAR(coded[0], kTruth[0], 0.1);
  EXPECT_NEAR(coded[1], kTruth[1], 0.1);
}

TEST(CalibSynthetic, SequentialCeresReachesTheCcdErrorWithFewerModelRuns) {
  CalibrationProblem problem = SyntheticProblem(kTruth);
  SyntheticModel model(problem, false);
  auto ccd = RunDesignCalibration(problem, &model, {});
  ASSERT_TRUE(ccd.ok()) << ccd.status().ToString();
  double ccd_error = 0.0;
  for (double re : ccd->relative_error_pct) ccd_error = std::max(ccd_error, std::abs(re));
  // The same target error as the CCD reached at its verification run (or 2 %, whichever is
  // tighter) is the sequential stopping rule.
  problem.tolerance = std::min(0.02, ccd_error / 100.0);
  CountingModel counting(&model);
  SequentialOptions opt;
  opt.max_runs = 28;
  auto seq = RunSequentialCalibration(problem, &counting, opt);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_TRUE(seq->converged) << seq->termination;
  EXPECT_LT(seq->model_runs, ccd->model_runs);
  EXPECT_EQ(counting.evaluations(), seq->model_runs);
  double seq_error = 0.0;
  for (double re : seq->relative_error_pct) seq_error = std::max(seq_error, std::abs(re));
  EXPECT_LE(seq_error, 100.0 * problem.tolerance + 1e-12);
  // Confirmed by a model run, not by the surrogate.
  const auto again = SyntheticResponses(problem.FreeCodedFromFull(seq->chosen), false);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(again[i], seq->responses_at_chosen[i]);
  const std::vector<double> coded = problem.FreeCodedFromFull(seq->chosen);
  EXPECT_NEAR(coded[0], kTruth[0], 0.1);
  EXPECT_NEAR(coded[1], kTruth[1], 0.1);
}

TEST(CalibSynthetic, IdentifiabilityFlagsTheCombinationAndRecoversThePinnedParameters) {
  const CalibrationProblem problem = SyntheticProblem(kTruth);
  SyntheticModel model(problem, false);
  SequentialOptions opt;
  opt.max_runs = 40;
  auto seq = RunSequentialCalibration(problem, &model, opt);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  ASSERT_TRUE(seq->converged);
  auto id = AnalyseIdentifiability(problem, AnalyticCoded(problem, false), seq->chosen);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  ASSERT_EQ(id->verdicts.size(), 5u);
  EXPECT_TRUE(id->verdicts[0].identifiable);
  EXPECT_TRUE(id->verdicts[1].identifiable);
  EXPECT_FALSE(id->verdicts[2].identifiable);
  EXPECT_FALSE(id->verdicts[3].identifiable);
  EXPECT_FALSE(id->verdicts[4].identifiable);
  // Three targets, five parameters: at least two exactly-zero singular values, and the weak
  // directions live in the (x_3, x_4, x_5) subspace.
  EXPECT_LT(id->singular_values(3), 1e-6);
  EXPECT_LT(id->singular_values(4), 1e-6);
  for (int q : id->free_directions) {
    EXPECT_LT(std::abs(id->directions(0, q)), 0.05) << id->DirectionText(q);
    EXPECT_LT(std::abs(id->directions(1, q)), 0.05) << id->DirectionText(q);
  }
  // Pull-off force and surface energy act only through the same term of the cone index: their
  // sensitivity columns are parallel.
  EXPECT_NEAR(id->correlation(3, 4), 1.0, 1e-6);
  // The pinned parameters are recovered within their reported uncertainty (2 sd), and the truth
  // lies inside the set that fits equally well for every parameter.
  ASSERT_GT(id->accepted, 20);
  for (int j = 0; j < 5; ++j) {
    const auto& v = id->verdicts[j];
    const double truth = problem.parameters[j].AsFactor().ToNatural(kTruth[j]);
    if (v.identifiable) {
      EXPECT_NEAR(v.value, truth, 2.0 * v.sd_natural) << v.name;
    }
    EXPECT_LE(v.accepted_min, truth) << v.name;
    EXPECT_GE(v.accepted_max, truth) << v.name;
  }
  // The free parameters' equally-good ranges cover much of their box; the pinned ones' do not.
  // Static friction: repose ± 2·2 % (± 1.1°) over a slope of about 7.1° per coded unit is ± 0.16
  // coded, 16 % of the range, of which the 5–95 % quantiles span about 90 %.
  EXPECT_NEAR(id->verdicts[1].accepted_fraction_of_range, 0.9 * 2 * 0.04 * 27.785 / 7.1 / 2, 0.03);
  EXPECT_LT(id->verdicts[0].accepted_fraction_of_range, 0.1);
  EXPECT_GT(id->verdicts[3].accepted_fraction_of_range, 0.4);
  EXPECT_GT(id->verdicts[4].accepted_fraction_of_range, 0.4);
}

TEST(CalibSynthetic, FixingParametersOrAddingATargetShrinksTheFreeSet) {
  CalibrationProblem problem = SyntheticProblem(kTruth);
  SyntheticModel model(problem, false);
  const std::vector<double> truth_full = problem.FullFromCoded(kTruth);
  auto all = AnalyseIdentifiability(problem, AnalyticCoded(problem, false), truth_full);
  ASSERT_TRUE(all.ok());
  // Fix pull-off force and surface energy at their true values.
  CalibrationProblem fixed = problem;
  for (int j : {3, 4}) {
    fixed.parameters[j].fixed = true;
    fixed.parameters[j].fixed_value = truth_full[j];
  }
  auto some = AnalyseIdentifiability(fixed, AnalyticCoded(fixed, false), truth_full);
  ASSERT_TRUE(some.ok()) << some.status().ToString();
  EXPECT_EQ(all->FreeNames().size(), 3u);
  EXPECT_EQ(some->FreeNames().size(), 0u);  // Rolling friction is now pinned by the cone index.
  EXPECT_TRUE(some->verdicts[2].identifiable);
  EXPECT_LT(some->verdicts[2].accepted_fraction_of_range,
            0.5 * all->verdicts[2].accepted_fraction_of_range);
  // A fourth target that sees pull-off force and surface energy (differently) pins the
  // combination partly: fewer weak directions than with three targets.
  const CalibrationProblem four = SyntheticProblem(kTruth, true);
  auto more = AnalyseIdentifiability(four, AnalyticCoded(four, true), truth_full);
  ASSERT_TRUE(more.ok());
  EXPECT_LT(more->free_directions.size(), all->free_directions.size());
  EXPECT_LT(more->FreeNames().size(), all->FreeNames().size());
}

}  // namespace
}  // namespace soilbin::calib
