// Designs of experiments: the article's Table 3 as a set, and the defining properties of every
// design family (orthogonality, balance, strata), checked against theory.
#include "soilbin/stats/design.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <set>

#include "soilbin/core/strings.h"
#include "test_util.h"

namespace soilbin::stats {
namespace {

using testing::ExpectClose;

std::vector<Factor> Table2Factors() {
  // The article's Table 2 limits.
  return {{"shear_modulus_pa", "Pa", 1e6, 1e7},
          {"static_friction", "-", 0.10, 0.60},
          {"rolling_friction", "-", 0.01, 0.60},
          {"pull_off_force_n", "N", 0.00, 0.01},
          {"surface_energy_j_m2", "J/m2", 0.00, 1.00}};
}

Eigen::MatrixXd ReadTable3() {
  std::ifstream in(testing::SampleDataPath("doe/table3_ccd.csv"));
  EXPECT_TRUE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (Trim(line).empty()) continue;
    const auto f = Split(line, ',');
    std::vector<double> r;
    for (std::size_t j = 1; j < f.size(); ++j) r.push_back(ParseDouble(f[j]).value());
    rows.push_back(r);
  }
  Eigen::MatrixXd m(rows.size(), 5);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < 5; ++j) m(i, j) = rows[i][j];
  return m;
}

TEST(DesignTest, FactorGridSpansTheCodedSquareAndHoldsTheOthersFixed) {
  const std::vector<Factor> f = {
      {"speed", "mm/s", 350, 450}, {"depth", "mm", 100, 250}, {"g", "Pa", 1e6, 3e6}};
  auto grid = MakeFactorGrid(f, 0, 2, 3, 2, {400, 175, 2e6});
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  EXPECT_EQ(grid->x, (std::vector<double>{350, 400, 450}));
  EXPECT_EQ(grid->y, (std::vector<double>{1e6, 3e6}));
  ASSERT_EQ(grid->coded.size(), 6u);
  // Node (ix = 2, iy = 1) is coded[1 * 3 + 2]: speed at +1, g at +1, depth at its coded 0.
  EXPECT_EQ(grid->coded[5], (std::vector<double>{1.0, 0.0, 1.0}));
  EXPECT_EQ(grid->coded[0], (std::vector<double>{-1.0, 0.0, -1.0}));
  EXPECT_FALSE(MakeFactorGrid(f, 1, 1, 3, 3, {400, 175, 2e6}).ok());
  EXPECT_FALSE(MakeFactorGrid(f, 0, 3, 3, 3, {400, 175, 2e6}).ok());
  EXPECT_FALSE(MakeFactorGrid(f, 0, 1, 1, 3, {400, 175, 2e6}).ok());
  EXPECT_FALSE(MakeFactorGrid(f, 0, 1, 3, 3, {400, 175}).ok());
}

TEST(DesignTest, ReproducesTheArticlesTable3AsASet) {
  DesignOptions o;
  o.kind = DesignKind::kCentralComposite;
  o.factors = Table2Factors();
  o.generators = {ParseGenerator("E=-ABCD", 5).value()};
  o.axial = AxialDistance::kFaceCentred;
  o.centre_points = 2;
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->num_runs(), 28);
  const Eigen::MatrixXd table3 = ReadTable3();
  ASSERT_EQ(table3.rows(), 28);
  const RunSetComparison c = CompareRunSets(d->NaturalMatrix(), table3);
  EXPECT_TRUE(c.equal) << c.unmatched_a.size() << " generated runs not in Table 3, "
                       << c.unmatched_b.size() << " Table 3 runs not generated";
  EXPECT_EQ(d->resolution, 5);
  EXPECT_EQ(d->defining_relation, std::vector<std::string>{"I=-ABCDE"});
  // The other half fraction (E = +ABCD) is not Table 3: 16 factorial runs differ.
  o.generators = {ParseGenerator("E=ABCD", 5).value()};
  const auto other = GenerateDesign(o);
  ASSERT_TRUE(other.ok());
  const RunSetComparison c2 = CompareRunSets(other->NaturalMatrix(), table3);
  EXPECT_FALSE(c2.equal);
  EXPECT_EQ(c2.unmatched_a.size(), 16u);
}

