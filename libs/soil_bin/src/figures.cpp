#include "figures.h"

#include <fmt/format.h>

#include <cmath>

#include "soilbin/core/strings.h"
#include "soilbin/figure/figure.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;

namespace {

// Speed classes (m/s) and colours, blue (at rest) to red (moving with the tool).
struct SpeedClass {
  double lo, hi;
  const char* color;
};
std::vector<SpeedClass> Classes(double tool_speed) {
  const double v = tool_speed;
  return {{0.0, 0.02 * v, "#3b4cc0"},    {0.02 * v, 0.1 * v, "#7b9ff9"},
          {0.1 * v, 0.3 * v, "#c0d4f5"}, {0.3 * v, 0.6 * v, "#f2cbb7"},
          {0.6 * v, 0.9 * v, "#ee8468"}, {0.9 * v, 1e9, "#b40426"}};
}

std::vector<figure::Series> Views(const dem::ParticleArrays& p, const std::vector<SpeedClass>& cls,
                                  bool top, double y_lo, double y_hi, double tool_speed) {
  std::vector<figure::Series> out(cls.size());
  for (std::size_t k = 0; k < cls.size(); ++k) {
    out[k].style = figure::SeriesStyle::kPoints;
    out[k].color = cls[k].color;
    out[k].point_size = 0.4;
    out[k].label = k + 1 < cls.size()
                       ? fmt::format("{:.0f}-{:.0f} mm/s", 1e3 * cls[k].lo, 1e3 * cls[k].hi)
                       : fmt::format("> {:.0f} mm/s", 1e3 * cls[k].lo);
  }
  (void)tool_speed;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!top && (p.y[i] < y_lo || p.y[i] > y_hi)) continue;
    const double v = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    for (std::size_t k = 0; k < cls.size(); ++k) {
      if (v >= cls[k].lo && v < cls[k].hi) {
        out[k].x.push_back(1e3 * p.x[i]);
        out[k].y.push_back(1e3 * (top ? p.y[i] : p.z[i]));
        break;
      }
    }
  }
  return out;
}

// Built field by field, so that new Series members keep their defaults.
figure::Series MakeSeries(std::string label, std::vector<double> x, std::vector<double> y,
                          figure::SeriesStyle style, std::string color) {
  figure::Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = style;
  s.color = std::move(color);
  return s;
}

}  // namespace

