#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soilbin/signal/resample.h"
#include "soilbin/signal/tare.h"
#include "test_util.h"

namespace soilbin::signal {
namespace {

TEST(ResampleTest, SamplesOnTheGridPassThroughUnchanged) {
  std::vector<double> t, v;
  for (int i = 0; i < 50; ++i) {
    t.push_back(2.0 + 0.01 * i);
    v.push_back(std::sin(i));
  }
  const auto r = Resample(t, v, ResampleOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method_used, ResampleMethod::kNone);
  EXPECT_EQ(r->values, v);
  EXPECT_DOUBLE_EQ(r->start_s, 2.0);
}

TEST(ResampleTest, LinearIsExactForALineOnIrregularSteps) {
  std::vector<double> t = {0.0, 0.013, 0.02, 0.041, 0.05, 0.07, 0.1};
  std::vector<double> v;
  for (double x : t) v.push_back(3.0 + 20.0 * x);
  const auto r = Resample(t, v, ResampleOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method_used, ResampleMethod::kLinear);
  ASSERT_EQ(r->size(), 11u);
  for (std::size_t k = 0; k < r->size(); ++k)
    EXPECT_NEAR(r->values[k], 3.0 + 20.0 * r->TimeAt(k), 1e-12);
}

TEST(ResampleTest, CellAverageOfAFineSineMatchesTheAnalyticMean) {
  // 10 kHz samples of sin(2 pi 7 t); each 100 Hz cell averages
  // (1/h) int sin = (cos(w a) - cos(w b)) / (w h) over [t_k - h/2, t_k + h/2].
  const double w = 2.0 * std::numbers::pi * 7.0, h = 0.01;
  std::vector<double> t, v;
  for (int i = 0; i <= 10000; ++i) {
    t.push_back(1e-4 * i);
    v.push_back(std::sin(w * t.back()));
  }
  const auto r = Resample(t, v, ResampleOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method_used, ResampleMethod::kCellAverage);
  for (std::size_t k = 1; k + 1 < r->size(); ++k) {
    const double a = r->TimeAt(k) - h / 2, b = r->TimeAt(k) + h / 2;
    EXPECT_NEAR(r->values[k], (std::cos(w * a) - std::cos(w * b)) / (w * h), 2e-5) << k;
  }
}

TEST(ResampleTest, RejectsNonIncreasingTimeAndBadRates) {
  const std::vector<double> t = {0.0, 0.02, 0.01}, v = {1, 2, 3};
  const auto r = Resample(t, v, ResampleOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("time[2] = 0.01 s does not exceed time[1]"),
            std::string::npos)
      << r.status().ToString();
  ResampleOptions bad;
  bad.rate_hz = 0.0;
  EXPECT_EQ(Resample({}, {}, bad).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ResampleMethodFromString(ToString(ResampleMethod::kCellAverage)),
            ResampleMethod::kCellAverage);
}

TEST(TareTest, SegmentMeanAndZeroRecording) {
  std::vector<double> t, f;
  for (int i = 0; i < 300; ++i) {
    t.push_back(10.0 + 0.01 * i);
    f.push_back(i < 100 ? 12.5 + ((i % 2) ? 0.1 : -0.1) : 80.0);
  }
  const auto tare = ComputeTare(t, f, TareOptions{});
  ASSERT_TRUE(tare.ok()) << tare.status().ToString();
  EXPECT_EQ(tare->samples, 51u);  // 0.00 .. 0.50 s inclusive.
  EXPECT_NEAR(tare->offset, 12.5 - 0.1 / 51.0, 1e-9);
  EXPECT_EQ(tare->source, TareSource::kSegment);
  const auto tared = ApplyTare(f, *tare);
  EXPECT_NEAR(tared[299], 80.0 - tare->offset, 1e-12);
  TareOptions late;
  late.start_s = 5.0;
  const auto missing = ComputeTare(t, f, late);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("holds 0 samples"), std::string::npos);
  const std::vector<double> zero = {1.0, 2.0, 3.0};
  const auto z = ComputeTareFromZeroRecording(zero);
  ASSERT_TRUE(z.ok());
  EXPECT_DOUBLE_EQ(z->offset, 2.0);
  EXPECT_EQ(z->source, TareSource::kZeroFile);
  EXPECT_EQ(TareSourceFromString("zero-file"), TareSource::kZeroFile);
}

}  // namespace
}  // namespace soilbin::signal
