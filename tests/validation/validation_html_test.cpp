#include "soilbin/validation/validation_html.h"

#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin::validation {
namespace {

TEST(ValidationHtmlTest, WritesSelfContainedReportWithFiguresAndMarkedResiduals) {
  const auto exp = io::ReadCsvFile(testing::SampleDataPath("article/experiment_conditions.csv"));
  const auto sim = io::ReadCsvFile(testing::SampleDataPath("article/dem_results.csv"));
  ASSERT_TRUE(exp.ok() && sim.ok());
  ValidationSpec spec;
  spec.factors = {"speed_mm_s", "depth_mm"};
  spec.responses = {"draft_N", "rupture_mm2"};
  const auto report = BuildValidationReport(*exp, *sim, spec);
  ASSERT_TRUE(report.ok());
  testing::ScratchDir dir;
  HtmlReportOptions options;
  options.out_dir = dir.path();
  const auto written = WriteValidationHtml(*report, options);
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  EXPECT_EQ(written->figures.size(), 4u);  // PNG + SVG per response.
  for (const auto& f : written->figures) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  const std::string html = *ReadFileToString(written->html);
  // Two figures inline, each with a parity panel and one residual panel per factor.
  std::size_t svgs = 0;
  for (auto pos = html.find("<svg"); pos != std::string::npos; pos = html.find("<svg", pos + 1))
    ++svgs;
  EXPECT_EQ(svgs, 2u);
  EXPECT_NE(html.find("Parity: rupture_mm2"), std::string::npos);
  EXPECT_NE(html.find("residuals against depth_mm"), std::string::npos);
  // 400 mm/s, 250 mm rupture: z = 13.25 is beyond 3 SE and marked.
  EXPECT_NE(html.find("<td class=\"num bad\">13.25</td>"), std::string::npos);
  EXPECT_NE(html.find("denominator: measured"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);  // No external or raster references.
}

TEST(ValidationHtmlTest, RejectsBadOptions) {
  HtmlReportOptions options;
  options.parity_band_pct = 0.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  options = {};
  options.prefix = "";
  EXPECT_FALSE(options.IsValid(&error));
}

}  // namespace
}  // namespace soilbin::validation