Result<std::vector<fs::path>> DrawBinFigures(const dem::Simulation& sim, const BinSettings& s,
                                             const BedSummary& bed, const ForceTrace& trace,
                                             const std::string& energy_csv,
                                             const std::vector<profile::ProfilePoint>& prof,
                                             const BinRunSummary& sum, const fs::path& out_dir) {
  std::vector<fs::path> files;
  const double v = 1e-3 * sum.condition.speed_mm_s;
  const auto cls = Classes(v);
  const std::string cond =
      fmt::format("{:g} mm/s, {:g} mm deep", sum.condition.speed_mm_s, sum.condition.depth_mm);
  {
    figure::Figure f;
    f.title = fmt::format("Particle speed at the end of the run ({})", cond);
    f.panel_height_px = 330;
    figure::Panel top;
    top.title = "(a) top view";
    top.x_label = "x (mm, travel ->)";
    top.y_label = "y (mm)";
    top.series = Views(sim.particles(), cls, true, 0, 0, v);
    top.legend_position = "outside right";
    figure::Panel side;
    side.title = "(b) side view (middle third of the width)";
    side.x_label = "x (mm, travel ->)";
    side.y_label = "z (mm)";
    side.series = Views(sim.particles(), cls, false, s.width / 3, 2 * s.width / 3, v);
    side.legend_position = "outside right";
    for (auto* pa : {&top, &side}) pa->x_range = std::make_pair(0.0, 1e3 * s.length);
    top.y_range = std::make_pair(0.0, 1e3 * s.width);
    side.y_range = std::make_pair(0.0, 1e3 * std::max(bed.surface_height * 1.4, 0.01));
    f.panels = {top, side};
    SOILBIN_ASSIGN_OR_RETURN(auto r, figure::Render(f, out_dir / "velocity_views"));
    files.insert(files.end(), r.files.begin(), r.files.end());
  }
  {
    // Energy: columns 1 kinetic_translational, 2 rotational, 3 potential (energy.csv).
    std::vector<double> t, ke, pe;
    int line = 0;
    for (auto row : Split(energy_csv, '\n')) {
      if (line++ == 0 || Trim(row).empty()) continue;
      const auto c = Split(row, ',');
      if (c.size() < 4) continue;
      const auto a = ParseDouble(c[0]), b = ParseDouble(c[1]), r = ParseDouble(c[2]),
                 g = ParseDouble(c[3]);
      if (!a || !b || !r || !g) continue;
      t.push_back(*a);
      ke.push_back(*b + *r);
      pe.push_back(*g);
    }
    if (!pe.empty()) {
      const double pe0 = pe.front();
      for (double& x : pe) x -= pe0;
      figure::Figure f;
      f.title = fmt::format("Kinetic and potential energy of the soil ({})", cond);
      figure::Panel a;
      a.title = "(a) kinetic against potential energy change";
      a.x_label = "potential energy change (J)";
      a.y_label = "kinetic energy (J)";
      a.series.push_back(MakeSeries("samples", pe, ke, figure::SeriesStyle::kPoints, "#1f77b4"));
      figure::Panel b;
      b.title = "(b) against time";
      b.x_label = "time (s)";
      b.y_label = "energy (J)";
      b.series.push_back(MakeSeries("kinetic", t, ke, figure::SeriesStyle::kLine, "#d62728"));
      b.series.push_back(
          MakeSeries("potential change", t, pe, figure::SeriesStyle::kLine, "#2ca02c"));
      f.panels = {a, b};
      SOILBIN_ASSIGN_OR_RETURN(auto r, figure::Render(f, out_dir / "energy"));
      files.insert(files.end(), r.files.begin(), r.files.end());
    }
  }
  {
    figure::Figure f;
    f.title = fmt::format("Forces on the shank ({})", cond);
    figure::Panel a;
    a.x_label = "time (s)";
    a.y_label = "force (N)";
    a.series.push_back(
        MakeSeries("draft", trace.time_s, trace.draft_N, figure::SeriesStyle::kLine, "#1f77b4"));
    a.series.push_back(MakeSeries("vertical", trace.time_s, trace.vertical_N,
                                  figure::SeriesStyle::kLine, "#2ca02c"));
    a.series.push_back(MakeSeries("lateral", trace.time_s, trace.lateral_N,
                                  figure::SeriesStyle::kLine, "#7f7f7f"));
    if (sum.steady_found) {
      a.x_intervals.push_back({sum.steady_start_s, sum.steady_end_s, "steady window"});
      a.y_lines.push_back({sum.draft_N, fmt::format("steady draft {:.2f} N", sum.draft_N)});
    }
    figure::Panel b;
    b.title = fmt::format("cavity profile at x = {:.0f} mm", 1e3 * s.SectionX());
    b.x_label = "y (mm)";
    b.y_label = "z (mm)";
    std::vector<double> px, pz;
    for (const auto& q : prof) {
      px.push_back(q.x_mm);
      pz.push_back(q.z_mm);
    }
    b.series.push_back(
        MakeSeries("undisturbed envelope", px, pz, figure::SeriesStyle::kLinePoints, "#8c564b"));
    f.panels = {a};
    if (!px.empty()) f.panels.push_back(b);
    SOILBIN_ASSIGN_OR_RETURN(auto r, figure::Render(f, out_dir / "forces"));
    files.insert(files.end(), r.files.begin(), r.files.end());
  }
  return files;
}

}  // namespace soilbin::soil_bin
