#include "svg_chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "soilbin/report/html_report.h"

namespace soilbin::diagnose::internal {
namespace {

std::string Esc(const std::string& s) { return report::HtmlEscape(s); }

// Diverging blue (−) – white – red (+), saturating at |t| = 1.
std::string Color(double t, bool diverging) {
  if (!std::isfinite(t)) return "#eeeeee";
  t = std::clamp(t, -1.0, 1.0);
  int r = 255, g = 255, b = 255;
  if (!diverging) t = std::abs(t);
  if (t >= 0) {
    g = b = static_cast<int>(std::lround(255 * (1.0 - 0.85 * t)));
    r = static_cast<int>(std::lround(255 - 40 * t));
  } else {
    r = g = static_cast<int>(std::lround(255 * (1.0 + 0.85 * t)));
    b = static_cast<int>(std::lround(255 + 40 * t));
  }
  return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
}

}  // namespace

std::string HeatMapsSvg(const std::string& title, const std::vector<HeatMap>& maps,
                        const std::string& legend) {
  const int cell_h = 30, top = 56, gap = 50;
  int width = 20;
  int max_rows = 0;
  // The left margin fits the longest row label (about 7 px per character).
  auto left_of = [](const HeatMap& m) {
    std::size_t longest = 4;
    for (const auto& l : m.row_labels) longest = std::max(longest, l.size());
    return 30 + 7 * static_cast<int>(longest);
  };
  for (const auto& m : maps) {
    width += left_of(m) + m.cell_width * static_cast<int>(m.column_labels.size()) + gap;
    max_rows = std::max(max_rows, static_cast<int>(m.row_labels.size()));
  }
  const int height = top + cell_h * max_rows + 70;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"10\" y=\"18\" font-size=\"14\" font-weight=\"bold\">{}</text>\n",
      width, height, width, height, Esc(title));
  int x0 = 10;
  for (const auto& m : maps) {
    const int left = left_of(m), cell_w = m.cell_width;
    const int ox = x0 + left;
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">{}</text>\n", ox, top - 22,
                     Esc(m.title));
    for (std::size_t c = 0; c < m.column_labels.size(); ++c)
      s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       ox + cell_w * c + cell_w / 2, top - 6, Esc(m.column_labels[c]));
    for (std::size_t r = 0; r < m.row_labels.size(); ++r) {
      const int y = top + cell_h * static_cast<int>(r);
      s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", ox - 6,
                       y + cell_h / 2 + 4, Esc(m.row_labels[r]));
      for (std::size_t c = 0; c < m.column_labels.size(); ++c) {
        const double v = r < m.values.size() && c < m.values[r].size() ? m.values[r][c] : NAN;
        const int x = ox + cell_w * static_cast<int>(c);
        const bool frame = m.mark_sigma && std::isfinite(v) && std::abs(v) > 3.0;
        s += fmt::format(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" stroke=\"{}\" "
            "stroke-width=\"{}\"/>\n",
            x, y, cell_w, cell_h, Color(v / m.limit, m.diverging), frame ? "#000000" : "#ffffff",
            frame ? 2 : 1);
        if (std::isfinite(v)) {
          const bool bold = m.mark_sigma && std::abs(v) > 2.0;
          s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\"{}>{:.{}f}</text>\n",
                           x + cell_w / 2, y + cell_h / 2 + 4, bold ? " font-weight=\"bold\"" : "",
                           v, m.decimals);
        }
      }
    }
    const int bottom = top + cell_h * static_cast<int>(m.row_labels.size());
    if (!m.x_label.empty())
      s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       ox + cell_w * static_cast<int>(m.column_labels.size()) / 2, bottom + 18,
                       Esc(m.x_label));
    if (!m.y_label.empty())
      s += fmt::format(
          "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 {} "
          "{})\">{}</text>\n",
          x0 + 12, top + (bottom - top) / 2, x0 + 12, top + (bottom - top) / 2, Esc(m.y_label));
    x0 += left + cell_w * static_cast<int>(m.column_labels.size()) + gap;
  }
  if (!legend.empty())
    s += fmt::format("<text x=\"10\" y=\"{}\" fill=\"#444444\">{}</text>\n", height - 12,
                     Esc(legend));
  s += "</svg>\n";
  return s;
}

