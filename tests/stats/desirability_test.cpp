// Derringer–Suich desirabilities against hand-computed values, and the multi-start optimiser
// against optima known in closed form and against a dense brute-force grid.
#include "soilbin/stats/desirability.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>

#include "soilbin/core/strings.h"
#include "soilbin/stats/optimize.h"
#include "test_util.h"

namespace soilbin::stats {
namespace {

using testing::ExpectClose;

DesirabilitySpec Spec(Goal goal, double lower, double upper, double shape = 1.0) {
  DesirabilitySpec s;
  s.goal = goal;
  s.lower = lower;
  s.upper = upper;
  s.shape = shape;
  return s;
}

TEST(DesirabilityTest, MaximiseAtLimitsAndExponents) {
  const auto s = Spec(Goal::kMaximize, 2, 10);
  EXPECT_EQ(Desirability(s, 1), 0.0);
  EXPECT_EQ(Desirability(s, 2), 0.0);
  EXPECT_EQ(Desirability(s, 6), 0.5);
  EXPECT_EQ(Desirability(s, 10), 1.0);
  EXPECT_EQ(Desirability(s, 11), 1.0);
  EXPECT_DOUBLE_EQ(Desirability(Spec(Goal::kMaximize, 2, 10, 2.0), 6), 0.25);
  EXPECT_DOUBLE_EQ(Desirability(Spec(Goal::kMaximize, 2, 10, 0.5), 6), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(Desirability(Spec(Goal::kMaximize, 2, 10, 3.0), 8), 0.421875);  // 0.75³
}

TEST(DesirabilityTest, MinimiseAtLimitsAndExponents) {
  const auto s = Spec(Goal::kMinimize, 2, 10);
  EXPECT_EQ(Desirability(s, 0), 1.0);
  EXPECT_EQ(Desirability(s, 2), 1.0);
  EXPECT_EQ(Desirability(s, 4), 0.75);
  EXPECT_EQ(Desirability(s, 10), 0.0);
  EXPECT_EQ(Desirability(s, 20), 0.0);
  EXPECT_DOUBLE_EQ(Desirability(Spec(Goal::kMinimize, 2, 10, 2.0), 4), 0.5625);
}

TEST(DesirabilityTest, TwoSidedTargetWithDifferentRampExponents) {
  DesirabilitySpec s = Spec(Goal::kTarget, 0, 10);
  s.target = 4;
  s.upper_shape = 2;
  EXPECT_EQ(Desirability(s, -1), 0.0);
  EXPECT_EQ(Desirability(s, 0), 0.0);
  EXPECT_EQ(Desirability(s, 2), 0.5);
  EXPECT_EQ(Desirability(s, 4), 1.0);
  EXPECT_DOUBLE_EQ(Desirability(s, 7), 0.25);  // ((10 − 7)/(10 − 4))²
  EXPECT_EQ(Desirability(s, 10), 0.0);
  EXPECT_EQ(Desirability(s, 11), 0.0);
  // The article's calibration targets (issue 9): repose 34.4° within ±10 %.
  DesirabilitySpec repose = Spec(Goal::kTarget, 34.4 * 0.9, 34.4 * 1.1);
  repose.target = 34.4;
  ExpectClose(Desirability(repose, 34.4 * 1.05), 0.5, 1e-12);
}

TEST(DesirabilityTest, InRangeIsAStep) {
  const auto s = Spec(Goal::kInRange, 1, 2);
  EXPECT_EQ(Desirability(s, 0.99), 0.0);
  EXPECT_EQ(Desirability(s, 1.5), 1.0);
  EXPECT_EQ(Desirability(s, 2.01), 0.0);
}

TEST(DesirabilityTest, OverallIsTheWeightedGeometricMeanOfEq3) {
  const auto dmax = Spec(Goal::kMaximize, 0, 1);
  auto dmin = Spec(Goal::kMinimize, 0, 1);
  // d = 0.25 and 1: D = √0.25 = 0.5 with equal weights.
  ExpectClose(OverallDesirability({dmax, dmin}, {0.25, 0.0}).value(), 0.5, 1e-15);
  // Importances 1 and 3: D = (0.25¹ · 1³)^(1/4).
  dmin.importance = 3;
  ExpectClose(OverallDesirability({dmax, dmin}, {0.25, 0.0}).value(), std::pow(0.25, 0.25), 1e-15);
  // d = 0.64 and 0.25, importance 1 and 1: √(0.16) = 0.4.
  dmin.importance = 1;
  ExpectClose(OverallDesirability({dmax, dmin}, {0.64, 0.75}).value(), 0.4, 1e-15);
  // One unacceptable response makes the whole unacceptable.
  EXPECT_EQ(OverallDesirability({dmax, dmin}, {0.9, 1.0}).value(), 0.0);
  EXPECT_FALSE(OverallDesirability({dmax}, {0.1, 0.2}).ok());
}

TEST(DesirabilityTest, TheArticlesReportedOptimumWouldScoreOneNot0884) {
  // Limits at the observed ranges of Tables 6 and 7 (measured means): draft 36.2–140.3 N,
  // rupture 2216.0–8169.2 mm². The article's optimum reports draft 36.2 N (the minimum) and
  // rupture 8.55e3 mm² (above the maximum): both desirabilities are 1, so D = 1, not 0.884.
  const auto draft = Spec(Goal::kMinimize, 36.2, 140.3);
  const auto rupture = Spec(Goal::kMaximize, 2216.0, 8169.2);
  EXPECT_EQ(OverallDesirability({draft, rupture}, {36.2, 8550.0}).value(), 1.0);
  // The measured values at 450 mm/s, 150 mm (108.7 N, 3845.3 mm²):
  const double d1 = (140.3 - 108.7) / (140.3 - 36.2);
  const double d2 = (3845.3 - 2216.0) / (8169.2 - 2216.0);
  ExpectClose(OverallDesirability({draft, rupture}, {108.7, 3845.3}).value(), std::sqrt(d1 * d2),
              1e-15);
}

TEST(DesirabilityTest, SpecValidation) {
  std::string error;
  auto s = Spec(Goal::kMaximize, 5, 5);
  EXPECT_FALSE(s.IsValid(&error));
  s = Spec(Goal::kTarget, 0, 10);
  s.target = 10;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("target"), std::string::npos);
  s = Spec(Goal::kMaximize, 0, 1, 0.0);
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_EQ(GoalFromString("minimise").value(), Goal::kMinimize);
  EXPECT_FALSE(GoalFromString("smaller").ok());
}

// Fits an exact polynomial response on a 5 × 5 grid over two unit factors.
ResponseSurface ExactSurface(const std::function<double(double, double)>& f, const char* name) {
  std::vector<Factor> factors = {{"a", "", -1, 1}, {"b", "", -1, 1}};
  Eigen::MatrixXd x(25, 2);
  Eigen::VectorXd y(25);
  int i = 0;
  for (double a = -1; a <= 1.01; a += 0.5)
    for (double b = -1; b <= 1.01; b += 0.5, ++i) {
      x(i, 0) = a;
      x(i, 1) = b;
      // Tiny deterministic wiggle so the residual variance is not exactly zero.
      y(i) = f(a, b) + 1e-9 * ((i * 7) % 5 - 2);
    }
  auto fit = FitResponseSurface(factors, x, y, {}, name);
  SOILBIN_CHECK(fit.ok()) << fit.status().ToString();
  return std::move(fit).value();
}

TEST(OptimizeTest, KnownOptimumWithImportances) {
  // y1 = 10 + 5a − 2b² maximised on [5, 15], y2 = 10 + 5a minimised on [5, 15]. At b = 0:
  // d1 = (1 + a)/2, d2 = (1 − a)/2; with importances 3 and 1, 3 log(1 + a) + log(1 − a) peaks at
  // a = 1/2, D = (0.75³ · 0.25)^(1/4).
  const auto s1 = ExactSurface([](double a, double b) { return 10 + 5 * a - 2 * b * b; }, "y1");
  const auto s2 = ExactSurface([](double a, double) { return 10 + 5 * a; }, "y2");
  auto d1 = Spec(Goal::kMaximize, 5, 15);
  auto d2 = Spec(Goal::kMinimize, 5, 15);
  d1.importance = 3;
  const auto r = MaximizeDesirability({&s1, &s2}, {d1, d2});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectClose(r->best.coded[0], 0.5, 1e-5);
  ExpectClose(r->best.coded[1], 0.0, 1e-4);
  ExpectClose(r->best.overall, std::pow(0.75 * 0.75 * 0.75 * 0.25, 0.25), 1e-8);
  // Equal importances: a = 0, D = 0.5.
  d1.importance = 1;
  const auto r2 = MaximizeDesirability({&s1, &s2}, {d1, d2});
  ASSERT_TRUE(r2.ok());
  ExpectClose(r2->best.coded[0], 0.0, 1e-5);
  ExpectClose(r2->best.overall, 0.5, 1e-8);
}

TEST(OptimizeTest, OptimumOnTheBoundaryAndPlateauTieBreak) {
  // Maximise y = a on [−2, 0.5]: d = 1 wherever a ≥ 0.5, so every such point ties at D = 1; the
  // tie goes to the point nearest the centre: a = 0.5, b = 0.
  const auto s = ExactSurface([](double a, double) { return a; }, "y");
  const auto r = MaximizeDesirability({&s}, {Spec(Goal::kMaximize, -2, 0.5)});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->best.overall, 1.0);
  ExpectClose(r->best.coded[0], 0.5, 1e-3);
  ExpectClose(r->best.coded[1], 0.0, 1e-3);
  // Minimise y = a + b on [−2, 2]: the corner (−1, −1), D = 1 exactly at the limit.
  const auto s2 = ExactSurface([](double a, double b) { return a + b; }, "y");
  const auto r2 = MaximizeDesirability({&s2}, {Spec(Goal::kMinimize, -2, 2)});
  ASSERT_TRUE(r2.ok());
  ExpectClose(r2->best.coded[0], -1.0, 1e-9);
  ExpectClose(r2->best.coded[1], -1.0, 1e-9);
}

TEST(OptimizeTest, MismatchedFactorsAreRefused) {
  const auto s = ExactSurface([](double a, double) { return a; }, "y");
  ResponseSurface other = s;
  other.factors[0].high = 2;
  const auto r = MaximizeDesirability({&s, &other},
                                      {Spec(Goal::kMaximize, 0, 1), Spec(Goal::kMaximize, 0, 1)});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("share the factors"), std::string::npos);
  OptimizeOptions o;
  o.starts = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
}

