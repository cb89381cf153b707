// Response-surface fits against R's lm / anova / drop1 (golden files made by
// tests/data/rsm/make_golden.R), plus refusals, elimination and the canonical analysis.
#include "soilbin/stats/response_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "soilbin/core/strings.h"
#include "test_util.h"

namespace soilbin::stats {
namespace {

using testing::ExpectClose;
using testing::TestDataPath;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Table ReadNumbers(const std::string& file) {
  std::ifstream in(TestDataPath("rsm/" + file));
  EXPECT_TRUE(in.good()) << file;
  Table t;
  std::string line;
  std::getline(in, line);
  for (auto f : Split(line, ',')) t.header.emplace_back(Trim(f));
  while (std::getline(in, line)) {
    if (Trim(line).empty()) continue;
    std::vector<double> row;
    for (auto f : Split(line, ',')) {
      const auto v = ParseDouble(f);
      EXPECT_TRUE(v.has_value()) << file << ": " << line;
      row.push_back(v.value_or(NAN));
    }
    t.rows.push_back(row);
  }
  return t;
}

std::map<std::string, double> ReadGolden(const std::string& file) {
  std::ifstream in(TestDataPath("rsm/" + file));
  EXPECT_TRUE(in.good()) << file;
  std::map<std::string, double> m;
  std::string line;
  std::getline(in, line);  // key,value
  while (std::getline(in, line)) {
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) continue;
    const auto v = ParseDouble(line.substr(comma + 1));
    EXPECT_TRUE(v.has_value()) << line;
    m[line.substr(0, comma)] = v.value_or(NAN);
  }
  return m;
}

struct GoldenCase {
  std::string name;
  std::vector<double> low, high;
};

const std::vector<GoldenCase>& Cases() {
  static const std::vector<GoldenCase> cases = {
      {"table3_synthetic", {1e6, 0.10, 0.01, 0.00, 0.00}, {1e7, 0.60, 0.60, 0.01, 1.00}},
      {"draft_exp_mean_N", {350, 100}, {450, 250}},
      {"draft_dem_mean_N", {350, 100}, {450, 250}},
      {"rupture_exp_mean_mm2", {350, 100}, {450, 250}},
      {"rupture_dem_mean_mm2", {350, 100}, {450, 250}},
      {"ccd3_rotatable", {10, 0.2, 100}, {20, 0.4, 300}},
      {"bbd3", {-1, -1, -1}, {1, 1, 1}},
  };
  return cases;
}

// Largest relative deviation from R seen per kind of quantity, printed at the end.
std::map<std::string, double>& MaxDeviation() {
  static std::map<std::string, double> m;
  return m;
}

void Compare(const std::string& what, const std::string& kind, double actual, double expected) {
  // Relative 1e-8; the absolute floor only matters for quantities that are zero in exact
  // arithmetic (R and Eigen then both return rounding noise near 1e-13).
  ExpectClose(actual, expected, 1e-11, 1e-8, what);
  if (std::abs(expected) > 1e-9) {
    double& m = MaxDeviation()[kind];
    m = std::max(m, std::abs(actual - expected) / std::abs(expected));
  }
}

const AnovaRow* FindRow(const std::vector<AnovaRow>& rows, const std::string& source) {
  for (const auto& r : rows)
    if (r.source == source) return &r;
  return nullptr;
}

class RGoldenTest : public ::testing::TestWithParam<std::tuple<int, ModelOrder>> {};

TEST_P(RGoldenTest, AgreesWithRLmAnovaDrop1) {
  const GoldenCase& c = Cases()[std::get<0>(GetParam())];
  const ModelOrder order = std::get<1>(GetParam());
  const Table data = ReadNumbers(c.name + ".data.csv");
  const auto golden = ReadGolden(c.name + "." + ToString(order) + ".golden.csv");
  ASSERT_FALSE(golden.empty());
  const int k = static_cast<int>(c.low.size());
  std::vector<Factor> factors;
  for (int j = 0; j < k; ++j) factors.push_back({data.header[j], "", c.low[j], c.high[j]});
  Eigen::MatrixXd x(data.rows.size(), k);
  Eigen::VectorXd y(data.rows.size());
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    for (int j = 0; j < k; ++j) x(i, j) = data.rows[i][j];
    y(i) = data.rows[i][k];
  }
  FitOptions options;
  options.order = order;
  const auto fit = FitResponseSurface(factors, x, y, options);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();