// The first k columns of a golden data file written by tests/data/rsm/make_golden.R.
Eigen::MatrixXd ReadGoldenDesign(const std::string& file, int k) {
  std::ifstream in(testing::TestDataPath("rsm/" + file));
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    const auto f = Split(line, ',');
    std::vector<double> r;
    for (int j = 0; j < k; ++j) r.push_back(ParseDouble(f[j]).value());
    rows.push_back(r);
  }
  Eigen::MatrixXd m(rows.size(), k);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < k; ++j) m(i, j) = rows[i][j];
  return m;
}

TEST(DesignTest, MatchesTheDesignsBuiltInR) {
  // make_golden.R builds a rotatable 3-factor CCD with 6 centre points and a 3-factor
  // Box–Behnken design with 3 centre points by hand (expand.grid).
  DesignOptions o;
  o.kind = DesignKind::kCentralComposite;
  o.axial = AxialDistance::kRotatable;
  o.centre_points = 6;
  o.factors = {{"temp", "", 10, 20}, {"ratio", "", 0.2, 0.4}, {"speed", "", 100, 300}};
  const auto ccd = GenerateDesign(o);
  ASSERT_TRUE(ccd.ok());
  EXPECT_TRUE(
      CompareRunSets(ccd->NaturalMatrix(), ReadGoldenDesign("ccd3_rotatable.data.csv", 3), 1e-12)
          .equal);
  o.kind = DesignKind::kBoxBehnken;
  o.centre_points = 3;
  o.factors = {{"x1", "", -1, 1}, {"x2", "", -1, 1}, {"x3", "", -1, 1}};
  const auto bbd = GenerateDesign(o);
  ASSERT_TRUE(bbd.ok());
  EXPECT_TRUE(CompareRunSets(bbd->NaturalMatrix(), ReadGoldenDesign("bbd3.data.csv", 3)).equal);
}

TEST(DesignTest, FullFactorialIsInYatesOrder) {
  DesignOptions o;
  o.kind = DesignKind::kFullFactorial;
  o.factors = {{"a", "", 0, 10}, {"b", "", 1, 3}};
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d->num_runs(), 4);
  EXPECT_EQ(d->runs[0].natural, (std::vector<double>{0, 1}));
  EXPECT_EQ(d->runs[1].natural, (std::vector<double>{10, 1}));
  EXPECT_EQ(d->runs[2].natural, (std::vector<double>{0, 3}));
  EXPECT_EQ(d->runs[3].natural, (std::vector<double>{10, 3}));
  o.levels = 3;
  const auto d3 = GenerateDesign(o);
  ASSERT_TRUE(d3.ok());
  EXPECT_EQ(d3->num_runs(), 9);
  EXPECT_EQ(d3->runs[4].natural, (std::vector<double>{5, 2}));
}

TEST(DesignTest, FractionalFactorialResolutionAndDefiningRelation) {
  // 2^(6−2) with E = ABC, F = BCD: I = ABCE = BCDF = ADEF, resolution IV.
  DesignOptions o;
  o.kind = DesignKind::kFractionalFactorial;
  for (int j = 0; j < 6; ++j) o.factors.push_back({FactorLetter(j), "", -1, 1});
  o.generators = {ParseGenerator("E=ABC", 6).value(), ParseGenerator("F=BCD", 6).value()};
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->num_runs(), 16);
  EXPECT_EQ(d->resolution, 4);
  EXPECT_EQ(std::set<std::string>(d->defining_relation.begin(), d->defining_relation.end()),
            (std::set<std::string>{"I=ABCE", "I=BCDF", "I=ADEF"}));
  // Every column balanced and every pair orthogonal.
  const Eigen::MatrixXd x = d->CodedMatrix();
  const Eigen::MatrixXd xtx = x.transpose() * x;
  EXPECT_TRUE(xtx.isApprox(16.0 * Eigen::MatrixXd::Identity(6, 6)));
  for (const auto& run : d->runs)
    EXPECT_EQ(run.coded[4], run.coded[0] * run.coded[1] * run.coded[2]);
}

