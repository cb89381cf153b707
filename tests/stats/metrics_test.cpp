#include "soilbin/stats/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.h"

namespace soilbin::stats {
namespace {

using testing::ExpectClose;

std::vector<PairedValue> SmallCase() {
  // y = 10, 20, 30; ŷ = 11, 18, 33: residuals +1, −2, +3; SE = 1 for every row.
  return {
      {"a", 10, 11, 1.0, 1, {}, {}}, {"b", 20, 18, 2.0, 4, {}, {}}, {"c", 30, 33, 3.0, 9, {}, {}}};
}

TEST(MetricsTest, HandComputedCaseMeasuredDenominator) {
  const auto m = ComputeMetrics(SmallCase());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->n, 3);
  ExpectClose(m->rows[0].re_pct, 10.0, 1e-12);
  ExpectClose(m->rows[1].re_pct, -10.0, 1e-12);
  ExpectClose(m->rows[2].re_pct, 10.0, 1e-12);
  ExpectClose(m->aare_pct, 10.0, 1e-12);
  ExpectClose(m->rmse, std::sqrt(14.0 / 3.0), 1e-12);
  ExpectClose(m->mae, 2.0, 1e-12);
  ExpectClose(m->mean_bias, 2.0 / 3.0, 1e-12);
  ExpectClose(*m->r_squared, 1.0 - 14.0 / 200.0, 1e-12);
}

TEST(MetricsTest, SimulatedDenominator) {
  const auto m = ComputeMetrics(SmallCase(), {ReDenominator::kSimulated});
  ASSERT_TRUE(m.ok());
  ExpectClose(m->rows[0].re_pct, 100.0 / 11.0, 1e-12);
  ExpectClose(m->rows[1].re_pct, -200.0 / 18.0, 1e-12);
  ExpectClose(m->aare_pct, (100.0 / 11.0 + 200.0 / 18.0 + 300.0 / 33.0) / 3.0, 1e-12);
  EXPECT_EQ(m->denominator, ReDenominator::kSimulated);
}

TEST(MetricsTest, StandardisedResidualsAndChiSquare) {
  const auto m = ComputeMetrics(SmallCase());
  ASSERT_TRUE(m.ok());
  ASSERT_TRUE(m->rows[1].z.has_value());
  ExpectClose(*m->rows[0].z, 1.0, 1e-12);
  ExpectClose(*m->rows[1].z, -2.0, 1e-12);
  ExpectClose(*m->rows[2].z, 3.0, 1e-12);
  EXPECT_EQ(m->n_with_se, 3);
  EXPECT_EQ(m->n_beyond_2se, 1);  // |z| = 3 only; |z| = 2 is not beyond 2.
  EXPECT_EQ(m->n_beyond_3se, 0);
  ExpectClose(*m->chi_square, 14.0, 1e-12);
  // Closed form for 3 degrees of freedom: Q(x) = erfc(sqrt(x/2)) + sqrt(2x/π) e^{−x/2}.
  const double x = 14.0;
  const double q = std::erfc(std::sqrt(x / 2)) + std::sqrt(2 * x / M_PI) * std::exp(-x / 2);
  ExpectClose(*m->chi_square_p, q, 1e-12);
}

TEST(MetricsTest, ModelScatterWidensTheStandardError) {
  std::vector<PairedValue> p = SmallCase();
  p[0].simulated_sd = std::sqrt(3.0);
  p[0].simulated_n = 1;
  const auto m = ComputeMetrics(p);
  ASSERT_TRUE(m.ok());
  ExpectClose(*m->rows[0].standard_error, 2.0, 1e-12);  // sqrt(1 + 3).
  ExpectClose(*m->rows[0].z, 0.5, 1e-12);
}

TEST(MetricsTest, RowsWithoutSdHaveNoZ) {
  std::vector<PairedValue> p = SmallCase();
  p[1].measured_sd.reset();
  const auto m = ComputeMetrics(p);
  ASSERT_TRUE(m.ok());
  EXPECT_FALSE(m->rows[1].z.has_value());
  EXPECT_EQ(m->n_with_se, 2);
}

TEST(MetricsTest, PerfectModel) {
  std::vector<PairedValue> p = {{"", 1, 1, {}, {}, {}, {}}, {"", 2, 2, {}, {}, {}, {}}};
  const auto m = ComputeMetrics(p);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->aare_pct, 0.0);
  EXPECT_EQ(m->rmse, 0.0);
  EXPECT_EQ(*m->r_squared, 1.0);
  EXPECT_FALSE(m->chi_square.has_value());
}

