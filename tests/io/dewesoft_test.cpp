#include "soilbin/io/dewesoft.h"

#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/io/units.h"
#include "test_util.h"

namespace soilbin::io {
namespace {

// The message must name file:line:column and say what was expected.
void ExpectMessage(const Status& s, const std::string& where, const std::string& what) {
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(where), std::string::npos) << s.ToString();
  EXPECT_NE(s.message().find(what), std::string::npos) << s.ToString();
}

constexpr char kSmall[] =
    "Time (s),AI 1/Draft Fx (kN),AI 2/Vertical Fz (N),AI 3/Side Fy (N)\n"
    "0,0.1,-5.02480569563517E-015,1\n"
    "0.01,0.2,2.5,1.5\n"
    "0.02,0.3,3.5E+000,2\n";

TEST(DewesoftTextTest, ReadsCommaCsvAndConvertsKilonewtons) {
  const auto log = ParseDewesoftText(kSmall, "run.csv");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->delimiter, ',');
  EXPECT_FALSE(log->decimal_comma);
  EXPECT_EQ(log->header_line, 1);
  ASSERT_EQ(log->channels.size(), 3u);
  EXPECT_EQ(log->channels[0].name, "AI 1/Draft Fx");
  EXPECT_EQ(log->channels[0].unit, "kN");
  EXPECT_DOUBLE_EQ(log->channels[0].values[2], 300.0);
  EXPECT_DOUBLE_EQ(log->channels[1].values[0], -5.02480569563517E-015);
  EXPECT_DOUBLE_EQ(log->time_s[2], 0.02);
  EXPECT_EQ(log->Where(1), "run.csv:3");
  const auto draft = ForceInNewtons(*log, {"Draft Fx", -1.0, ""});
  ASSERT_TRUE(draft.ok()) << draft.status().ToString();
  EXPECT_DOUBLE_EQ((*draft)[1], -200.0);
}

TEST(DewesoftTextTest, ReadsPreambleTabAndDecimalComma) {
  const std::string text =
      "DEWESoft export\nStart time:\t03.08.2026 12:23:05,757\nSample rate:\t100 Hz\n\n"
      "Time (s)\tDraft (N)\tVertical (lbf)\n"
      "0,00\t1,5\t-2,25E+001\n"
      "0,01\t2,5\t1\n";
  const auto log = ParseDewesoftText(text, "run.txt");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->delimiter, '\t');
  EXPECT_TRUE(log->decimal_comma);
  EXPECT_EQ(log->preamble_lines, 4);
  EXPECT_EQ(log->header_line, 5);
  EXPECT_DOUBLE_EQ(log->channels[0].values[0], 1.5);
  EXPECT_NEAR(log->channels[1].values[0], -22.5 * 4.4482216152605, 1e-9);
  EXPECT_DOUBLE_EQ(log->time_s[1], 0.01);
}

TEST(DewesoftTextTest, ReadsAbsoluteTimeAndIgnoresVideo) {
  const std::string text =
      "Time (-);Draft (N);Video/Camera 0 ()\n"
      "03-Aug-26 12:23:05.757;1;cam0_000001.jpg\n"
      "03-Aug-26 12:23:05.767;2;cam0_000001.jpg\n"
      "03-Aug-26 12:23:05.777;3;cam0_000002.jpg\n";
  const auto log = ParseDewesoftText(text, "abs.csv");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->time_base, TimeBase::kAbsolute);
  EXPECT_EQ(log->start_time, "2026-08-03T12:23:05.757000");
  EXPECT_NEAR(log->time_s[2], 0.02, 1e-12);
  ASSERT_EQ(log->channels.size(), 1u);
  ASSERT_EQ(log->ignored.size(), 1u);
  EXPECT_EQ(log->ignored[0].column, 3);
  EXPECT_NE(log->notes[0].find("abs.csv:1:3: column 'Video/Camera 0 ()' ignored"),
            std::string::npos)
      << log->notes[0];
  // Asking for the ignored column as a force says why it cannot be used.
  const auto video = ForceInNewtons(*log, {"Video/Camera 0", 1.0, ""});
  ExpectMessage(video.status(), "abs.csv:1:3", "expected numbers");
}

