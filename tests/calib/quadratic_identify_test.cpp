// Identifiability from a CCD's quadratic response surfaces (identifiability.h, "Curved
// responses"). A curved two-parameter model of known truth stands in for the DEM:
//   y_1 = 3 + 4 a² + b,   y_2 = 2 + 2 a + b   (coded = natural, box [−1, 1]²),
// truth (a, b) = (0.7, −0.3), so the targets are T = (4.66, 3.1). In the box that point is the
// only solution (the second root of the pair, a = −0.2, needs b = 1.5). At the truth
// ∂y_1/∂a = 8a = 5.6 per half range; a plane through the symmetric CCD has slope 0 in a for y_1
// (a² is even) and carries the curvature 4(a² − mean) as residual "scatter". The quadratic
// surfaces hold the curvature: their local slopes at the chosen point are the model's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "soilbin/calib/design_calibration.h"
#include "soilbin/calib/identifiability.h"
#include "soilbin/calib/response_model.h"

namespace soilbin::calib {
namespace {

constexpr double kA = 0.7, kB = -0.3;

std::vector<double> Curved(double a, double b) {
  return {3.0 + 4.0 * a * a + b, 2.0 + 2.0 * a + b};
}

CalibrationProblem CurvedProblem() {
  CalibrationProblem p;
  for (const char* name : {"a", "b"}) {
    Parameter q;
    q.name = name;
    q.low = -1.0;
    q.high = 1.0;
    p.parameters.push_back(q);
  }
  const std::vector<double> t = Curved(kA, kB);
  for (int i = 0; i < 2; ++i) {
    Target q;
    q.name = i == 0 ? "y1" : "y2";
    q.measured = t[i];
    q.sd = 0.05;
    p.targets.push_back(q);
  }
  return p;
}

// The curved model with Gaussian scatter of sd `noise` (deterministic: a seeded stream).
FunctionModel NoisyCurved(double noise, std::mt19937_64* rng) {
  return FunctionModel([noise, rng](const std::vector<double>& x) -> Result<std::vector<double>> {
    std::normal_distribution<double> e(0.0, noise);
    std::vector<double> y = Curved(x[0], x[1]);
    if (noise > 0)
      for (double& v : y) v += e(*rng);
    return y;
  });
}

TEST(CalibQuadraticIdentify, SourceNamesAndTheAutoChoice) {
  for (auto s : {SensitivitySource::kAuto, SensitivitySource::kRegression,
                 SensitivitySource::kSurrogate, SensitivitySource::kQuadratic}) {
    auto back = SensitivitySourceFromString(ToString(s));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, s);
  }
  EXPECT_FALSE(SensitivitySourceFromString("planes").ok());
  using S = SensitivitySource;
  EXPECT_EQ(ResolveSensitivitySource(S::kAuto, true, true), S::kQuadratic);
  EXPECT_EQ(ResolveSensitivitySource(S::kAuto, true, false), S::kQuadratic);
  EXPECT_EQ(ResolveSensitivitySource(S::kAuto, false, true), S::kRegression);
  EXPECT_EQ(ResolveSensitivitySource(S::kAuto, false, false), S::kSurrogate);
  EXPECT_EQ(ResolveSensitivitySource(S::kRegression, true, true), S::kRegression);
  EXPECT_FALSE(MakeSurfaceSensitivity({}, 2).ok());
}

TEST(CalibQuadraticIdentify, LocalSlopesOfTheSurfacesAreRightWherePlanesAreWrong) {
  const CalibrationProblem p = CurvedProblem();
  std::mt19937_64 rng(5);
  FunctionModel model = NoisyCurved(0.0, &rng);
  auto ccd = RunDesignCalibration(p, &model, {});  // Face-centred CCD, 2 centres: 10 runs.
  ASSERT_TRUE(ccd.ok()) << ccd.status().ToString();
  ASSERT_EQ(ccd->design.num_runs(), 10);
  // The noiseless quadratic model is fitted exactly, and the optimum is the truth.
  EXPECT_NEAR(ccd->chosen[0], kA, 1e-3);
  EXPECT_NEAR(ccd->chosen[1], kB, 2e-3);
  auto quad = MakeSurfaceSensitivity(ccd->surfaces, 2);
  ASSERT_TRUE(quad.ok()) << quad.status().ToString();
  for (int i = 0; i < 2; ++i) EXPECT_LT(quad->residual_sd(i), 1e-9);
  // Analytic slopes of the surfaces = the model's: ∂y_1/∂a = 8a, ∂y_1/∂b = 1, ∂y_2 = (2, 1).
  const Eigen::Vector2d x(kA, kB);
  const Eigen::MatrixXd g = quad->Gradient(x);
  EXPECT_NEAR(g(0, 0), 8.0 * kA, 1e-8);
  EXPECT_NEAR(g(0, 1), 1.0, 1e-8);
  EXPECT_NEAR(g(1, 0), 2.0, 1e-8);
  EXPECT_NEAR(g(1, 1), 1.0, 1e-8);

  IdentifiabilityOptions o;
  o.samples = 20000;
  o.model_noise.assign(quad->residual_sd.data(), quad->residual_sd.data() + 2);
  auto id = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return quad->Predict(c); }, ccd->chosen, o);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  // S = gradient / s: the central differences of a quadratic are its derivative.
  EXPECT_NEAR(id->scaled_sensitivity(0, 0), 8.0 * ccd->chosen[0] / 0.05, 1e-4);
  EXPECT_TRUE(id->verdicts[0].identifiable);
  EXPECT_TRUE(id->verdicts[1].identifiable);
  for (int j = 0; j < 2; ++j) {
    const double truth = j == 0 ? kA : kB;
    EXPECT_LT(std::abs(ccd->chosen[j] - truth), 2.0 * id->verdicts[j].sd_natural + 1e-3);
    EXPECT_LE(id->verdicts[j].accepted_q05, truth);
    EXPECT_GE(id->verdicts[j].accepted_q95, truth);
  }

  // Planes through the same 10 runs: the even a² leaves no slope of y_1 in a (5.6 at the truth)
  // and its curvature becomes a residual sd of 4·√(0.24·10/7) = 2.34, so a is reported as an order
  // of magnitude less certain than it is.
  Eigen::MatrixXd xc(10, 2);
  for (int r = 0; r < 10; ++r)
    for (int j = 0; j < 2; ++j) xc(r, j) = ccd->design.runs[r].coded[j];
  auto reg = RegressRuns(xc, ccd->responses);
  ASSERT_TRUE(reg.ok()) << reg.status().ToString();
  EXPECT_NEAR(reg->slope(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(reg->residual_sd(0), 4.0 * std::sqrt(0.4 * 0.6 * 10.0 / 7.0), 1e-9);
  IdentifiabilityOptions op = o;
  op.model_noise.assign(reg->residual_sd.data(), reg->residual_sd.data() + 2);
  auto planes = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return reg->Predict(c); }, ccd->chosen, op);
  ASSERT_TRUE(planes.ok());
  EXPECT_NEAR(planes->scaled_sensitivity(0, 0), 0.0, 1e-9);
  EXPECT_GT(planes->verdicts[0].sd_natural, 10.0 * id->verdicts[0].sd_natural);
  EXPECT_GT(planes->verdicts[0].accepted_fraction_of_range,
            5.0 * id->verdicts[0].accepted_fraction_of_range);
}

