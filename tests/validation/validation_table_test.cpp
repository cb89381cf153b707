#include "soilbin/validation/validation_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"
#include "soilbin/validation/report_format.h"
#include "test_util.h"

namespace soilbin::validation {
namespace {

using testing::ExpectClose;
using testing::SampleDataPath;

ValidationSpec ArticleSpec(stats::ReDenominator d = stats::ReDenominator::kMeasured) {
  ValidationSpec spec;
  spec.factors = {"speed_mm_s", "depth_mm"};
  spec.responses = {"draft_N", "rupture_mm2"};
  spec.denominator = d;
  return spec;
}

ValidationReport ArticleReport(stats::ReDenominator d) {
  const auto exp = io::ReadCsvFile(SampleDataPath("article/experiment_conditions.csv"));
  const auto sim = io::ReadCsvFile(SampleDataPath("article/dem_results.csv"));
  EXPECT_TRUE(exp.ok()) << exp.status().ToString();
  EXPECT_TRUE(sim.ok()) << sim.status().ToString();
  auto r = BuildValidationReport(*exp, *sim, ArticleSpec(d));
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

// The article's data by Eq. 2: AARE 1.80 % (draft) and 6.75 % (rupture), RMSE 2.42 N. The
// article itself prints 1.7 % and 6.2 % (see ../shared/reference/README.md).
TEST(ArticleValidationTest, Eq2ReproducesTheCorrectedAares) {
  const ValidationReport r = ArticleReport(stats::ReDenominator::kMeasured);
  ASSERT_EQ(r.responses.size(), 2u);
  EXPECT_TRUE(r.unmatched.empty());
  const auto& draft = r.responses[0].metrics;
  const auto& rupture = r.responses[1].metrics;
  EXPECT_EQ(draft.n, 12);
  ExpectClose(draft.aare_pct, 1.80, 0.005, 0, "draft AARE");
  ExpectClose(rupture.aare_pct, 6.75, 0.005, 0, "rupture AARE");
  ExpectClose(draft.rmse, 2.42, 0.005, 0, "draft RMSE");
  // The article's 400 mm/s, 250 mm rupture row: (2639.1 − 2216.0)/2216.0 = 19.1 % by Eq. 2.
  bool found = false;
  for (std::size_t i = 0; i < r.responses[1].conditions.size(); ++i) {
    const auto& c = r.responses[1].conditions[i];
    if (c.factor_values[0] == "400" && c.factor_values[1] == "250") {
      ExpectClose(r.responses[1].metrics.rows[i].re_pct, 19.09, 0.01);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

// With the simulated-value denominator the published RE columns come back within ±0.3 points.
TEST(ArticleValidationTest, SimulatedDenominatorReproducesPublishedRe) {
  const ValidationReport r = ArticleReport(stats::ReDenominator::kSimulated);
  const auto published = io::ReadCsvFile(SampleDataPath("article/published_re.csv"));
  ASSERT_TRUE(published.ok());
  int checked = 0;
  for (std::size_t p = 0; p < published->num_rows(); ++p) {
    for (std::size_t k = 0; k < r.responses.size(); ++k) {
      const auto& rv = r.responses[k];
      const std::size_t col = *published->ColumnIndex(rv.response + "_re_pct");
      for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
        const auto& f = rv.conditions[i].factor_values;
        if (f[0] != published->cell(p, 0) || f[1] != published->cell(p, 1)) continue;
        ExpectClose(rv.metrics.rows[i].re_pct, *published->Number(p, col), 0.3, 0,
                    rv.response + " " + rv.conditions[i].pair.label);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 24);
}

// Independent arithmetic for one draft row: 350 mm/s, 100 mm: 108.3 ± 3.8 (n = 3), DEM 110.9.
TEST(ArticleValidationTest, RowValuesAndStandardisedResidual) {
  const ValidationReport r = ArticleReport(stats::ReDenominator::kMeasured);
  const auto& rv = r.responses[0];
  ASSERT_EQ(rv.conditions[0].pair.label, "speed_mm_s=350 depth_mm=100");  // Sorted by factors.
  ExpectClose(rv.metrics.rows[0].re_pct, (110.9 - 108.3) / 108.3 * 100, 1e-9);
  ExpectClose(*rv.metrics.rows[0].z, (110.9 - 108.3) / (3.8 / std::sqrt(3.0)), 1e-9);
  EXPECT_EQ(rv.conditions[0].experiment_line, 5);
}

io::CsvTable Csv(const std::string& text, const std::string& name) {
  auto t = io::ParseCsv(text, name);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return std::move(t).value();
}

ValidationSpec OneResponse() {
  ValidationSpec spec;
  spec.factors = {"speed_mm_s", "depth_mm"};
  spec.responses = {"draft_N"};
  return spec;
}

TEST(ValidationTableTest, UnmatchedConditionsAreListedNotDropped) {
  const auto exp =
      Csv("speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n\n"
          "350,100,10,1,3\n350,150,20,1,3\n350,200,30,1,3\n",
          "exp.csv");
  const auto sim =
      Csv("speed_mm_s,depth_mm,draft_N\n350.0,100,11\n350,150,19\n400,100,5\n", "sim.csv");
  const auto r = BuildValidationReport(exp, sim, OneResponse());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->responses[0].metrics.n, 2);  // 350.0 matches 350 numerically.
  ASSERT_EQ(r->unmatched.size(), 2u);
  EXPECT_EQ(r->unmatched[0].side, UnmatchedCondition::Side::kExperimentOnly);
  EXPECT_EQ(r->unmatched[0].line, 4);
  EXPECT_EQ(r->unmatched[1].side, UnmatchedCondition::Side::kSimulationOnly);
  EXPECT_EQ(r->unmatched[1].source, "sim.csv");
  const std::string md = FormatMarkdown(*r);
  EXPECT_NE(md.find("experiment only (exp.csv:4): speed_mm_s = 350, depth_mm = 200"),
            std::string::npos)
      << md;
}

TEST(ValidationTableTest, DuplicateConditionIsAnErrorNamingBothLines) {
  const auto exp = Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,10\n350,100,12\n", "exp.csv");
  const auto sim = Csv("speed_mm_s,depth_mm,draft_N\n350,100,11\n", "sim.csv");
  const auto r = BuildValidationReport(exp, sim, OneResponse());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("exp.csv:3: condition speed_mm_s=350 depth_mm=100 appears "
                                      "again (first at line 2)"),
            std::string::npos)
      << r.status().message();
}

TEST(ValidationTableTest, BadCellsNameFileLineAndColumn) {
  const auto exp = Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,ten\n", "exp.csv");
  const auto sim = Csv("speed_mm_s,depth_mm,draft_N\n350,100,11\n", "sim.csv");
  const auto r = BuildValidationReport(exp, sim, OneResponse());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("exp.csv:2:3 'draft_N_mean': expected a number, found 'ten'"),
            std::string::npos)
      << r.status().message();
  const auto empty = Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,\n", "e.csv");
  EXPECT_FALSE(BuildValidationReport(empty, sim, OneResponse()).ok());
}

// An empty response cell (a condition not measured, a run that found no rupture) leaves that
// condition out of that response only, listed with both files and lines; the other response keeps
// every condition, and the metrics are those of the compared conditions alone.
TEST(ValidationTableTest, EmptyCellsLeaveOneResponseOfOneConditionOut) {
  const auto exp =
      Csv("speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n,rupture_mm2_mean\n"
          "350,100,10,1,3,1000\n350,150,20,1,3,\n350,200,30,1,3,3000\n350,250,40,1,3,4000\n",
          "exp.csv");
  const auto sim =
      Csv("speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,11,1100\n350,150,19,1900\n"
          "350,200,33,\n350,250,38,4400\n",
          "sim.csv");
  ValidationSpec spec = OneResponse();
  spec.responses = {"draft_N", "rupture_mm2"};
  const auto r = BuildValidationReport(exp, sim, spec);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const ResponseValidation& draft = r->responses[0];
  const ResponseValidation& rupture = r->responses[1];
  EXPECT_EQ(draft.metrics.n, 4);
  EXPECT_TRUE(draft.missing.empty());
  ASSERT_EQ(rupture.metrics.n, 2);
  ASSERT_EQ(rupture.missing.size(), 2u);
  EXPECT_EQ(rupture.missing[0].table, MissingValue::Table::kExperiment);
  EXPECT_EQ(rupture.missing[0].experiment_line, 3);
  EXPECT_EQ(rupture.missing[1].table, MissingValue::Table::kSimulation);
  EXPECT_EQ(rupture.missing[1].simulation_line, 4);
  // The compared conditions keep the common order: their `order` is that of the draft's.
  EXPECT_EQ(rupture.conditions[0].order, draft.conditions[0].order);
  EXPECT_EQ(rupture.conditions[1].order, draft.conditions[3].order);
  EXPECT_EQ(rupture.missing[0].order, draft.conditions[1].order);
  // Metrics over the two compared rupture rows only: RE 10 % and 10 %.
  ExpectClose(rupture.metrics.aare_pct, 10.0, 1e-9);
  const std::string md = FormatMarkdown(*r);
  EXPECT_NE(md.find("## Missing values (not compared)"), std::string::npos) << md;
  EXPECT_NE(md.find("- rupture_mm2: empty in simulation (exp.csv:4, sim.csv:4)"), std::string::npos)
      << md;
  const std::string json = FormatJson(*r);
  EXPECT_NE(json.find("\"empty_in\": \"experiment\""), std::string::npos) << json;
  // A response with every cell empty on a side is an error naming it.
  const auto none = Csv("speed_mm_s,depth_mm,draft_N\n350,100,\n350,150,\n", "none.csv");
  const auto e = BuildValidationReport(
      Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,10\n350,150,20\n", "exp.csv"), none,
      OneResponse());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("response 'draft_N': none of the 2 shared conditions"),
            std::string::npos)
      << e.status().message();
  // Unless the caller takes the cells it has: then the response is kept unscored, every cell in
  // `missing`, and the tables say it was not compared instead of printing empty metrics.
  spec.allow_unscored_response = true;
  const auto rupture_none =
      Csv("speed_mm_s,depth_mm,draft_N,rupture_mm2\n350,100,11,\n350,150,19,1900\n350,200,33,\n"
          "350,250,38,\n",
          "sim.csv");
  const auto u = BuildValidationReport(exp, rupture_none, spec);
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  EXPECT_TRUE(u->responses[0].scored);
  EXPECT_EQ(u->responses[0].metrics.n, 4);
  EXPECT_FALSE(u->responses[1].scored);
  EXPECT_TRUE(u->responses[1].conditions.empty());
  EXPECT_EQ(u->responses[1].missing.size(), 4u);
  const std::string umd = FormatMarkdown(*u);
  EXPECT_NE(umd.find("No condition compared"), std::string::npos) << umd;
  EXPECT_NE(umd.find("- rupture_mm2: empty in simulation (exp.csv:2, sim.csv:2)"),
            std::string::npos)
      << umd;
  const std::string ucsv = FormatSummaryCsv(*u);
  EXPECT_NE(ucsv.find("rupture_mm2,mm2,0,,"), std::string::npos) << ucsv;
  EXPECT_NE(FormatJson(*u).find("\"scored\": false"), std::string::npos);
}

TEST(ValidationTableTest, MissingColumnsAndZeroMeasurement) {
  const auto exp = Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,0\n350,150,3\n", "exp.csv");
  const auto sim = Csv("speed_mm_s,depth_mm,draft\n350,100,11\n350,150,2\n", "sim.csv");
  auto r = BuildValidationReport(exp, sim, OneResponse());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no column 'draft_N' or 'draft_N_mean'"), std::string::npos);
  const auto sim2 = Csv("speed_mm_s,depth_mm,draft_N\n350,100,11\n350,150,2\n", "sim.csv");
  r = BuildValidationReport(exp, sim2, OneResponse());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("row 1 (speed_mm_s=350 depth_mm=100)"), std::string::npos)
      << r.status().message();
  ValidationSpec spec = OneResponse();
  spec.factors = {"speed"};
  EXPECT_EQ(BuildValidationReport(exp, sim2, spec).status().code(), StatusCode::kNotFound);
}

TEST(ValidationTableTest, NothingMatchesIsAnError) {
  const auto exp = Csv("speed_mm_s,depth_mm,draft_N_mean\n350,100,10\n", "exp.csv");
  const auto sim = Csv("speed_mm_s,depth_mm,draft_N\n400,100,11\n", "sim.csv");
  EXPECT_EQ(BuildValidationReport(exp, sim, OneResponse()).status().code(),
            StatusCode::kFailedPrecondition);
}

TEST(ValidationSpecTest, RejectsInconsistentDeclarations) {
  std::string error;
  ValidationSpec spec = OneResponse();
  EXPECT_TRUE(spec.IsValid(&error));
  spec.responses.push_back("depth_mm");
  EXPECT_FALSE(spec.IsValid(&error));
  EXPECT_NE(error.find("both as a factor and as a response"), std::string::npos);
  spec = OneResponse();
  spec.factors.clear();
  EXPECT_FALSE(spec.IsValid(&error));
}

TEST(ReportFormatTest, TablesStateTheDenominatorAndHaveSummaryRows) {
  const ValidationReport r = ArticleReport(stats::ReDenominator::kMeasured);
  const std::string md = FormatMarkdown(r);
  EXPECT_NE(md.find("denominator: measured"), std::string::npos);
  EXPECT_NE(md.find("| **AARE (%)** |"), std::string::npos);
  EXPECT_NE(md.find("| 350 | 100 | 108.3 | 3.8 | 3 | 110.9 | 2.4 |"), std::string::npos) << md;
  const std::string tex = FormatLatex(r);
  EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
  EXPECT_NE(tex.find("$R^2$"), std::string::npos);
  EXPECT_NE(tex.find("denominator: measured"), std::string::npos);
  const ValidationReport s = ArticleReport(stats::ReDenominator::kSimulated);
  EXPECT_NE(FormatMarkdown(s).find("denominator: simulated"), std::string::npos);
}

TEST(ReportFormatTest, CsvRoundTripsFullPrecision) {
  const ValidationReport r = ArticleReport(stats::ReDenominator::kMeasured);
  const auto rows = io::ParseCsv(FormatCsv(r), "validation.csv");
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->num_rows(), 24u);
  const std::size_t re = *rows->ColumnIndex("re_pct");
  EXPECT_EQ(*rows->Number(0, re), r.responses[0].metrics.rows[0].re_pct);
  // The output satisfies its documented schema.
  const auto schema =
      io::ReadTableSchema(testing::SourcePath("data_schema/validation_rows.schema.json"));
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  SOILBIN_EXPECT_OK(io::ValidateTable(*rows, *schema));
}

TEST(ReportFormatTest, SampleTablesSatisfyTheirSchemas) {
  for (const auto& [table, schema] :
       {std::pair{"article/experiment_conditions.csv", "experiment_conditions.schema.json"},
        std::pair{"article/dem_results.csv", "simulation_results.schema.json"}}) {
    const auto t = io::ReadCsvFile(SampleDataPath(table));
    const auto s = io::ReadTableSchema(testing::SourcePath(std::string("data_schema/") + schema));
    ASSERT_TRUE(t.ok() && s.ok());
    SOILBIN_EXPECT_OK(io::ValidateTable(*t, *s));
  }
}

}  // namespace
}  // namespace soilbin::validation

namespace soilbin::validation {
namespace {

TEST(ReportFormatTest, SchemaGivesTitlesAndUnits) {
  const auto exp = io::ReadCsvFile(testing::SampleDataPath("article/experiment_conditions.csv"));
  const auto sim = io::ReadCsvFile(testing::SampleDataPath("article/dem_results.csv"));
  const auto schema =
      io::ReadTableSchema(testing::SourcePath("data_schema/experiment_conditions.schema.json"));
  ASSERT_TRUE(exp.ok() && sim.ok() && schema.ok());
  ValidationSpec spec;
  spec.factors = {"speed_mm_s", "depth_mm"};
  spec.responses = {"rupture_mm2"};
  const auto r = BuildValidationReport(*exp, *sim, spec, &*schema);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->factor_titles[0], "Speed (mm/s)");
  EXPECT_EQ(r->responses[0].title, "Rupture area");
  const std::string md = FormatMarkdown(*r);
  EXPECT_NE(md.find("## Rupture area (mm²)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Speed (mm/s) | Depth (mm) | Experiment mean (mm²) |"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::validation