TEST(DewesoftTextTest, AbsoluteTimeFormats) {
  const auto a = ParseAbsoluteTime("03-Aug-26 12:23:05.757");
  const auto b = ParseAbsoluteTime("03.08.2026 12:23:05,757");
  const auto c = ParseAbsoluteTime("2026-08-03T12:23:05.757");
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(*a, *b);
  EXPECT_EQ(*a, *c);
  EXPECT_EQ(*a, 1785759785757000LL);  // Independent: Python datetime(2026,8,3,12,23,5,757000).
  EXPECT_FALSE(ParseAbsoluteTime("03-Foo-26 12:23:05.757"));
  EXPECT_FALSE(ParseAbsoluteTime("2026-13-03 12:23:05"));
  EXPECT_EQ(DatenumToMicros(kDatenumUnixEpoch + 1.5), 86400000000LL + 43200000000LL);
  EXPECT_EQ(FormatIsoTime(0), "1970-01-01T00:00:00.000000");
}

TEST(DewesoftTextTest, UnitsConvertExactly) {
  EXPECT_DOUBLE_EQ(ParseUnit("lbf")->to_si, 0.45359237 * 9.80665);
  EXPECT_DOUBLE_EQ(ParseUnit("kgf")->to_si, 9.80665);
  EXPECT_DOUBLE_EQ(ParseUnit(" kN ")->to_si, 1000.0);
  EXPECT_EQ(ParseUnit("mm")->quantity, Quantity::kLength);
  EXPECT_FALSE(ParseUnit("kp2").has_value());
  EXPECT_EQ(QuantityFromString(ToString(Quantity::kForce)), Quantity::kForce);
}

// ---- Bad input: every error names file, line, column and what was expected ---------------

TEST(DewesoftBadInputTest, EmptyFile) {
  ExpectMessage(ParseDewesoftText("", "e.csv").status(), "e.csv:1:1", "expected a Dewesoft export");
  ExpectMessage(ParseDewesoftText("\n \n", "e.csv").status(), "e.csv:1:1", "empty file");
}

TEST(DewesoftBadInputTest, TruncatedFile) {
  const std::string text = std::string(kSmall) + "0.03,0.4,";
  const auto log = ParseDewesoftText(text, "t.csv");
  ExpectMessage(log.status(), "t.csv:5:4", "expected 4 like the header (line 1)");
  EXPECT_NE(log.status().message().find("truncated"), std::string::npos);
  const auto mid_number = ParseDewesoftText(std::string(kSmall) + "0.03,0.4,1.5,2.2E", "t.csv");
  ExpectMessage(mid_number.status(), "t.csv:5:4", "expected a number (decimal '.'), found '2.2E'");
  EXPECT_NE(mid_number.status().message().find("truncated"), std::string::npos);
}

TEST(DewesoftBadInputTest, TextInNumericCell) {
  const std::string text = "Time (s),Draft (N)\n0,1\n0.01,abc\n0.02,3\n";
  ExpectMessage(ParseDewesoftText(text, "x.csv").status(), "x.csv:3:2 'Draft (N)'",
                "expected a number (decimal '.'), found 'abc'");
  const std::string empty_cell = "Time (s),Draft (N),Side (N)\n0,1,2\n0.01,,3\n";
  ExpectMessage(ParseDewesoftText(empty_cell, "x.csv").status(), "x.csv:3:2",
                "found an empty cell");
}

TEST(DewesoftBadInputTest, MissingOrMisnamedChannel) {
  const auto log = ParseDewesoftText(kSmall, "m.csv");
  ASSERT_TRUE(log.ok());
  const auto misnamed = ForceInNewtons(*log, {"AI 1/Draft_Fx", 1.0, ""});
  ExpectMessage(misnamed.status(), "m.csv:1:2", "closest is column 2 'AI 1/Draft Fx'");
  EXPECT_NE(misnamed.status().message().find("expected one of"), std::string::npos);
  const auto missing = ForceInNewtons(*log, {"Load cell 7", 1.0, ""});
  ExpectMessage(missing.status(), "m.csv:1", "no channel 'Load cell 7', expected one of: 2 'AI");
}

