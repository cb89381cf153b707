// Noise-aware identifiability (identifiability.h, "Noisy models"): least-squares planes through
// the model runs, and their scatter in the target scales. A noisy two-parameter model stands in
// for the DEM: y = 30 + 8 x_1 + 0.2 x_2 + ε, ε ~ N(0, 1), measured to sd 0.2 — x_1 moves the
// target by 8 scatters over half its range, x_2 by a fifth of one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "soilbin/calib/identifiability.h"
#include "soilbin/calib/surrogate.h"

namespace soilbin::calib {
namespace {

CalibrationProblem NoisyProblem() {
  CalibrationProblem p;
  for (const char* name : {"a", "b"}) {
    Parameter q;
    q.name = name;
    q.low = -1.0;
    q.high = 1.0;
    p.parameters.push_back(q);
  }
  Target t;
  t.name = "y";
  t.measured = 30.0 + 8.0 * 0.25 + 0.2 * (-0.4);
  t.sd = 0.2;
  p.targets.push_back(t);
  return p;
}

// n runs: half spread over the box, half clustered within 0.05 of the solution (0.25, −0.4), as
// a sequential calibration places them.
void NoisyRuns(int n, double noise, Eigen::MatrixXd* x, Eigen::MatrixXd* y) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> e(0.0, noise);
  x->resize(n, 2);
  y->resize(n, 1);
  for (int r = 0; r < n; ++r) {
    const bool near = r >= n / 2;
    (*x)(r, 0) = near ? 0.25 + 0.05 * u(rng) : u(rng);
    (*x)(r, 1) = near ? -0.4 + 0.05 * u(rng) : u(rng);
    (*y)(r, 0) = 30.0 + 8.0 * (*x)(r, 0) + 0.2 * (*x)(r, 1) + e(rng);
  }
}

TEST(CalibRegression, PlanesRecoverSlopesAndTheScatter) {
  Eigen::MatrixXd x, y;
  NoisyRuns(40, 0.0, &x, &y);
  auto exact = RegressRuns(x, y);
  ASSERT_TRUE(exact.ok()) << exact.status().ToString();
  EXPECT_NEAR(exact->slope(0, 0), 8.0, 1e-10);
  EXPECT_NEAR(exact->slope(0, 1), 0.2, 1e-10);
  EXPECT_NEAR(exact->intercept(0), 30.0, 1e-10);
  EXPECT_LT(exact->residual_sd(0), 1e-10);
  EXPECT_EQ(exact->dof, 37);
  NoisyRuns(40, 1.0, &x, &y);
  auto noisy = RegressRuns(x, y);
  ASSERT_TRUE(noisy.ok());
  // σ estimated from 37 df: within ±35 % of 1 (5 standard errors of an sd estimate).
  EXPECT_NEAR(noisy->residual_sd(0), 1.0, 0.35);
  for (int j = 0; j < 2; ++j)
    EXPECT_NEAR(noisy->slope(0, j), j == 0 ? 8.0 : 0.2, 4.0 * noisy->slope_se(0, j));
  // Too few runs for two residual degrees of freedom, and a degenerate set, are refused.
  EXPECT_FALSE(RegressRuns(x.topRows(4), y.topRows(4)).ok());
  Eigen::MatrixXd line(6, 2);
  for (int r = 0; r < 6; ++r) line.row(r) << 0.1 * r, 0.2 * r;
  EXPECT_FALSE(RegressRuns(line, y.topRows(6)).ok());
}

TEST(CalibRegression, ScatterWidensTheScalesAndLeavesTheWeakParameterFree) {
  const CalibrationProblem p = NoisyProblem();
  Eigen::MatrixXd x, y;
  NoisyRuns(12, 1.0, &x, &y);
  const std::vector<double> solution = {0.25, -0.4};
  // The interpolant's derivatives read the scatter of the clustered runs as slope: its
  // sensitivities are wildly off the model's (8, 0.2) per half range.
  auto sur = MultiSurrogate::Fit(x, y);
  ASSERT_TRUE(sur.ok());
  IdentifiabilityOptions o;
  o.samples = 0;
  auto interp = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return sur->Predict(c); }, solution, o);
  ASSERT_TRUE(interp.ok());
  const double off = std::abs(interp->scaled_sensitivity(0, 1) * 0.2 - 0.2);
  std::printf("interpolant: dy/db = %.2f (model 0.2)\n", interp->scaled_sensitivity(0, 1) * 0.2);
  EXPECT_GT(off, 1.0) << "the clustered runs should mislead the interpolant";
  // The planes with the scatter: a pinned, b free, and the scale is √(0.2² + σ²).
  auto reg = RegressRuns(x, y);
  ASSERT_TRUE(reg.ok());
  o.model_noise = {reg->residual_sd(0)};
  o.samples = 20000;
  auto id = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return reg->Predict(c); }, solution, o);
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  EXPECT_NEAR(id->target_scale[0], std::hypot(0.2, reg->residual_sd(0)), 1e-12);
  EXPECT_TRUE(id->verdicts[0].identifiable);
  EXPECT_FALSE(id->verdicts[1].identifiable);
  // One target: the posterior of a is C_aa = (1 + S_b²) / (1 + S_a² + S_b²) in closed form, with
  // S_j = b_j / s' (half range 1 here).
  const double sa = reg->slope(0, 0) / id->target_scale[0];
  const double sb = reg->slope(0, 1) / id->target_scale[0];
  EXPECT_NEAR(id->scaled_sensitivity(0, 0), sa, 1e-9);
  EXPECT_NEAR(id->verdicts[0].sd_natural, std::sqrt((1 + sb * sb) / (1 + sa * sa + sb * sb)), 1e-9);
  EXPECT_GT(id->verdicts[1].accepted_fraction_of_range, 0.8);
  // Without the scatter the same planes claim a precision the runs do not have: a narrower set
  // of equally good a and a larger sensitivity.
  o.model_noise.clear();
  auto naive = AnalyseIdentifiability(
      p, [&](const Eigen::VectorXd& c) { return reg->Predict(c); }, solution, o);
  ASSERT_TRUE(naive.ok());
  EXPECT_LT(naive->verdicts[0].accepted_fraction_of_range,
            id->verdicts[0].accepted_fraction_of_range);
  EXPECT_GT(naive->scaled_sensitivity(0, 0), 2.0 * id->scaled_sensitivity(0, 0));
  // One noise value per target, finite and non-negative.
  o.model_noise = {1.0, 2.0};
  EXPECT_FALSE(AnalyseIdentifiability(
                   p, [&](const Eigen::VectorXd& c) { return reg->Predict(c); }, solution, o)
                   .ok());
}

}  // namespace
}  // namespace soilbin::calib