std::string BarChartSvg(const BarChart& chart) {
  const int left = 70, right = 20, top = 50, plot_h = 240, bottom = 70;
  const int ns = std::max<int>(1, static_cast<int>(chart.series.size()));
  const int bar_w = 26;
  std::size_t longest = 0;
  for (const auto& g : chart.groups) longest = std::max(longest, g.label.size());
  const int group_w = std::max(ns * bar_w + 34, 7 * static_cast<int>(longest) + 12);
  const int group_gap = group_w - ns * bar_w;
  const int plot_w = std::max(260, group_w * static_cast<int>(chart.groups.size()));
  const int width = left + plot_w + right + 150, height = top + plot_h + bottom;
  double vmax = 0.0;
  for (const auto& g : chart.groups)
    for (double v : g.values)
      if (std::isfinite(v)) vmax = std::max(vmax, v);
  for (double v : chart.reference_lines) vmax = std::max(vmax, v);
  if (!(vmax > 0.0)) vmax = 1.0;
  vmax *= 1.12;
  auto Y = [&](double v) { return top + plot_h - plot_h * v / vmax; };
  auto label = [&](double v) {
    return chart.percent ? fmt::format("{:.{}f} %", v, chart.decimals)
                         : fmt::format("{:.{}f}", v, chart.decimals);
  };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"10\" y=\"20\" font-size=\"14\" font-weight=\"bold\">{}</text>\n",
      width, height, width, height, Esc(chart.title));
  // Axis and ticks.
  s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", left, top,
                   left, top + plot_h);
  s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", left,
                   top + plot_h, left + plot_w, top + plot_h);
  for (int t = 0; t <= 4; ++t) {
    const double v = vmax / 1.12 * t / 4.0;
    s += fmt::format(
        "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n<line x1=\"{}\" y1=\"{:.1f}\" "
        "x2=\"{}\" y2=\"{:.1f}\" stroke=\"#dddddd\"/>\n",
        left - 4, Y(v) + 4, label(v), left, Y(v), left + plot_w, Y(v));
  }
  s += fmt::format(
      "<text x=\"16\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {})\">{}</text>\n",
      top + plot_h / 2, top + plot_h / 2, Esc(chart.y_label));
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const int gx = left + group_gap / 2 + group_w * static_cast<int>(g);
    for (std::size_t k = 0; k < chart.groups[g].values.size(); ++k) {
      const double v = chart.groups[g].values[k];
      if (!std::isfinite(v)) continue;
      const int x = gx + bar_w * static_cast<int>(k);
      const std::string color = k < chart.colors.size() ? chart.colors[k] : "#1f4e9a";
      s += fmt::format(
          "<rect x=\"{}\" y=\"{:.1f}\" width=\"{}\" height=\"{:.1f}\" fill=\"{}\"/>\n<text "
          "x=\"{}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"10\">{}</text>\n",
          x, Y(v), bar_w - 3, top + plot_h - Y(v), color, x + bar_w / 2, Y(v) - 3, label(v));
    }
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                     gx + ns * bar_w / 2, top + plot_h + 16, Esc(chart.groups[g].label));
  }
  for (std::size_t i = 0; i < chart.reference_lines.size(); ++i) {
    const double y = Y(chart.reference_lines[i]);
    s += fmt::format(
        "<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#555555\" "
        "stroke-dasharray=\"5,4\"/>\n",
        left, y, left + plot_w, y);
    if (i < chart.reference_labels.size())
      s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" fill=\"#555555\">{}</text>\n",
                       left + plot_w + 4, y + 4, Esc(chart.reference_labels[i]));
  }
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const int y = top + 14 + 18 * static_cast<int>(k) + 60;
    const std::string color = k < chart.colors.size() ? chart.colors[k] : "#1f4e9a";
    s += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\"/>\n<text x=\"{}\" "
        "y=\"{}\">{}</text>\n",
        left + plot_w + 8, y - 10, color, left + plot_w + 24, y, Esc(chart.series[k]));
  }
  s += "</svg>\n";
  return s;
}

}  // namespace soilbin::diagnose::internal