TEST(DewesoftBadInputTest, UnknownUnit) {
  const std::string text = "Time (s),Draft (kp2)\n0,1\n0.01,2\n";
  const auto log = ParseDewesoftText(text, "u.csv");
  ASSERT_TRUE(log.ok());
  const auto f = ForceInNewtons(*log, {"Draft", 1.0, ""});
  ExpectMessage(f.status(), "u.csv:1:2 'Draft'", "unknown unit 'kp2', expected a force unit");
  // A configured unit resolves it.
  const auto g = ForceInNewtons(*log, {"Draft", 1.0, "kgf"});
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ((*g)[1], 2.0 * 9.80665);
  // A known but non-force unit is also refused.
  const auto mm = ParseDewesoftText("Time (s),Stroke (mm)\n0,1\n0.01,2\n", "s.csv");
  ExpectMessage(ForceInNewtons(*mm, {"Stroke", 1.0, ""}).status(), "s.csv:1:2",
                "is a length, expected a force unit");
  ExpectMessage(ParseDewesoftText("Time (fortnights),F (N)\n0,1\n", "t.csv").status(), "t.csv:1:1",
                "unknown time unit 'fortnights', expected s or ms");
}

TEST(DewesoftBadInputTest, WrongDelimiterGuess) {
  DewesoftReadOptions forced;
  forced.delimiter = ';';
  ExpectMessage(ParseDewesoftText(kSmall, "d.csv", forced).status(), "d.csv:1:1",
                "it splits into 4 cells with ','");
  // Decimal commas in a ','-delimited file make every row too wide.
  const std::string text = "Time (s),Draft (N)\n0,00,1,5\n0,01,2,5\n";
  ExpectMessage(ParseDewesoftText(text, "c.csv").status(), "c.csv:2:3",
                "4 fields with delimiter ',', expected 2");
}

TEST(DewesoftBadInputTest, NoHeaderAndHeaderOnly) {
  ExpectMessage(ParseDewesoftText("a,b\n1,2\n", "n.csv").status(), "n.csv:1:1",
                "expected a row like 'Time (s),AI 1/Draft Fx (N)'");
  ExpectMessage(ParseDewesoftText("Time (s),Draft (N)\n", "h.csv").status(), "h.csv:1",
                "expected data rows");
}

TEST(DewesoftBadInputTest, DxdSaysHowToExport) {
  testing::ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "run.dxd", "DEWESOFT binary"));
  const auto log = ReadDewesoftFile(dir / "run.dxd");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.status().code(), StatusCode::kUnimplemented);
  EXPECT_NE(log.status().message().find("Export"), std::string::npos);
  EXPECT_NE(log.status().message().find("MATLAB (*.mat)"), std::string::npos);
  EXPECT_NE(log.status().message().find("run.dxd"), std::string::npos);
}

TEST(DewesoftBadInputTest, MissingFileAndDirectory) {
  testing::ScratchDir dir;
  ExpectMessage(ReadDewesoftFile(dir / "none.csv").status(), "none.csv", "no such file");
  ExpectMessage(ReadDewesoftFile(dir.path()).status(), dir.path().string(),
                "expected an export file");
}

TEST(DewesoftTimingTest, GapsDuplicatesAndBackwardsStepsArePositioned) {
  std::string text = "Time (s),Draft (N)\n";
  const double times[] = {0.00, 0.01, 0.02, 0.03, 0.06, 0.07, 0.07, 0.08, 0.075, 0.09, 0.10};
  for (double t : times) text += std::to_string(t) + ",1\n";
  const auto log = ParseDewesoftText(text, "g.csv");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const auto report = CheckTiming(*log, TimingOptions{});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_NEAR(report->rate_hz, 100.0, 1e-6);
  EXPECT_EQ(report->gaps, 1);
  EXPECT_EQ(report->duplicates, 1);
  EXPECT_EQ(report->backwards, 1);
  ASSERT_EQ(report->issues.size(), 3u);
  EXPECT_EQ(report->issues[0].where, "g.csv:6");  // 0.03 -> 0.06 on line 6.
  EXPECT_EQ(report->issues[1].where, "g.csv:8");
  EXPECT_EQ(report->issues[2].where, "g.csv:10");
  EXPECT_NE(report->Describe().find("1 gap at g.csv:6"), std::string::npos) << report->Describe();
  for (const auto& issue : report->issues)
    EXPECT_EQ(TimingIssueKindFromString(ToString(issue.kind)), issue.kind);
  TimingOptions at50;
  at50.expected_rate_hz = 50.0;
  ExpectMessage(CheckTiming(*log, at50).status(), "g.csv", "expected 50 Hz");
}