  int checked = 0;
  for (const auto& [key, expected] : golden) {
    const auto parts = Split(key, '.');
    const std::string what = c.name + " " + ToString(order) + " " + key;
    double actual = NAN;
    std::string kind;
    if (parts[0] == "coef") {
      const std::string term(parts[1]);
      const auto it = std::find_if(fit->coefficient_table.begin(), fit->coefficient_table.end(),
                                   [&](const CoefficientRow& r) { return r.term == term; });
      ASSERT_NE(it, fit->coefficient_table.end()) << what;
      const std::string_view q = parts[2];
      actual = q == "estimate" ? it->estimate
               : q == "se"     ? it->std_error
               : q == "t"      ? it->t_value
                               : it->p_value;
      kind = q == "estimate" ? "coefficient" : q == "se" ? "std error" : q == "t" ? "t" : "p-value";
    } else if (parts[0] == "seq" || parts[0] == "partial") {
      const auto& rows = parts[0] == "seq" ? fit->anova_sequential : fit->anova_partial;
      const AnovaRow* row = FindRow(rows, std::string(parts[1]));
      ASSERT_NE(row, nullptr) << what;
      const std::string_view q = parts[2];
      if (q == "ss") actual = row->sum_sq, kind = "sum of squares";
      if (q == "df") actual = row->df, kind = "df";
      if (q == "f") actual = row->f_value.value_or(NAN), kind = "F";
      if (q == "p") actual = row->p_value.value_or(NAN), kind = "p-value";
    } else if (parts[0] == "model") {
      const std::string_view q = parts[1];
      actual = q == "ss"   ? fit->model.sum_sq
               : q == "df" ? fit->model.df
               : q == "f"  ? fit->model.f_value.value_or(NAN)
                           : fit->model.p_value.value_or(NAN);
      kind = q == "ss" ? "sum of squares" : q == "p" ? "p-value" : q == "f" ? "F" : "df";
    } else if (parts[0] == "lof" || parts[0] == "pe") {
      const auto& row = parts[0] == "lof" ? fit->lack_of_fit : fit->pure_error;
      ASSERT_TRUE(row.has_value()) << what;
      const std::string_view q = parts[1];
      actual = q == "ss"   ? row->sum_sq
               : q == "df" ? row->df
               : q == "f"  ? row->f_value.value_or(NAN)
                           : row->p_value.value_or(NAN);
      kind = q == "ss" ? "sum of squares" : q == "p" ? "p-value" : q == "f" ? "F" : "df";
    } else if (key == "r2" || key == "adj_r2" || key == "pred_r2") {
      actual = key == "r2"       ? fit->r_squared
               : key == "adj_r2" ? fit->adj_r_squared
                                 : fit->pred_r_squared.value_or(NAN);
      kind = "R²";
    } else if (key == "sigma") {
      actual = fit->sigma, kind = "sigma";
    } else if (key == "press") {
      actual = fit->press.value_or(NAN), kind = "PRESS";
    } else if (parts[0] == "stationary" || parts[0] == "eigen") {
      ASSERT_TRUE(fit->stationary.has_value()) << what;
      ASSERT_FALSE(fit->stationary->coded.empty()) << what;
      if (parts[0] == "eigen") {
        actual = fit->stationary->eigenvalues(std::stoi(std::string(parts[1])) - 1);
      } else if (parts[1] == "predicted") {
        actual = fit->stationary->predicted;
      } else {
        actual = fit->stationary->coded[std::stoi(std::string(parts[1].substr(1))) - 1];
      }
      kind = "stationary point";
    } else {
      ADD_FAILURE() << "unknown golden key " << key;
      continue;
    }
    Compare(what, kind, actual, expected);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(golden.size()));
  // Fits without replicates must not invent a lack-of-fit test.
  if (!golden.count("pe.ss")) {
    EXPECT_FALSE(fit->pure_error.has_value());
  }
}

