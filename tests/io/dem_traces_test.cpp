#include "soilbin/io/dem_traces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.h"

namespace soilbin::io {
namespace {

using ::soilbin::testing::ExpectClose;

DemTraceReadOptions Liggghts(double dt, std::int64_t origin = 0) {
  DemTraceReadOptions o;
  o.format = DemTraceFormat::kLiggghtsAveTime;
  o.timestep_s = dt;
  o.step_origin = origin;
  return o;
}

void ExpectError(const Result<DemForceTrace>& r, const std::string& fragment) {
  ASSERT_FALSE(r.ok()) << "expected an error containing: " << fragment;
  EXPECT_NE(r.status().message().find(fragment), std::string::npos) << r.status().message();
}

TEST(DemTracesTest, FormatNamesRoundTrip) {
  for (auto f : {DemTraceFormat::kAuto, DemTraceFormat::kEdemCsv, DemTraceFormat::kLiggghtsAveTime,
                 DemTraceFormat::kPlainCsv}) {
    const auto back = DemTraceFormatFromString(ToString(f));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, f);
  }
  const auto bad = DemTraceFormatFromString("pfc");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("expected auto, edem, liggghts or csv"), std::string::npos);
}

TEST(DemTracesTest, DetectsEachFormat) {
  EXPECT_EQ(DetectDemTraceFormat("# Time-averaged data for fix f\n# TimeStep f_t[1]\n100 1\n"),
            DemTraceFormat::kLiggghtsAveTime);
  EXPECT_EQ(DetectDemTraceFormat("# tool force\ntime,Fx,Fy,Fz\n0,1,2,3\n"),
            DemTraceFormat::kPlainCsv);
  EXPECT_EQ(DetectDemTraceFormat("\"EDEM\"\nTime (s),Force X (N)\n0,1\n"),
            DemTraceFormat::kEdemCsv);
}

