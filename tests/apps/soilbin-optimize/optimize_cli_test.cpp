// soilbin-optimize end to end: the article's operating-point optimisation with its reported
// optimum evaluated, and problem-file errors with their file, line, column and exit code.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::ExpectClose;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;

std::string Optimize() { return BinaryPath("soilbin-optimize").string(); }
std::string Sample(const std::string& f) { return SampleDataPath("doe/" + f).string(); }

nlohmann::json ReadJson(const std::filesystem::path& p) {
  return nlohmann::json::parse(ReadFileToString(p).value());
}

TEST(OptimizeCliTest, HelpAndUsage) {
  std::string out;
  EXPECT_EQ(RunCommand(Optimize() + " --help", &out), 0);
  EXPECT_NE(out.find("--problem"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Optimize(), &out), 2) << out;  // --problem is required.
}

TEST(OptimizeCliTest, ArticleOptimisationAndItsReportedOptimum) {
  ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Optimize() + " --problem " + Sample("article_optimisation.json") + " -o " +
                           dir.path().string(),
                       &out),
            0)
      << out;
  const auto j = ReadJson(dir / "optimum.json");
  const auto& best = j["optimum"];
  EXPECT_NEAR(best["factors"]["speed_mm_s"].get<double>(), 395.7, 1.0);
  EXPECT_NEAR(best["factors"]["depth_mm"].get<double>(), 194.9, 1.0);
  EXPECT_NEAR(best["D"].get<double>(), 0.663, 0.002);
  // Limits default to the observed ranges of the measured means.
  EXPECT_EQ(j["fits"][0]["desirability"]["lower"].get<double>(), 36.2);
  EXPECT_EQ(j["fits"][0]["desirability"]["upper"].get<double>(), 140.3);
  EXPECT_EQ(j["fits"][1]["desirability"]["limits_from"], "observed range");
  // The article's 450 mm/s, 150 mm scores far lower on the same surfaces...
  EXPECT_LT(j["evaluated_points"][0]["D"].get<double>(), 0.4);
  // ...and its reported responses (36.2 N, 8550 mm²) would score D = 1, not 0.884.
  EXPECT_EQ(j["evaluated_responses"][0]["D"].get<double>(), 1.0);
  for (const char* f : {"desirability_grid.csv", "desirability_grid.dat", "desirability_contour.gp",
                        "local_optima.csv", "draft_N_anova.csv", "rupture_mm2_coefficients.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto grid = io::ReadCsvFile(dir / "desirability_grid.csv");
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->num_rows(), 101u * 101u);
  EXPECT_EQ(grid->header().back(), "D");
}

TEST(OptimizeCliTest, ProblemFileErrorsNameTheKey) {
  ScratchDir dir;
  std::string out;
  const auto bad = dir / "bad.json";
  std::ofstream(bad) << R"({"factors": [{"name": "speed_mm_s", "low": 350}],
    "responses": [{"name": "d", "data": ")"
                     << Sample("table6_draft.csv") << R"(", "goal": "minimize"}]})";
  EXPECT_EQ(
      RunCommand(Optimize() + " --problem " + bad.string() + " -o " + dir.path().string(), &out),
      1);
  EXPECT_NE(out.find("bad.json:1:14: factors[0]: give both 'low' and 'high'"), std::string::npos)
      << out;
  std::ofstream(bad) << R"({"factors": [{"name": "speed_mm_s"}],
    "responses": [{"name": "d", "data": ")"
                     << Sample("table6_draft.csv") << R"(", "column": "exp_mean_N",
                    "goal": "smallest"}]})";
  EXPECT_EQ(
      RunCommand(Optimize() + " --problem " + bad.string() + " -o " + dir.path().string(), &out),
      1);
  EXPECT_NE(out.find("responses[0].goal: expected one of minimize, minimise, maximize"),
            std::string::npos)
      << out;
  std::ofstream(bad) << R"({"factors": [{"name": "speed_mm_s", "weight": 2}], "responses": []})";
  EXPECT_EQ(
      RunCommand(Optimize() + " --problem " + bad.string() + " -o " + dir.path().string(), &out),
      1);
  EXPECT_NE(out.find("factors[0].weight: unknown key 'weight', expected one of: high, low, name"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("responses: expected a list with at least 1 item(s), found a list of 0"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace soilbin
