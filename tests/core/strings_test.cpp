#include "soilbin/core/strings.h"

#include <gtest/gtest.h>

#include <cmath>

namespace soilbin {
namespace {

TEST(ParseDoubleTest, AcceptsDewesoftNumbers) {
  EXPECT_DOUBLE_EQ(*ParseDouble("-5.02480569563517E-015"), -5.02480569563517e-15);
  EXPECT_DOUBLE_EQ(*ParseDouble(" 12.5 "), 12.5);
  EXPECT_DOUBLE_EQ(*ParseDouble("+3"), 3.0);
  EXPECT_TRUE(std::isnan(*ParseDouble("nan")));
}

TEST(ParseDoubleTest, DecimalComma) {
  EXPECT_DOUBLE_EQ(*ParseDouble("12,5", true), 12.5);
  EXPECT_FALSE(ParseDouble("12.5", true).has_value());
  EXPECT_FALSE(ParseDouble("12,5", false).has_value());
}

TEST(ParseDoubleTest, RejectsGarbage) {
  EXPECT_FALSE(ParseDouble("").has_value());
  EXPECT_FALSE(ParseDouble("abc").has_value());
  EXPECT_FALSE(ParseDouble("1.5x").has_value());
}

TEST(StringsTest, SplitKeepsEmptyFields) {
  const auto parts = Split("a,,b,", ',');
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[1], "");
  EXPECT_EQ(parts[3], "");
}

TEST(StringsTest, SplitListDropsBlanksAndTrims) {
  EXPECT_EQ(SplitList(" speed_mm_s, depth_mm,,"),
            (std::vector<std::string>{"speed_mm_s", "depth_mm"}));
  EXPECT_TRUE(SplitList("").empty());
}

TEST(StringsTest, RoundTripFormatting) {
  for (double v : {0.1, 1.0 / 3.0, 845.3, -5.02480569563517e-15}) {
    EXPECT_EQ(*ParseDouble(FormatDoubleRoundTrip(v)), v);
  }
}

}  // namespace
}  // namespace soilbin
