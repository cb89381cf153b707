#include "soilbin/signal/replicates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace soilbin::signal {
namespace {

TEST(StudentTTest, QuantilesMatchPublishedTables) {
  // Two-sided 95 % critical values (any statistics table).
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.3027, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.2281, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.995, 5), 4.0321, 1e-3);
  EXPECT_NEAR(StudentTCdf(0.0, 3), 0.5, 1e-12);
  EXPECT_NEAR(StudentTCdf(1.0, 1), 0.75, 1e-9);  // Cauchy: 1/2 + atan(1)/pi.
}

TEST(ReplicatesTest, MeanAndSampleSd) {
  const std::vector<double> x = {78.4, 81.1, 75.7};
  const auto s = AggregateReplicates(x);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->n, 3u);
  EXPECT_NEAR(s->mean, 78.4, 1e-12);
  EXPECT_NEAR(s->sd, 2.7, 1e-12);  // sqrt((2.7^2 + 2.7^2) / 2).
  for (bool o : s->outlier) EXPECT_FALSE(o);
}

TEST(ReplicatesTest, FlagsTheReplicateOutsideTheOthersPredictionInterval) {
  // Four agreeing replicates and one 15 % high.
  const std::vector<double> x = {100.2, 99.1, 100.9, 99.6, 115.0};
  const auto s = AggregateReplicates(x);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->outlier[4]);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(s->outlier[static_cast<std::size_t>(i)]) << i;
  // By hand: others' mean 99.95, SD 0.777, below the 1 % floor 0.9995, so
  // t = 15.05 / (0.9995 * sqrt(1 + 1/4)) = 13.468.
  EXPECT_NEAR(s->score[4], 13.468, 0.001);
  EXPECT_NEAR(s->critical, StudentTQuantile(0.975, 3), 1e-12);
}

TEST(ReplicatesTest, FloorStopsTwoIdenticalSiblingsCondemningAThird) {
  const std::vector<double> x = {100.0, 100.0, 100.5};
  const auto s = AggregateReplicates(x);
  ASSERT_TRUE(s.ok());
  // SD of the others is 0; the 1 % floor makes the 0.5 N difference 0.41 floor-SDs.
  EXPECT_FALSE(s->outlier[2]);
  ReplicateOptions no_floor;
  no_floor.min_relative_sd = 0.0;
  EXPECT_TRUE(AggregateReplicates(x, no_floor)->outlier[2]);
}

TEST(ReplicatesTest, SmallSamplesAndBadInput) {
  const std::vector<double> two = {1.0, 3.0};
  const auto s = AggregateReplicates(two);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->critical, 0.0);
  EXPECT_FALSE(s->outlier[0] || s->outlier[1]);
  EXPECT_EQ(AggregateReplicates(std::vector<double>{}).status().code(),
            StatusCode::kFailedPrecondition);
  const std::vector<double> with_nan = {1.0, std::nan("")};
  EXPECT_EQ(AggregateReplicates(with_nan).status().code(), StatusCode::kDataError);
  ReplicateOptions bad;
  bad.alpha = 1.5;
  EXPECT_EQ(AggregateReplicates(two, bad).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace soilbin::signal
