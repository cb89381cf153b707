// Small hand-drawn SVG charts the figure library does not draw: heat maps (residual maps,
// similarity matrix) and labelled bar charts (posterior, error falls). Self-contained SVG with
// text, so they embed in the HTML report and stand alone in docs/figures.
#ifndef SOILBIN_DIAGNOSE_SRC_SVG_CHART_H_
#define SOILBIN_DIAGNOSE_SRC_SVG_CHART_H_

#include <string>
#include <vector>

namespace soilbin::diagnose::internal {

struct HeatMap {
  std::string title;
  std::vector<std::string> column_labels;   // x (e.g. speeds)
  std::vector<std::string> row_labels;      // y (e.g. depths), drawn top to bottom
  std::vector<std::vector<double>> values;  // [row][column], NaN: empty cell
  double limit = 4.0;                       // Colour saturates at ±limit.
  bool diverging = true;  // Blue–white–red about 0; else white–red from 0 to limit.
  int decimals = 1;
  bool mark_sigma = false;  // Bold text beyond 2, a black frame beyond 3.
  std::string x_label, y_label;
  int cell_width = 64;  // px; wider for long column labels.
};

// Several heat maps side by side in one SVG.
std::string HeatMapsSvg(const std::string& title, const std::vector<HeatMap>& maps,
                        const std::string& legend);

struct BarGroup {
  std::string label;           // Group label on the x axis.
  std::vector<double> values;  // One per series.
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> series;  // Legend names.
  std::vector<std::string> colors;  // One per series.
  std::vector<BarGroup> groups;
  std::vector<double> reference_lines;  // Dashed horizontal lines (e.g. the noise level).
  std::vector<std::string> reference_labels;
  int decimals = 2;
  bool percent = false;
};

std::string BarChartSvg(const BarChart& chart);

}  // namespace soilbin::diagnose::internal

#endif  // SOILBIN_DIAGNOSE_SRC_SVG_CHART_H_