// The article's Tables 6 and 7: quadratic surfaces in speed and depth, limits at the observed
// ranges, draft minimised and rupture maximised with equal weights.
struct Article {
  ResponseSurface draft, rupture;
  DesirabilitySpec d_draft, d_rupture;
};

Article FitArticle(const std::string& draft_col, const std::string& rupture_col) {
  auto read = [](const std::string& file, const std::string& col) {
    std::ifstream in(testing::SampleDataPath("doe/" + file));
    std::string line;
    std::getline(in, line);
    const auto header = Split(line, ',');
    std::size_t ci = 0;
    for (std::size_t j = 0; j < header.size(); ++j)
      if (header[j] == col) ci = j;
    std::vector<std::array<double, 3>> rows;
    while (std::getline(in, line)) {
      const auto f = Split(line, ',');
      rows.push_back(
          {ParseDouble(f[0]).value(), ParseDouble(f[1]).value(), ParseDouble(f[ci]).value()});
    }
    return rows;
  };
  const std::vector<Factor> factors = {{"speed_mm_s", "mm/s", 350, 450},
                                       {"depth_mm", "mm", 100, 250}};
  auto fit = [&](const std::string& file, const std::string& col, DesirabilitySpec* spec) {
    const auto rows = read(file, col);
    Eigen::MatrixXd x(rows.size(), 2);
    Eigen::VectorXd y(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      x(i, 0) = rows[i][0];
      x(i, 1) = rows[i][1];
      y(i) = rows[i][2];
    }
    spec->lower = y.minCoeff();
    spec->upper = y.maxCoeff();
    return FitResponseSurface(factors, x, y, {}, col).value();
  };
  Article a;
  a.d_draft.goal = Goal::kMinimize;
  a.d_rupture.goal = Goal::kMaximize;
  a.draft = fit("table6_draft.csv", draft_col, &a.d_draft);
  a.rupture = fit("table7_rupture.csv", rupture_col, &a.d_rupture);
  return a;
}

