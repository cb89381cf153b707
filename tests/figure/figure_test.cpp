#include "soilbin/figure/figure.h"

#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::figure {
namespace {

Figure TwoPanelFigure() {
  Figure f;
  f.title = "Run 'r1': draft";
  Panel p;
  p.title = "Draft";
  p.x_label = "time (s)";
  p.y_label = "force (N)";
  Series trace{"draft", {}, {}, SeriesStyle::kLine, "", 1.0, 0.5, false};
  Series avg{"running average", {}, {}, SeriesStyle::kLine, "#000000", 2.0, 0.5, false};
  Band band{"+/-5 %", {}, {}, {}, "#1f77b4", 0.2};
  for (int i = 0; i < 200; ++i) {
    const double t = 0.01 * i;
    trace.x.push_back(t);
    trace.y.push_back(100.0 + 5.0 * std::sin(20.0 * t));
    avg.x.push_back(t);
    avg.y.push_back(i < 10 ? std::nan("") : 100.0);
    band.x.push_back(t);
    band.y_low.push_back(95.0);
    band.y_high.push_back(105.0);
  }
  p.series = {trace, avg};
  p.bands = {band};
  p.x_intervals = {{0.5, 1.5, "steady window", "#2ca02c", 0.2}, {0.0, 0.3, "tare", "#999999", 0.2}};
  p.y_lines = {{100.0, "steady mean 100 N", "#d62728", true}};
  Panel q;
  q.title = "Vertical";
  q.series = {{"vertical", {0, 1, 2}, {1, 3, 2}, SeriesStyle::kStep, "", 1.5, 0.5, false},
              {"points", {0, 1, 2}, {2, 1, 3}, SeriesStyle::kPoints, "", 1.5, 0.8, false}};
  q.y_bands = {{1.5, 2.5, "band", "#ff7f0e", 0.2}};
  f.panels = {p, q};
  return f;
}

TEST(FigureTest, RendersPngAndSvgWithEveryElement) {
  testing::ScratchDir dir;
  RenderOptions options;
  options.keep_script = true;
  const auto r = Render(TwoPanelFigure(), dir / "fig", options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->files.size(), 3u);
  const auto png = ReadFileToString(dir / "fig.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto svg = ReadFileToString(dir / "fig.svg");
  ASSERT_TRUE(svg.ok());
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("steady window"), std::string::npos);
  EXPECT_NE(svg->find("running average"), std::string::npos);
  const auto gp = ReadFileToString(dir / "fig.gp");
  ASSERT_TRUE(gp.ok());
  EXPECT_NE(gp->find("set multiplot layout 2,1"), std::string::npos);
  EXPECT_NE(gp->find("'Run ''r1'': draft'"), std::string::npos);  // Quote escaped.
  // No temporary files are left behind.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 3);
}

TEST(FigureTest, ScriptHoldsTheDataAndNaNBreaks) {
  const std::string s = GnuplotScript(TwoPanelFigure(), ImageFormat::kSvg, "out.svg");
  EXPECT_NE(s.find("$p0s0 << EOD"), std::string::npos);
  EXPECT_NE(s.find("0.05 NaN"), std::string::npos);
  EXPECT_NE(s.find("with filledcurves"), std::string::npos);
  EXPECT_NE(s.find("with steps"), std::string::npos);
  EXPECT_NE(s.find("rect from first 0.5, graph 0 to first 1.5, graph 1"), std::string::npos);
  EXPECT_NE(s.find("set terminal svg"), std::string::npos);
}

Figure MapFigure() {
  Figure f;
  Panel heat;
  heat.title = "standardised residuals";
  heat.heat_map = HeatMap{{"350", "400", "450"},
                          {"100", "150"},
                          {0.5, -2.4, 3.2, std::nan(""), 1.0, -0.1},
                          1,
                          {2.0, 3.0}};
  heat.color_scale = ColorScale::kDiverging;
  heat.color_label = "z";
  Panel bars;
  bars.bars = Bars{{"none", "liquid_bridge", "rate_damping"},
                   {{"prior", {0.5, 0.25, 0.25}, {}, ""},
                    {"posterior", {0.1, 0.85, 0.05}, {0.02, 0.05, 0.01}, "#d62728"}}};
  Panel particles;
  particles.equal_axes = true;
  particles.color_label = "speed (m/s)";
  particles.color_points = {
      {"particles", {0.0, 0.1, 0.2}, {0.0, 0.05, 0.0}, {0.0, 0.2, 0.45}, 0.6}};
  f.panels = {heat, bars, particles};
  return f;
}

TEST(FigureTest, HeatMapBarsAndColourPointsScript) {
  const std::string s = GnuplotScript(MapFigure(), ImageFormat::kSvg, "out.svg");
  // Cells: column, row, value, label with a star per mark reached; NaN cells are blank.
  EXPECT_NE(s.find("1 0 -2.4 \"-2.4*\""), std::string::npos) << s;
  EXPECT_NE(s.find("2 0 3.2 \"3.2**\""), std::string::npos);
  EXPECT_NE(s.find("0 1 NaN \"\""), std::string::npos);
  EXPECT_NE(s.find("set xtics (\"350\" 0, \"400\" 1, \"450\" 2)"), std::string::npos);
  // Diverging scale symmetric about zero from the data (max |z| = 3.2).
  EXPECT_NE(s.find("set cbrange [-3.2:3.2]"), std::string::npos);
  EXPECT_NE(s.find("with image"), std::string::npos);
  // Two groups of bars side by side: width 0.4, offsets -0.2 and +0.2; error bars on the second.
  EXPECT_NE(s.find("set boxwidth 0.4 absolute"), std::string::npos);
  EXPECT_NE(s.find("1.2 0.85 0.05"), std::string::npos);
  EXPECT_NE(s.find("-0.2 0.5 0"), std::string::npos);
  EXPECT_NE(s.find("with yerrorbars"), std::string::npos);
  EXPECT_NE(s.find("set yrange [0:*]"), std::string::npos);  // Bars grow from zero.
  // Colour-mapped points with a sequential range from the data and equal axes.
  EXPECT_NE(s.find("0.1 0.05 0.2"), std::string::npos);
  EXPECT_NE(s.find("lc palette"), std::string::npos);
  EXPECT_NE(s.find("set cbrange [0:0.45]"), std::string::npos);
  EXPECT_NE(s.find("set size ratio -1"), std::string::npos);
}

TEST(FigureTest, RendersHeatMapBarsAndColourPoints) {
  testing::ScratchDir dir;
  const auto r = Render(MapFigure(), dir / "map");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto svg = ReadFileToString(dir / "map.svg");
  ASSERT_TRUE(svg.ok());
  EXPECT_NE(svg->find("liquid_bridge"), std::string::npos);
  EXPECT_NE(svg->find("3.2**"), std::string::npos);
  EXPECT_NE(svg->find("<image"), std::string::npos);  // The cells are one embedded image.
}

TEST(FigureTest, InconsistentMapsAndBarsAreRejected) {
  std::string error;
  Figure f = MapFigure();
  f.panels[0].heat_map->values.pop_back();
  EXPECT_FALSE(f.IsValid(&error));
  EXPECT_NE(error.find("heat map of 3 x 2 cells has 5 values"), std::string::npos) << error;
  f = MapFigure();
  f.panels[1].bars->groups[1].errors.pop_back();
  EXPECT_FALSE(f.IsValid(&error));
  f = MapFigure();
  f.panels[2].color_points[0].z.pop_back();
  EXPECT_FALSE(f.IsValid(&error));
  f = MapFigure();
  f.panels[0].color_range = std::make_pair(1.0, 1.0);
  EXPECT_FALSE(f.IsValid(&error));
}

TEST(FigureTest, MissingGnuplotIsAClearError) {
  testing::ScratchDir dir;
  RenderOptions options;
  options.gnuplot = "soilbin-no-such-gnuplot";
  const auto r = Render(TwoPanelFigure(), dir / "fig", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("gnuplot-nox"), std::string::npos) << r.status().ToString();
  options.gnuplot = "/nonexistent/gnuplot";
  EXPECT_EQ(Render(TwoPanelFigure(), dir / "fig", options).status().code(),
            StatusCode::kFailedPrecondition);
  EXPECT_FALSE(std::filesystem::exists(dir / "fig.png"));
}

TEST(FigureTest, InvalidFigureIsRejectedBeforeDrawing) {
  Figure f = TwoPanelFigure();
  f.panels[0].series[0].y.pop_back();
  std::string error;
  EXPECT_FALSE(f.IsValid(&error));
  EXPECT_NE(error.find("series 1 'draft'"), std::string::npos) << error;
  testing::ScratchDir dir;
  EXPECT_EQ(Render(f, dir / "bad").status().code(), StatusCode::kInvalidArgument);
  Figure empty;
  EXPECT_FALSE(empty.IsValid(&error));
}

TEST(FigureTest, EnumsRoundTrip) {
  for (auto c : {ColorScale::kDiverging, ColorScale::kSequential})
    EXPECT_EQ(ColorScaleFromString(ToString(c)), c);
  for (auto s :
       {SeriesStyle::kLine, SeriesStyle::kStep, SeriesStyle::kPoints, SeriesStyle::kLinePoints})
    EXPECT_EQ(SeriesStyleFromString(ToString(s)), s);
  EXPECT_EQ(ImageFormatFromString("svg"), ImageFormat::kSvg);
  EXPECT_FALSE(ImageFormatFromString("gif").has_value());
}

}  // namespace
}  // namespace soilbin::figure