TEST(DesignTest, CentralCompositeAlphas) {
  DesignOptions o;
  o.kind = DesignKind::kCentralComposite;
  o.factors = {{"a", "", -1, 1}, {"b", "", -1, 1}, {"c", "", -1, 1}};
  o.axial = AxialDistance::kRotatable;
  o.centre_points = 6;
  auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  ExpectClose(d->alpha, std::pow(8.0, 0.25), 1e-15);  // 1.6818
  EXPECT_EQ(d->num_runs(), 8 + 6 + 6);
  EXPECT_EQ(d->notes.size(), 3u);  // Axial points beyond each factor's range.
  // Rotatable: the second-order moment conditions Σx_i⁴ = 3 Σx_i²x_j².
  const Eigen::MatrixXd x = d->CodedMatrix();
  const double m4 = x.col(0).array().pow(4).sum();
  const double m22 = (x.col(0).array().square() * x.col(1).array().square()).sum();
  ExpectClose(m4, 3 * m22, 1e-12);

  // Orthogonal alpha, k = 2, one centre point: α = 1 (Myers & Montgomery table).
  o.factors.pop_back();
  o.axial = AxialDistance::kOrthogonal;
  o.centre_points = 1;
  d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  ExpectClose(d->alpha, 1.0, 1e-12);
  // Orthogonal: the centred square columns are orthogonal to each other.
  o.centre_points = 4;
  d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  Eigen::MatrixXd xc = d->CodedMatrix();
  Eigen::VectorXd a2 = xc.col(0).array().square().matrix(),
                  b2 = xc.col(1).array().square().matrix();
  a2.array() -= a2.mean();
  b2.array() -= b2.mean();
  ExpectClose(a2.dot(b2), 0.0, 1e-12);

  // Inscribed: axial points on the limits, core inside.
  o.axial = AxialDistance::kCustom;
  o.alpha = 2.0;
  o.inscribed = true;
  d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  EXPECT_DOUBLE_EQ(d->CodedMatrix().cwiseAbs().maxCoeff(), 1.0);
  EXPECT_DOUBLE_EQ(d->runs[0].coded[0], -0.5);
  EXPECT_TRUE(d->notes.empty());
}

TEST(DesignTest, BoxBehnkenHasNoCornersAndThreeLevels) {
  DesignOptions o;
  o.kind = DesignKind::kBoxBehnken;
  for (int j = 0; j < 4; ++j) o.factors.push_back({FactorLetter(j), "", 0, 2});
  o.centre_points = 3;
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->num_runs(), 24 + 3);
  for (const auto& r : d->runs) {
    int nonzero = 0;
    for (double v : r.coded) nonzero += v != 0.0;
    EXPECT_TRUE(nonzero == 2 || (nonzero == 0 && r.type == PointType::kCentre));
  }
  o.factors.resize(2);
  EXPECT_FALSE(GenerateDesign(o).ok());
}

TEST(DesignTest, PlackettBurmanColumnsAreOrthogonal) {
  for (int n : {8, 12, 16, 20, 24}) {
    DesignOptions o;
    o.kind = DesignKind::kPlackettBurman;
    o.runs = n;
    for (int j = 0; j < n - 1; ++j) o.factors.push_back({fmt::format("f{}", j), "", -1, 1});
    const auto d = GenerateDesign(o);
    ASSERT_TRUE(d.ok()) << n << ": " << d.status().ToString();
    ASSERT_EQ(d->num_runs(), n);
    Eigen::MatrixXd x(n, n);
    x.col(0).setOnes();
    x.rightCols(n - 1) = d->CodedMatrix();
    // A Hadamard matrix: XᵀX = N·I (balanced, orthogonal columns).
    EXPECT_TRUE((x.transpose() * x).isApprox(n * Eigen::MatrixXd::Identity(n, n))) << n;
  }
  DesignOptions o;
  o.kind = DesignKind::kPlackettBurman;
  for (int j = 0; j < 11; ++j) o.factors.push_back({fmt::format("f{}", j), "", -1, 1});
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->num_runs(), 12);  // Smallest N > 11.
}