TEST(CalibQuadraticIdentify, ScatterOfTheSurfacesEntersTheScales) {
  // The same model with scatter sd 0.05 (as large as the target sd): the surfaces' residual
  // standard error estimates it and widens the scales; the truth stays within 2σ.
  const CalibrationProblem p = CurvedProblem();
  std::mt19937_64 rng(17);
  FunctionModel model = NoisyCurved(0.05, &rng);
  auto ccd = RunDesignCalibration(p, &model, {});
  ASSERT_TRUE(ccd.ok()) << ccd.status().ToString();
  auto quad = MakeSurfaceSensitivity(ccd->surfaces, 2);
  ASSERT_TRUE(quad.ok());
  IdentifiabilityOptions o;
  o.samples = 20000;
  o.model_noise.assign(quad->residual_sd.data(), quad->residual_sd.data() + 2);
  auto id = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return quad->Predict(c); }, ccd->chosen, o);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(quad->residual_sd(i), 0.01);  // Four residual df: a rough but nonzero estimate.
    EXPECT_LT(quad->residual_sd(i), 0.15);
    EXPECT_NEAR(id->target_scale[i], std::hypot(0.05, quad->residual_sd(i)), 1e-12);
  }
  for (int j = 0; j < 2; ++j) {
    const double truth = j == 0 ? kA : kB;
    EXPECT_TRUE(id->verdicts[j].identifiable);
    EXPECT_LT(std::abs(ccd->chosen[j] - truth), 2.0 * id->verdicts[j].sd_natural);
  }
}

TEST(CalibQuadraticIdentify, ASteepLocalSlopeInAWideEquallyGoodSetIsNotPinned) {
  // y = 10 a², target at a = 0.7 with sd 0.1: the slope there (14 per half range) is 140 target
  // sds, so a is pinned locally; but a = −0.7 fits as well, and the set that fits spans 0.7 of
  // the range. The verdict needs both.
  CalibrationProblem p;
  Parameter q;
  q.name = "a";
  q.low = -1.0;
  q.high = 1.0;
  p.parameters.push_back(q);
  Target t;
  t.name = "y";
  t.measured = 10.0 * 0.49;
  t.sd = 0.1;
  p.targets.push_back(t);
  const CodedModel model = [](const Eigen::VectorXd& c) {
    return std::vector<double>{10.0 * c(0) * c(0)};
  };
  IdentifiabilityOptions o;
  o.samples = 20000;
  auto id = AnalyseIdentifiability(p, model, {0.7}, o);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  EXPECT_TRUE(id->verdicts[0].locally_identifiable);
  EXPECT_GT(id->verdicts[0].accepted_fraction_of_range, 0.6);
  EXPECT_FALSE(id->verdicts[0].identifiable);
  // Without samples only the local verdict is available.
  o.samples = 0;
  auto local = AnalyseIdentifiability(p, model, {0.7}, o);
  ASSERT_TRUE(local.ok());
  EXPECT_TRUE(local->verdicts[0].identifiable);
}

}  // namespace
}  // namespace soilbin::calib