INSTANTIATE_TEST_SUITE_P(RsmGolden, RGoldenTest,
                         ::testing::Combine(::testing::Range(0, 7),
                                            ::testing::Values(ModelOrder::kLinear,
                                                              ModelOrder::kInteraction,
                                                              ModelOrder::kQuadratic)),
                         [](const ::testing::TestParamInfo<RGoldenTest::ParamType>& info) {
                           std::string order = ToString(std::get<1>(info.param));
                           if (order == "2fi") order = "twofi";
                           return Cases()[std::get<0>(info.param)].name + "_" + order;
                         });

// Runs after the golden cases in the same binary (alphabetical suites are not guaranteed, so it
// only reports; the 1e-8 bound itself is asserted per value above).
class DeviationReporter : public ::testing::Environment {
 public:
  void TearDown() override {
    for (const auto& [kind, dev] : MaxDeviation())
      std::cout << "max relative deviation from R, " << kind << ": " << dev << "\n";
  }
};
const auto* const kReporter = ::testing::AddGlobalTestEnvironment(new DeviationReporter);

std::vector<Factor> Unit(int k) {
  std::vector<Factor> f;
  for (int j = 0; j < k; ++j) f.push_back({FactorLetter(j), "", -1, 1});
  return f;
}

TEST(ResponseSurfaceTest, ExactPolynomialIsRecovered) {
  // y = 3 + 2A − B + 0.5AB − 1.5A² + B² on a 3² grid plus a centre replicate: exact coefficients,
  // zero residual, R² = 1.
  std::vector<std::vector<double>> pts;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) pts.push_back({a, b});
  pts.push_back({0, 0});
  Eigen::MatrixXd x(pts.size(), 2);
  Eigen::VectorXd y(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double a = pts[i][0], b = pts[i][1];
    x(i, 0) = a;
    x(i, 1) = b;
    y(i) = 3 + 2 * a - b + 0.5 * a * b - 1.5 * a * a + b * b;
  }
  const auto fit = FitResponseSurface(Unit(2), x, y);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  const std::vector<double> expected = {3, 2, -1, 0.5, -1.5, 1};
  for (int j = 0; j < 6; ++j) ExpectClose(fit->coefficients(j), expected[j], 1e-12);
  ExpectClose(fit->r_squared, 1.0, 1e-12);
  ExpectClose(fit->PredictCoded({0.3, -0.2}), 3 + 0.6 + 0.2 + 0.5 * 0.3 * -0.2 - 1.5 * 0.09 + 0.04,
              1e-12);
  // Saddle (eigenvalues of B = [[−1.5, 0.25], [0.25, 1]] have opposite signs).
  ASSERT_TRUE(fit->stationary.has_value());
  EXPECT_EQ(fit->stationary->nature, StationaryNature::kSaddle);
  EXPECT_EQ(fit->term_names[3], "AB");
  EXPECT_EQ(fit->term_names[4], "A^2");
}

TEST(ResponseSurfaceTest, NaturalUnitsAreCodedByTheFactorRange) {
  // y = 10 + 4·x_coded on speed ∈ [350, 450]: the coded slope is 4 whatever the natural scale.
  const std::vector<Factor> f = {{"speed", "mm/s", 350, 450}};
  Eigen::MatrixXd x(5, 1);
  x << 350, 375, 400, 425, 450;
  Eigen::VectorXd y(5);
  for (int i = 0; i < 5; ++i) y(i) = 10 + 4 * (x(i, 0) - 400) / 50 + (i % 2 ? 0.1 : -0.1);
  FitOptions o;
  o.order = ModelOrder::kLinear;
  const auto fit = FitResponseSurface(f, x, y, o);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  ExpectClose(fit->coefficients(1), 4.0, 0.05);
  ExpectClose(fit->PredictNatural({400}), fit->coefficients(0), 1e-12);
}