// The golden file: EDEM export with ';' delimiter, decimal commas, ms and kN; converted to s and N
// by the exact factors 1e-3 and 1e3.
TEST(DemTracesTest, EdemSemicolonDecimalCommaKilonewtonMilliseconds) {
  const auto r = ReadDemTrace(testing::TestDataPath("dem_traces/edem_semicolon_kn_ms.csv"), {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, DemTraceFormat::kEdemCsv);
  ASSERT_EQ(r->size(), 3u);
  ExpectClose(r->time_s[1], 0.010, 1e-15);
  ExpectClose(r->time_s[2], 0.020, 1e-15);
  ExpectClose(r->fx_n[1], -80.5, 1e-12);
  ExpectClose(r->fy_n[2], -1.0, 1e-12);
  ExpectClose(r->fz_n[2], 31.0, 1e-12);
  EXPECT_EQ(r->column_labels[1], "Tool Compressive Force X (kN)");
}

TEST(DemTracesTest, EdemSampleIgnoresMagnitudeColumn) {
  const auto r = ReadDemTrace(testing::SampleDataPath("dem_traces/edem_tool_force.csv"), {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 101u);
  ExpectClose(r->time_s.back(), 2.0, 1e-12);
  EXPECT_EQ(r->column_labels[3], "Q01: Shank Total Force Z (N)");
  // Tool moving in +x: the soil pushes back, the steady Fx is near -81 N.
  double late_mean = 0;
  for (std::size_t i = 60; i < r->size(); ++i) late_mean += r->fx_n[i];
  late_mean /= static_cast<double>(r->size() - 60);
  ExpectClose(late_mean, -81.3, 3.0);
}

TEST(DemTracesTest, EdemOnlyXComponentLeavesOthersNaN) {
  const auto r =
      ParseDemTrace("Header line\nTime (s),Geometry Force X (N)\n0,1.5\n0.01,2.5\n", "x.csv", {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->fx_n[1], 2.5);
  EXPECT_TRUE(std::isnan(r->fy_n[0]));
  EXPECT_TRUE(std::isnan(r->fz_n[1]));
}

TEST(DemTracesTest, EdemExplicitColumnsResolveAmbiguity) {
  const std::string text =
      "Time (s),Tool Total Force X (N),Tool Compressive Force X (N)\n0,1,10\n0.1,2,20\n";
  ExpectError(ParseDemTrace(text, "amb.csv", {}),
              "amb.csv:1: 2 columns could be the force X: 'Tool Total Force X (N)', 'Tool "
              "Compressive Force X (N)'; choose one with fx_column");
  DemTraceReadOptions o;
  o.fx_column = "Tool Compressive Force X";  // Without the unit also matches.
  const auto r = ParseDemTrace(text, "amb.csv", o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->fx_n[1], 20.0);
  o.fx_column = "Drag";
  ExpectError(ParseDemTrace(text, "amb.csv", o), "amb.csv:1: no column labelled 'Drag'");
}

TEST(DemTracesTest, EdemErrorsNameFileLineColumn) {
  ExpectError(ParseDemTrace("Time (s),Force X (N)\n0,1\n0.1,abc\n", "e.csv", {}),
              "e.csv:3:2 'Force X (N)': expected a number, found 'abc'");
  ExpectError(ParseDemTrace("Time (s),Force X (N)\n0,1\n0.1,2,3\n", "e.csv", {}),
              "e.csv:3: 3 fields, expected 2 as in the label row (line 1)");
  ExpectError(ParseDemTrace("Time (s),Force X (furlong)\n0,1\n", "e.csv", {}),
              "e.csv:1:2 'Force X (furlong)': unit 'furlong' is not a force unit");
  ExpectError(ParseDemTrace("0,1\n0.1,2\n", "e.csv", {}),
              "e.csv:1: the data rows have no column-label row above them");
  ExpectError(ParseDemTrace("Step,Force X (N)\n0,1\n", "e.csv", {}), "e.csv:1: no time column");
  ExpectError(ParseDemTrace("only text\nno numbers\n", "e.csv", {}), "e.csv: no numeric data rows");
  ExpectError(ParseDemTrace("Time (s),Force X (N)\n0,1\n0,2\n", "e.csv", {}),
              "e.csv:3: time 0 s is not after 0 s on line 2, expected strictly increasing time");
  ExpectError(ParseDemTrace("Time (s),Force X (N)\n0,1\n0.1,inf\n", "e.csv", {}),
              "e.csv:3: Fx is infinite");
}

// bench_tool.in: timestep 2e-5 s, output every 100 steps, run continuing a restart at step 30000.
TEST(DemTracesTest, LiggghtsStepsBecomeTime) {
  const auto r =
      ReadDemTrace(testing::TestDataPath("dem_traces/liggghts_3rows.txt"), Liggghts(2.0e-5, 30000));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, DemTraceFormat::kLiggghtsAveTime);
  ASSERT_EQ(r->size(), 3u);
  ExpectClose(r->time_s[0], 100 * 2.0e-5, 1e-18);
  ExpectClose(r->time_s[2], 300 * 2.0e-5, 1e-18);
  EXPECT_EQ(r->fx_n[1], -0.625);
  EXPECT_EQ(r->fz_n[2], 0.3);
  EXPECT_EQ(r->column_labels[0], "TimeStep");
  EXPECT_EQ(r->column_labels[1], "f_tool[1]");
}

TEST(DemTracesTest, LiggghtsSampleAutoDetected) {
  DemTraceReadOptions o;
  o.timestep_s = 2.0e-5;
  o.step_origin = 30000;
  const auto r = ReadDemTrace(testing::SampleDataPath("dem_traces/liggghts_force.txt"), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, DemTraceFormat::kLiggghtsAveTime);
  ASSERT_EQ(r->size(), 200u);
  ExpectClose(r->time_s.back(), 200 * 100 * 2.0e-5, 1e-15);  // 0.4 s of tool travel.
  // The plate moves in +x at 0.45 m/s: the particles push it back (Fx < 0).
  double late = 0;
  for (std::size_t i = 100; i < r->size(); ++i) late += r->fx_n[i];
  EXPECT_LT(late / 100.0, 0.0);
}

TEST(DemTracesTest, LiggghtsAutoDetectAndForceScaleAndColumns) {
  const std::string text =
      "# Time-averaged data for fix f\n# TimeStep c_a f_tool[3] f_tool[1]\n10 7 2 -3\n20 7 4 -5\n";
  DemTraceReadOptions o;
  o.timestep_s = 1e-3;
  o.fx_column = "f_tool[1]";
  o.fz_column = "f_tool[3]";
  o.fy_column = "c_a";
  o.force_scale = 1e-5;  // dyne -> N
  const auto r = ParseDemTrace(text, "f.txt", o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectClose(r->time_s[1], 0.02, 1e-15);
  ExpectClose(r->fx_n[1], -5e-5, 1e-18);
  ExpectClose(r->fz_n[0], 2e-5, 1e-18);
  o.fx_column = "f_tool[2]";
  ExpectError(ParseDemTrace(text, "f.txt", o),
              "f.txt:2: no column 'f_tool[2]' (fx_column); the header has: TimeStep c_a");
}

TEST(DemTracesTest, LiggghtsErrors) {
  ExpectError(ParseDemTrace("# Time-averaged data for fix f\n100 1 2 3\n", "l.txt", Liggghts(1e-5)),
              "l.txt:1: no '# TimeStep ...' header line");
  ExpectError(ParseDemTrace("# Time-averaged data for fix f\n# TimeStep Number-of-rows\n"
                            "# Row f_t[1]\n100 3\n1 0.5\n",
                            "l.txt", Liggghts(1e-5)),
              "l.txt:2: fix ave/time in vector mode");
  const std::string header = "# Time-averaged data for fix f\n# TimeStep f[1] f[2] f[3]\n";
  ExpectError(ParseDemTrace(header + "100 1 2\n", "l.txt", Liggghts(1e-5)),
              "l.txt:3: 3 values, expected 4 as named on line 2");
  ExpectError(ParseDemTrace(header + "1e2 1 2 3\n", "l.txt", Liggghts(1e-5)),
              "l.txt:3:1 'TimeStep': expected an integer step, found '1e2'");
  ExpectError(ParseDemTrace(header + "100 1 x 3\n", "l.txt", Liggghts(1e-5)),
              "l.txt:3:3 'f[2]': expected a number, found 'x'");
  ExpectError(ParseDemTrace(header + "100 1 2 3\n100 1 2 3\n", "l.txt", Liggghts(1e-5)),
              "l.txt:4: time 0.001 s is not after 0.001 s on line 3");
  ExpectError(ParseDemTrace(header, "l.txt", Liggghts(1e-5)), "l.txt: no data rows");
  // The time step is required for LIGGGHTS.
  DemTraceReadOptions no_dt;
  ExpectError(ParseDemTrace(header + "100 1 2 3\n", "l.txt", no_dt),
              "l.txt: a LIGGGHTS trace needs the time step in s");
}

TEST(DemTracesTest, PlainCsv) {
  const auto r = ReadDemTrace(testing::SampleDataPath("dem_traces/plain_tool_force.csv"), {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, DemTraceFormat::kPlainCsv);
  EXPECT_EQ(r->size(), 101u);
  const auto s = ParseDemTrace("time_s,Fx_N,Fy_N,Fz_N\n0,1,2,3\n0.5,4,5,6\n", "p.csv", {});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->time_s[1], 0.5);
  EXPECT_EQ(s->fz_n[1], 6.0);
}

TEST(DemTracesTest, PlainCsvErrors) {
  DemTraceReadOptions o;
  o.format = DemTraceFormat::kPlainCsv;
  ExpectError(ParseDemTrace("time,Fx,Fy\n0,1,2\n", "p.csv", o),
              "p.csv:1: no 'Fz' column, expected the header time,Fx,Fy,Fz (the header has: "
              "time,Fx,Fy)");
  ExpectError(ParseDemTrace("time,Fx,Fy,Fz\n0,1,2,3\n0.1,1,two,3\n", "p.csv", o),
              "p.csv:3:3 'Fy': expected a number, found 'two'");
  ExpectError(ParseDemTrace("time,Fx,Fy,Fz\n0,1,2,nan\n", "p.csv", o),
              "p.csv:2:4 'Fz': NaN, expected a finite force");
  ExpectError(ParseDemTrace("time,Fx,Fy,Fz\n0.2,1,2,3\n0.1,1,2,3\n", "p.csv", o),
              "p.csv:3: time 0.1 s is not after 0.2 s on line 2");
}

TEST(DemTracesTest, MissingFile) {
  const auto r = ReadDemTrace("/nonexistent/force.txt", {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/force.txt"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::io
