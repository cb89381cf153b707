// soilbin-doe's commands as library calls: the factor table's column aliases and errors, the
// NAME:UNIT:LOW:HIGH flag, a face-centred CCD's run count (2^k + 2k + n_c) and its comparison
// with a published design as a set, and a fit that recovers a known quadratic exactly.
#include "soilbin/optimize/doe_commands.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin::optimize {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

TEST(DoeCommandsTest, FactorFlagAndTableWithAliases) {
  auto f = ParseFactorFlag("speed_mm_s:mm/s:350:450");
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->name, "speed_mm_s");
  EXPECT_EQ(f->unit, "mm/s");
  EXPECT_EQ(f->low, 350);
  EXPECT_EQ(f->high, 450);
  EXPECT_EQ(ParseFactorFlag("speed:350:450").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseFactorFlag("speed:mm/s:a:450").status().code(), StatusCode::kInvalidArgument);

  ScratchDir dir;
  std::ofstream(dir / "f.csv") << "parameter,minimum,maximum\ng,1e6,1e7\nmu,0.1,0.6\n";
  auto t = GatherFactors((dir / "f.csv").string(), {"d:mm:100:250"});
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 3u);
  EXPECT_EQ((*t)[0].name, "g");
  EXPECT_EQ((*t)[0].high, 1e7);
  EXPECT_EQ((*t)[1].unit, "");
  EXPECT_EQ((*t)[2].name, "d");

  std::ofstream(dir / "bad.csv") << "name,low,high\ng,5,5\n";  // An empty range.
  auto bad = ReadFactorTable(dir / "bad.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.csv"), std::string::npos) << bad.status().ToString();
  std::ofstream(dir / "nolow.csv") << "name,high\ng,5\n";
  EXPECT_FALSE(ReadFactorTable(dir / "nolow.csv").ok());
}

TEST(DoeCommandsTest, FaceCentredCcdAndItsComparisonAsASet) {
  ScratchDir dir;
  DesignFlags f;
  f.factor = {"a:-:0:10", "b:-:-1:1"};
  f.centre = 3;
  f.out = (dir / "runs.csv").string();
  f.summary = (dir / "design.json").string();
  f.check_model = stats::ModelOrder::kQuadratic;
  SOILBIN_ASSERT_OK(RunDesign(f));
  auto t = io::ReadCsvFile(f.out);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->num_rows(), 4u + 4u + 3u);  // 2^k core + 2k axial + centre.
  std::ifstream in(f.summary);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["num_runs"], 11);
  EXPECT_EQ(j["alpha"].get<double>(), 1.0);

  // The same nine distinct points (centre thrice) in another order: the same set.
  std::ofstream(dir / "published.csv")
      << "run,a,b\n1,5,0\n2,0,-1\n3,10,1\n4,5,0\n5,10,-1\n6,0,1\n7,0,0\n8,10,0\n9,5,-1\n10,5,1\n"
         "11,5,0\n";
  f.compare = (dir / "published.csv").string();
  SOILBIN_EXPECT_OK(RunDesign(f));
  std::ofstream(dir / "other.csv")
      << "a,b\n5,0\n0,-1\n10,1\n5,0\n10,-1\n0,1\n0,0\n10,0\n5,-1\n5,0.5\n5,0\n";
  f.compare = (dir / "other.csv").string();
  EXPECT_EQ(RunDesign(f).code(), StatusCode::kDataError);

  DesignFlags none;
  none.out = (dir / "x.csv").string();
  EXPECT_EQ(RunDesign(none).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AxialSettingFromString("custom").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AxialSettingFromString("-1").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AxialSettingFromString("wide").status().code(), StatusCode::kInvalidArgument);
  const auto custom = AxialSettingFromString("1.5");
  ASSERT_TRUE(custom.ok());
  EXPECT_EQ(custom->rule, stats::AxialDistance::kCustom);
  EXPECT_EQ(custom->alpha, 1.5);
  EXPECT_EQ(AxialSettingFromString("rotatable")->rule, stats::AxialDistance::kRotatable);
}

TEST(DoeCommandsTest, FitRecoversAKnownQuadratic) {
  // y = 10 + 2A − 3B + 1.5AB + 0.5A² − B² in coded units on a 3 x 3 grid (+ 2 centre runs);
  // A: speed 350..450, B: depth 100..250.
  ScratchDir dir;
  std::ostringstream data;
  data << "speed,depth,y\n";
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      data << 400 + 50 * a << "," << 175 + 75 * b << ","
           << 10 + 2 * a - 3 * b + 1.5 * a * b + 0.5 * a * a - b * b << "\n";
  data << "400,175,10\n400,175,10\n";
  std::ofstream(dir / "data.csv") << data.str();
  FitFlags f;
  f.data = (dir / "data.csv").string();
  f.factor = {"speed:mm/s:350:450", "depth:mm:100:250"};
  f.responses = "y";
  f.out_dir = (dir / "fit").string();
  f.prefix = "p";
  f.grid = 5;
  std::ostringstream report;
  SOILBIN_ASSERT_OK(RunFit(f, &report));
  EXPECT_FALSE(report.str().empty());
  std::ifstream in(dir / "fit" / "p_y_fit.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["r_squared"].get<double>(), 1.0, 1e-12);
  std::map<std::string, double> expected = {{"intercept", 10}, {"A", 2},     {"B", -3},
                                            {"AB", 1.5},       {"A^2", 0.5}, {"B^2", -1}};
  ASSERT_EQ(j["coefficients"].size(), expected.size());
  for (const auto& c : j["coefficients"]) {
    const std::string term = c["term"];
    ASSERT_TRUE(expected.count(term)) << term;
    EXPECT_NEAR(c["estimate"].get<double>(), expected[term], 1e-9) << term;
  }
  auto grid = io::ReadCsvFile(dir / "fit" / "p_y_surface_grid.csv");
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->num_rows(), 25u);
  for (const char* file : {"p_y_coefficients.csv", "p_y_anova.csv", "p_y_anova_sequential.csv",
                           "p_y_fitted.csv", "p_y_report.txt"})
    EXPECT_TRUE(fs::exists(dir / "fit" / file)) << file;

  f.grid = 1;
  EXPECT_EQ(RunFit(f, nullptr).code(), StatusCode::kInvalidArgument);
  f.grid = 0;
  f.responses = "nope";
  EXPECT_FALSE(RunFit(f, nullptr).ok());
  f.factor.clear();
  EXPECT_EQ(RunFit(f, nullptr).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace soilbin::optimize