TEST(DesignTest, LatinHypercubeHasOneSamplePerStratumAndIsSeeded) {
  DesignOptions o;
  o.kind = DesignKind::kLatinHypercube;
  o.factors = {{"g", "Pa", 1e6, 1e7}, {"mu", "-", 0.1, 0.6}, {"e", "J/m2", 0, 1}};
  o.runs = 10;
  o.lhs_candidates = 20;
  o.seed = 42;
  const auto d = GenerateDesign(o);
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d->num_runs(), 10);
  for (int j = 0; j < 3; ++j) {
    std::set<int> strata;
    for (const auto& r : d->runs) {
      const double u = (r.natural[j] - o.factors[j].low) / (o.factors[j].high - o.factors[j].low);
      strata.insert(static_cast<int>(std::floor(u * 10)));
    }
    EXPECT_EQ(strata.size(), 10u) << "factor " << j;
  }
  const auto again = GenerateDesign(o);
  EXPECT_EQ(again->NaturalMatrix(), d->NaturalMatrix());
  o.seed = 43;
  EXPECT_NE(GenerateDesign(o)->NaturalMatrix(), d->NaturalMatrix());
}

TEST(DesignTest, RandomisedOrderIsAPermutationOfStandardOrder) {
  DesignOptions o;
  o.kind = DesignKind::kCentralComposite;
  o.factors = Table2Factors();
  o.generators = {ParseGenerator("E=-ABCD", 5).value()};
  o.centre_points = 2;
  const auto standard = GenerateDesign(o);
  o.randomise = true;
  o.seed = 7;
  const auto random = GenerateDesign(o);
  ASSERT_TRUE(random.ok());
  EXPECT_TRUE(CompareRunSets(random->NaturalMatrix(), standard->NaturalMatrix()).equal);
  EXPECT_NE(random->NaturalMatrix(), standard->NaturalMatrix());
  std::set<int> orders;
  for (const auto& r : random->runs) orders.insert(r.standard_order);
  EXPECT_EQ(orders.size(), 28u);
  EXPECT_EQ(random->runs[0].run_order, 1);
}

TEST(DesignTest, GeneratorParsingAndValidation) {
  const auto g = ParseGenerator("E = -ABCD", 5);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->target, 4);
  EXPECT_EQ(g->sign, -1);
  EXPECT_EQ(g->word, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(ToString(*g), "E=-ABCD");
  EXPECT_FALSE(ParseGenerator("E-ABCD", 5).ok());
  EXPECT_FALSE(ParseGenerator("F=ABCD", 5).ok());  // Only 5 factors.
  EXPECT_FALSE(ParseGenerator("E=ABCE", 5).ok());  // Target on its own right side.
  EXPECT_FALSE(ParseGenerator("E=AIB", 9).ok());   // No letter I.
  EXPECT_EQ(FactorLetter(8), "J");

  DesignOptions o;
  o.kind = DesignKind::kFractionalFactorial;
  o.factors = Table2Factors();
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));  // No generator.
  o.generators = {ParseGenerator("C=AB", 5).value()};
  EXPECT_FALSE(o.IsValid(&error));  // C is a base factor when one generator is given.
  EXPECT_NE(error.find("last 1 factors"), std::string::npos) << error;
  o.factors[1].high = o.factors[1].low;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("static_friction"), std::string::npos) << error;
}

}  // namespace
}  // namespace soilbin::stats