void CheckArticle(const Article& a) {
  const auto r = MaximizeDesirability({&a.draft, &a.rupture}, {a.d_draft, a.d_rupture});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // Independent check: no point of a dense 301 × 301 grid beats the optimiser.
  const auto grid = EvaluateDesirabilityGrid({&a.draft, &a.rupture}, {a.d_draft, a.d_rupture}, 0, 1,
                                             301, 301, r->best.natural);
  ASSERT_TRUE(grid.ok());
  double grid_best = 0;
  for (const auto& p : grid->points) grid_best = std::max(grid_best, p.overall);
  EXPECT_GE(r->best.overall, grid_best - 1e-12);
  EXPECT_LT(r->best.overall - grid_best, 1e-3);  // And the grid gets close to it.
  // Not the article's 450 mm/s, 150 mm, D = 0.884: an interior point near 395 mm/s, ~200 mm.
  EXPECT_NEAR(r->best.natural[0], 395, 10);
  EXPECT_NEAR(r->best.natural[1], 197, 10);
  EXPECT_NEAR(r->best.overall, 0.66, 0.03);
  const auto reported =
      EvaluateDesirability({&a.draft, &a.rupture}, {a.d_draft, a.d_rupture}, {450, 150});
  ASSERT_TRUE(reported.ok());
  EXPECT_LT(reported->overall, 0.4);  // 0.35 on either column set.
  std::cout << "article optimum: speed " << r->best.natural[0] << " mm/s, depth "
            << r->best.natural[1] << " mm, D " << r->best.overall
            << "; at 450 mm/s, 150 mm D = " << reported->overall << "\n";
}

TEST(OptimizeTest, ArticleMeasuredTablesGiveAnInteriorOptimum) {
  CheckArticle(FitArticle("exp_mean_N", "exp_mean_mm2"));
}

TEST(OptimizeTest, ArticleDemColumnsGiveTheSameOptimum) {
  CheckArticle(FitArticle("dem_mean_N", "dem_mean_mm2"));
}

}  // namespace
}  // namespace soilbin::stats
