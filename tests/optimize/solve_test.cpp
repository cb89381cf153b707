#include "soilbin/optimize/solve.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::optimize {
namespace {

// One factor, y = (x - 3)^2 + 1 sampled exactly: a quadratic surface fits it exactly, so the
// "minimize" optimum is x = 3 (y = 1, d = 1) and a target of y = 5 is met at x = 1 or x = 5.
TEST(OptimizeSolveTest, OneFactorQuadraticHasItsKnownOptimum) {
  testing::ScratchDir dir;
  std::string csv = "x,y\n";
  for (int x = 0; x <= 6; ++x)
    csv += std::to_string(x) + "," + std::to_string((x - 3) * (x - 3) + 1) + "\n";
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "data.csv", csv));
  auto p = ParseProblem(
      "factors: [{name: x, low: 0, high: 6}]\n"
      "responses: [{name: y, data: data.csv, goal: minimize}]\n"
      "optimizer: {starts: 5, seed: 3}\n",
      dir / "p.yaml", /*syntax_json=*/false);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  std::ostringstream reports;
  SolveOptions o;
  o.out_dir = dir / "out";
  o.problem_name = "p.yaml";
  o.fit_reports = &reports;
  SOILBIN_ASSERT_OK(SolveAndWrite(*p, o));
  const auto j = nlohmann::json::parse(ReadFileToString(dir / "out/optimum.json").value());
  EXPECT_NEAR(j["optimum"]["factors"]["x"].get<double>(), 3.0, 1e-3);
  EXPECT_NEAR(j["optimum"]["predicted"]["y"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["optimum"]["D"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["problem"], "p.yaml");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_NEAR(j["fits"][0]["r_squared"].get<double>(), 1.0, 1e-12);
  EXPECT_FALSE(reports.str().empty());
  // One factor: no contour grid.
  EXPECT_FALSE(std::filesystem::exists(dir / "out/desirability_grid.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/y_anova.csv"));

  p->responses[0].desirability.goal = stats::Goal::kTarget;
  p->responses[0].desirability.target = 5.0;
  SOILBIN_ASSERT_OK(SolveAndWrite(*p, o));
  const auto t = nlohmann::json::parse(ReadFileToString(dir / "out/optimum.json").value());
  EXPECT_NEAR(std::abs(t["optimum"]["factors"]["x"].get<double>() - 3.0), 2.0, 1e-3);
  EXPECT_NEAR(t["optimum"]["D"].get<double>(), 1.0, 1e-6);

  p->grid_points = 1;
  EXPECT_EQ(SolveAndWrite(*p, o).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace soilbin::optimize