TEST(ResponseSurfaceTest, TwoLevelDesignRefusesQuadraticNamingTheAliases) {
  // A 2² factorial with centre points: A² and B² are 1 at every corner and 0 at the centre, so
  // their columns are identical and a two-level design cannot tell the curvatures apart.
  Eigen::MatrixXd x(5, 2);
  x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0;
  Eigen::VectorXd y(5);
  y << 1, 2, 3, 4, 2.5;
  const auto fit = FitResponseSurface(Unit(2), x, y);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), StatusCode::kFailedPrecondition);
  // 5 runs for 6 terms is refused first.
  EXPECT_NE(fit.status().message().find("5 runs cannot support a model with 6 terms"),
            std::string::npos)
      << fit.status().message();

  // With more centre points the run count suffices and the aliasing itself is named.
  Eigen::MatrixXd x2(8, 2);
  x2 << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0;
  Eigen::VectorXd y2(8);
  y2 << 1, 2, 3, 4, 2.5, 2.4, 2.6, 2.5;
  const auto fit2 = FitResponseSurface(Unit(2), x2, y2);
  ASSERT_FALSE(fit2.ok());
  EXPECT_NE(fit2.status().message().find("B^2 is aliased with A^2"), std::string::npos)
      << fit2.status().message();
  // Without A², B², the 2FI model is fine on the same runs.
  FitOptions o;
  o.order = ModelOrder::kInteraction;
  EXPECT_TRUE(FitResponseSurface(Unit(2), x2, y2, o).ok());
  SOILBIN_EXPECT_OK(CheckModelSupported(Unit(2), x2, o));
}

TEST(ResponseSurfaceTest, ResolutionThreeFractionNamesTheMainEffectAlias) {
  // 2^(3−1) with C = AB, replicated centre points: the 2FI model has AB aliased with C.
  Eigen::MatrixXd x(8, 3);
  x << -1, -1, 1, 1, -1, -1, -1, 1, -1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  FitOptions o;
  o.order = ModelOrder::kInteraction;
  const Status s = CheckModelSupported(Unit(3), x, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("AB is aliased with C (AB = 1·C)"), std::string::npos) << s.message();
}

TEST(ResponseSurfaceTest, RejectsNonFiniteResponseAndSizeMismatch) {
  Eigen::MatrixXd x(4, 1);
  x << -1, 0, 1, 0.5;
  Eigen::VectorXd y(4);
  y << 1, NAN, 3, 2;
  FitOptions o;
  o.order = ModelOrder::kLinear;
  const auto a = FitResponseSurface(Unit(1), x, y, o, "draft");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("run 2: response 'draft'"), std::string::npos);
  const auto b = FitResponseSurface(Unit(1), x, Eigen::VectorXd::Ones(3), o);
  EXPECT_FALSE(b.ok());
}

TEST(ResponseSurfaceTest, BackwardEliminationDropsNoiseTermsKeepingHierarchy) {
  // 3² grid with replicates; truth y = 5 + 3A + 2B² (no B, no AB, no A²). With hierarchy B stays
  // because B² stays; AB and A² go.
  std::vector<std::vector<double>> pts;
  for (int rep = 0; rep < 2; ++rep)
    for (double a : {-1.0, 0.0, 1.0})
      for (double b : {-1.0, 0.0, 1.0}) pts.push_back({a, b});
  Eigen::MatrixXd x(pts.size(), 2);
  Eigen::VectorXd y(pts.size());
  const double noise[] = {0.05,  -0.03, 0.02,  -0.04, 0.01,  0.03, -0.02, 0.04, -0.01,
                          -0.05, 0.02,  -0.01, 0.03,  -0.02, 0.04, -0.03, 0.01, 0.02};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x(i, 0) = pts[i][0];
    x(i, 1) = pts[i][1];
    y(i) = 5 + 3 * pts[i][0] + 2 * pts[i][1] * pts[i][1] + noise[i];
  }
  FitOptions o;
  o.backward_elimination = true;
  o.alpha_to_remove = 0.05;
  const auto fit = FitResponseSurface(Unit(2), x, y, o);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  EXPECT_EQ(fit->term_names, (std::vector<std::string>{"intercept", "A", "B", "B^2"}));
  ASSERT_EQ(fit->removed_terms.size(), 2u);
  ExpectClose(fit->coefficients(1), 3.0, 0.05);
  ExpectClose(fit->coefficients(3), 2.0, 0.05);
  // Without hierarchy B (true coefficient 0) goes as well.
  o.hierarchical = false;
  const auto flat = FitResponseSurface(Unit(2), x, y, o);
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->term_names, (std::vector<std::string>{"intercept", "A", "B^2"}));
}