// A MAT-file v4 (no header): per variable five little-endian int32 (type 0 = IEEE little-endian
// doubles, rows, columns, imaginary flag, name length with its NUL), the name, the doubles.
std::string V4Matrix(const std::string& name, const std::vector<double>& values,
                     std::int32_t rows_declared = -1) {
  auto i32 = [](std::int32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::string out = i32(0) +
                    i32(rows_declared >= 0 ? rows_declared : static_cast<int>(values.size())) +
                    i32(1) + i32(0) + i32(static_cast<int>(name.size()) + 1);
  out += name;
  out.push_back('\0');
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  return out;
}

TEST(DewesoftMatTest, ReadsAVersion4File) {
  testing::ScratchDir dir;
  const std::vector<double> fx = {10.0, 12.5, 11.0, 13.0};
  const std::vector<double> t = {0.0, 0.01, 0.02, 0.03};
  const auto path = dir / "v4.mat";
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      path, V4Matrix("Data1_AI_1_Draft_Fx", fx) + V4Matrix("Data1_time_AI_1_Draft_Fx", t)));
  const auto log = ReadDewesoftMat(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->channels.size(), 1u);
  EXPECT_EQ(log->channels[0].name, "AI_1_Draft_Fx");
  EXPECT_EQ(log->channels[0].values, fx);
  EXPECT_EQ(log->time_s, t);
}

// Absolute time is a MATLAB datenum in days; a stamp far outside a lab's dates would overflow
// the microseconds (fuzzing found 1.3e241 days): refused with the variable and the sample, while a
// real datenum (2026-08-03, 740197.5) reads as seconds from the first stamp.
TEST(DewesoftMatTest, AbsoluteTimeOutsideTheLabsYearsIsRefused) {
  testing::ScratchDir dir;
  const std::vector<double> fx = {10.0, 12.5, 11.0};
  const double day = 1.0 / 86400.0;
  const std::vector<double> ok = {740197.5, 740197.5 + 0.01 * day, 740197.5 + 0.02 * day};
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "abs.mat",
      V4Matrix("Data1_AI_1_Draft_Fx", fx) + V4Matrix("Data1_time_AI_1_Draft_Fx", ok)));
  const auto log = ReadDewesoftMat(dir / "abs.mat");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->time_base, TimeBase::kAbsolute);
  EXPECT_NEAR(log->time_s[2], 0.02, 1e-5);
  const std::vector<double> bad = {740197.5, 740197.5 + 0.01 * day, 4.5e17};
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "abs_bad.mat",
      V4Matrix("Data1_AI_1_Draft_Fx", fx) + V4Matrix("Data1_time_AI_1_Draft_Fx", bad)));
  ExpectMessage(ReadDewesoftMat(dir / "abs_bad.mat").status(), "abs_bad.mat",
                "Data1_time_AI_1_Draft_Fx[2]: absolute time 4.5e+17, expected a MATLAB datenum");
}

// matio allocates a v4 matrix from its header before reading it: a row count the file cannot
// hold (a flipped bit) is refused with the byte, not handed over.
TEST(DewesoftMatTest, Version4HeaderLargerThanTheFileIsRefused) {
  testing::ScratchDir dir;
  const auto path = dir / "v4_huge.mat";
  SOILBIN_ASSERT_OK(
      WriteFileAtomically(path, V4Matrix("Data1_AI_1_Draft_Fx", {1.0, 2.0}, 0x40000000)));
  ExpectMessage(ReadDewesoftMat(path).status(), "v4_huge.mat",
                "truncated: the MAT-file v4 matrix at byte 0 needs 8589934612 bytes");
  // Neither a v5 header nor a v4 matrix header: named as such.
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "text.mat", "Time (s),Fx\n0,1\n0.01,2\n"));
  ExpectMessage(ReadDewesoftMat(dir / "text.mat").status(), "text.mat",
                "not a MAT-file: no v5 header");
}

}  // namespace
}  // namespace soilbin::io