TEST(MetricsErrorTest, EmptyInput) {
  const auto m = ComputeMetrics({});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kFailedPrecondition);
}

TEST(MetricsErrorTest, ZeroMeasuredValueNamesTheRow) {
  std::vector<PairedValue> p = SmallCase();
  p[1].measured = 0.0;
  const auto m = ComputeMetrics(p);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("row 2 (b)"), std::string::npos) << m.status().message();
  EXPECT_NE(m.status().message().find("measured value is 0"), std::string::npos);
  // With the other denominator the same row is fine.
  EXPECT_TRUE(ComputeMetrics(p, {ReDenominator::kSimulated}).ok());
}

TEST(MetricsErrorTest, ZeroSimulatedValueWithSimulatedDenominator) {
  std::vector<PairedValue> p = SmallCase();
  p[2].simulated = 0.0;
  const auto m = ComputeMetrics(p, {ReDenominator::kSimulated});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("row 3 (c)"), std::string::npos);
}

TEST(MetricsErrorTest, NanAndInfinityNameTheRow) {
  std::vector<PairedValue> p = SmallCase();
  p[0].simulated = std::numeric_limits<double>::quiet_NaN();
  auto m = ComputeMetrics(p);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("row 1 (a)"), std::string::npos);
  p = SmallCase();
  p[2].measured = std::numeric_limits<double>::infinity();
  m = ComputeMetrics(p);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("row 3 (c)"), std::string::npos);
}

TEST(MetricsErrorTest, BadScatter) {
  std::vector<PairedValue> p = SmallCase();
  p[1].measured_sd = -1.0;
  EXPECT_FALSE(ComputeMetrics(p).ok());
  p = SmallCase();
  p[1].measured_n = 0;
  const auto m = ComputeMetrics(p);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("replicate count is 0"), std::string::npos);
}

TEST(MetricsErrorTest, NoSpreadMeansNoRSquared) {
  std::vector<PairedValue> p = {{"", 5, 4, {}, {}, {}, {}}, {"", 5, 6, {}, {}, {}, {}}};
  EXPECT_FALSE(RSquared({5, 5}, {4, 6}).ok());
  // The other metrics stay meaningful; R² is absent with the reason.
  const auto m = ComputeMetrics(p);
  ASSERT_TRUE(m.ok());
  EXPECT_FALSE(m->r_squared.has_value());
  EXPECT_NE(m->r_squared_note.find("Σ(y − ȳ)² = 0"), std::string::npos) << m->r_squared_note;
  ExpectClose(m->aare_pct, 20.0, 1e-12);
}

TEST(MetricsErrorTest, MismatchedVectors) {
  const auto r = Rmse({1, 2, 3}, {1, 2});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("3 measured values but 2 simulated"), std::string::npos);
  EXPECT_FALSE(RSquared({}, {}).ok());
}

TEST(ReDenominatorTest, StringRoundTrip) {
  for (auto d : {ReDenominator::kMeasured, ReDenominator::kSimulated})
    EXPECT_EQ(*ReDenominatorFromString(ToString(d)), d);
  EXPECT_FALSE(ReDenominatorFromString("dem").ok());
}

}  // namespace
}  // namespace soilbin::stats
