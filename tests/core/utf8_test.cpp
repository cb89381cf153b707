// CheckUtf8: well-formed UTF-8 passes; every kind of malformed sequence is named at its line and
// byte column (the check the YAML readers make before converting to JSON).
#include "soilbin/core/utf8.h"

#include <gtest/gtest.h>

#include <string>

namespace soilbin {
namespace {

TEST(Utf8Test, WellFormedTextPasses) {
  EXPECT_TRUE(CheckUtf8("", "f.yaml").ok());
  EXPECT_TRUE(CheckUtf8("name: plain ASCII\n", "f.yaml").ok());
  // 2-, 3- and 4-byte forms at their limits: µ, °, U+FFFD, U+10FFFF.
  EXPECT_TRUE(CheckUtf8("unit: \xC2\xB5m, 20 \xC2\xB0"
                        "C, \xEF\xBF\xBD, \xF4\x8F\xBF\xBF\n",
                        "f")
                  .ok());
}

TEST(Utf8Test, MalformedSequencesAreNamedAtLineAndColumn) {
  struct Case {
    std::string text;
    std::string where;
  };
  const Case cases[] = {
      {"name: caf\xE9\n", "f.yaml:1:10: invalid UTF-8 (byte 0xE9)"},  // Latin-1 é.
      {"a: 1\nb: \xFF\n", "f.yaml:2:4: invalid UTF-8 (byte 0xFF)"},
      {"\xC0\xAF", "f.yaml:1:1: invalid UTF-8 (byte 0xC0)"},            // Overlong '/'.
      {"x\xE0\x80\xAF", "f.yaml:1:2: invalid UTF-8 (byte 0xE0)"},       // Overlong, 3 bytes.
      {"x\xED\xA0\x80", "f.yaml:1:2: invalid UTF-8 (byte 0xED)"},       // A surrogate.
      {"x\xF4\x90\x80\x80", "f.yaml:1:2: invalid UTF-8 (byte 0xF4)"},   // Past U+10FFFF.
      {"ok\n\nend \xE2\x82", "f.yaml:3:5: invalid UTF-8 (byte 0xE2)"},  // Cut at the end.
      {"\x80", "f.yaml:1:1: invalid UTF-8 (byte 0x80)"},                // A lone continuation.
      {std::string("t\0\0\0ext", 7), "f.yaml:1:2: a NUL byte"},         // Read as UTF-32.
  };
  for (const Case& c : cases) {
    const Status s = CheckUtf8(c.text, "f.yaml");
    ASSERT_FALSE(s.ok()) << c.where;
    EXPECT_EQ(s.code(), StatusCode::kParseError);
    EXPECT_EQ(s.message().substr(0, c.where.size()), c.where) << s.message();
  }
}

}  // namespace
}  // namespace soilbin
