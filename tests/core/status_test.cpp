#include "soilbin/core/status.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace soilbin {
namespace {

Result<int> Half(int x) {
  if (x % 2 != 0) return InvalidArgumentError("odd: " + std::to_string(x));
  return x / 2;
}

Result<int> Quarter(int x) {
  SOILBIN_ASSIGN_OR_RETURN(int h, Half(x));
  SOILBIN_ASSIGN_OR_RETURN(int q, Half(h));
  return q;
}

TEST(StatusTest, OkByDefault) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.ToString(), "ok");
}

TEST(StatusTest, CarriesCodeMessageAndContext) {
  Status s = ParseError("line 3, column 2: expected a number");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_EQ(s.WithContext("a.csv").ToString(),
            "parse error: a.csv: line 3, column 2: expected a number");
}

TEST(ResultTest, PropagatesErrorsThroughMacros) {
  EXPECT_EQ(*Quarter(8), 2);
  const Result<int> r = Quarter(6);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "odd: 3");
}

TEST(ResultDeathTest, ValueOfErrorAborts) {
  const Result<int> r = Half(3);
  EXPECT_DEATH((void)r.value(), "value\\(\\) on an error Result");
}

TEST(CheckDeathTest, FailedCheckAbortsWithMessage) {
  const int n = 3;
  EXPECT_DEATH(SOILBIN_CHECK_LT(n, 2) << "context", "check failed.*context");
}

}  // namespace
}  // namespace soilbin