TEST(ResponseSurfaceTest, StationaryMaximumOfAConcaveSurface) {
  // y = 10 − (A − 0.2)² − 2(B + 0.3)²: maximum 10 at (0.2, −0.3), eigenvalues −2, −1.
  std::vector<std::vector<double>> pts;
  for (double a : {-1.0, -0.5, 0.0, 0.5, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) pts.push_back({a, b});
  Eigen::MatrixXd x(pts.size(), 2);
  Eigen::VectorXd y(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x(i, 0) = pts[i][0];
    x(i, 1) = pts[i][1];
    y(i) = 10 - std::pow(pts[i][0] - 0.2, 2) - 2 * std::pow(pts[i][1] + 0.3, 2) +
           (i % 3 == 0 ? 1e-3 : -5e-4);
  }
  std::vector<Factor> f = {{"speed", "mm/s", 350, 450}, {"depth", "mm", 100, 250}};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x(i, 0) = f[0].ToNatural(pts[i][0]);
    x(i, 1) = f[1].ToNatural(pts[i][1]);
  }
  const auto fit = FitResponseSurface(f, x, y);
  ASSERT_TRUE(fit.ok());
  ASSERT_TRUE(fit->stationary.has_value());
  const auto& sp = *fit->stationary;
  EXPECT_EQ(sp.nature, StationaryNature::kMaximum);
  EXPECT_TRUE(sp.inside_region);
  ExpectClose(sp.coded[0], 0.2, 2e-3);
  ExpectClose(sp.coded[1], -0.3, 2e-3);
  ExpectClose(sp.natural[0], 410, 0.2);
  ExpectClose(sp.natural[1], 152.5, 0.2);
  ExpectClose(sp.eigenvalues(0), -2, 1e-2);
  ExpectClose(sp.eigenvalues(1), -1, 1e-2);
  ExpectClose(sp.predicted, 10, 1e-2);
}

TEST(ResponseSurfaceTest, SurfaceGridFollowsTheTruePolynomial) {
  // y = 3 + 2A − B + 0.5AB + C² on a 3³ grid (exact), then gridded over A × B at C = 0.5 natural.
  const std::vector<Factor> f = {{"a", "", 0, 10}, {"b", "", -5, 5}, {"c", "", 0, 1}};
  Eigen::MatrixXd x(27, 3);
  Eigen::VectorXd y(27);
  int i = 0;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0})
      for (double c : {-1.0, 0.0, 1.0}) {
        x.row(i) << f[0].ToNatural(a), f[1].ToNatural(b), f[2].ToNatural(c);
        y(i) = 3 + 2 * a - b + 0.5 * a * b + c * c + 1e-9 * (i % 3);
        ++i;
      }
  const auto fit = FitResponseSurface(f, x, y);
  ASSERT_TRUE(fit.ok());
  const auto g = EvaluateSurfaceGrid(*fit, 0, 1, 5, 3, {0, 0, 0.75});
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  ASSERT_EQ(g->predicted.size(), 15u);
  EXPECT_EQ(g->x.front(), 0.0);
  EXPECT_EQ(g->x.back(), 10.0);
  EXPECT_EQ(g->y[1], 0.0);
  for (std::size_t iy = 0; iy < 3; ++iy)
    for (std::size_t ix = 0; ix < 5; ++ix) {
      const double a = f[0].ToCoded(g->x[ix]), b = f[1].ToCoded(g->y[iy]), c = 0.5;
      ExpectClose(g->predicted[iy * 5 + ix], 3 + 2 * a - b + 0.5 * a * b + c * c, 1e-7);
      EXPECT_GE(g->std_error[iy * 5 + ix], 0.0);
    }
  EXPECT_FALSE(EvaluateSurfaceGrid(*fit, 0, 0, 5, 5, {0, 0, 0}).ok());
}

TEST(ResponseSurfaceTest, OptionsValidation) {
  FitOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.alpha_to_remove = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("alpha_to_remove"), std::string::npos);
  EXPECT_EQ(ModelOrderFromString("2fi").value(), ModelOrder::kInteraction);
  EXPECT_FALSE(ModelOrderFromString("cubic").ok());
}

}  // namespace
}  // namespace soilbin::stats
