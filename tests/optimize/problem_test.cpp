#include "soilbin/optimize/problem.h"

#include <gtest/gtest.h>

#include <string>

#include "test_util.h"

namespace soilbin::optimize {
namespace {

TEST(OptimizeProblemTest, TheArticleProblemFile) {
  const auto p = LoadProblem(testing::SampleDataPath("doe/article_optimisation.json"));
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  ASSERT_EQ(p->factors.size(), 2u);
  EXPECT_EQ(p->factors[0].name, "speed_mm_s");
  EXPECT_DOUBLE_EQ(p->factors[1].low, 100.0);
  EXPECT_DOUBLE_EQ(p->factors[1].high, 250.0);
  EXPECT_TRUE(p->range_given[0]);
  ASSERT_EQ(p->responses.size(), 2u);
  const ResponseSpec& draft = p->responses[0];
  EXPECT_EQ(draft.column, "exp_mean_N");
  EXPECT_EQ(draft.desirability.goal, stats::Goal::kMinimize);
  EXPECT_EQ(p->responses[1].desirability.goal, stats::Goal::kMaximize);
  EXPECT_FALSE(draft.lower_given);  // Limits from the observed range.
  // Data paths are relative to the problem file.
  EXPECT_EQ(draft.data.filename(), "table6_draft.csv");
  EXPECT_EQ(draft.data.parent_path().filename(), "doe");
  EXPECT_EQ(p->options.starts, 20);
  EXPECT_EQ(p->grid_points, 101);
  EXPECT_EQ(p->grid_y, "depth_mm");
  ASSERT_EQ(p->evaluate.size(), 1u);
  EXPECT_EQ(p->evaluate[0], (std::vector<double>{450, 150}));
  ASSERT_EQ(p->evaluate_responses.size(), 1u);
  EXPECT_DOUBLE_EQ(p->evaluate_responses[0].at("rupture_mm2"), 8550.0);
}

TEST(OptimizeProblemTest, YamlDefaultsAndTarget) {
  const auto p = ParseProblem(
      "factors: [{name: x}]\n"
      "responses:\n"
      "  - {name: y, data: /abs/y.csv, goal: target, lower: 1, target: 2, upper: 3}\n",
      "p.yaml", /*syntax_json=*/false);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_FALSE(p->range_given[0]);
  const ResponseSpec& r = p->responses[0];
  EXPECT_EQ(r.data, "/abs/y.csv");
  EXPECT_EQ(r.column, "y");
  EXPECT_EQ(r.fit.order, stats::ModelOrder::kQuadratic);
  EXPECT_TRUE(r.lower_given && r.upper_given);
  EXPECT_DOUBLE_EQ(r.desirability.target, 2.0);
  EXPECT_DOUBLE_EQ(r.desirability.importance, 1.0);
}

TEST(OptimizeProblemTest, ErrorsNameFileLineColumnAndKey) {
  const std::string base = "factors: [{name: x, low: 0, high: 1}]\nresponses:\n";
  auto p = ParseProblem(base + "  - {name: y, data: y.csv, goal: target}\n", "p.yaml", false);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("p.yaml:3:5: responses[0]: missing key 'target'"),
            std::string::npos)
      << p.status().message();
  p = ParseProblem(base + "  - {name: y, data: y.csv, goal: max, importance: 0}\n", "p.yaml",
                   false);
  ASSERT_FALSE(p.ok());
  const std::string& m = p.status().message();
  EXPECT_NE(m.find("2 schema violation(s) (data_schema/optimize_problem.schema.json)"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("p.yaml:3:34: responses[0].goal: expected one of minimize"), std::string::npos)
      << m;
  EXPECT_NE(m.find("responses[0].importance: expected a number > 0, found 0"), std::string::npos)
      << m;
  p = ParseProblem(R"({"factors": [{"name": "x"}], "responses": [{"name": "y", "data": "y.csv",
      "goal": "minimize"}], "evaluate": [[1, 2]], "optimiser": {}})",
                   "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("p.json:2:51: optimiser: unknown key 'optimiser'"),
            std::string::npos)
      << p.status().message();
  p = ParseProblem(R"({"factors": [{"name": "x"}], "responses": [{"name": "y", "data": "y.csv",
      "goal": "minimize"}], "evaluate": [[1, 2]]})",
                   "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find(
                "p.json:2:42: evaluate[0]: each point needs 1 factor values, found 2"),
            std::string::npos)
      << p.status().message();
}

}  // namespace
}  // namespace soilbin::optimize
