#include "soilbin/validation/validation_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "soilbin/core/file_util.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/strings.h"
#include "soilbin/figure/figure.h"
#include "soilbin/report/html_report.h"

namespace soilbin::validation {

bool HtmlReportOptions::IsValid(std::string* error) const {
  if (prefix.empty()) {
    if (error) *error = "the report prefix is empty";
    return false;
  }
  if (!(parity_band_pct > 0.0 && parity_band_pct < 100.0)) {
    if (error) *error = "the parity band must be between 0 and 100 %";
    return false;
  }
  return true;
}

namespace {

std::string UnitSuffix(const ResponseValidation& rv) {
  return rv.unit.empty() ? "" : " (" + rv.unit + ")";
}

figure::Panel ParityPanel(const ValidationReport& r, const ResponseValidation& rv,
                          double band_pct) {
  figure::Panel p;
  p.title = "Parity: " + rv.title;
  p.x_label = r.spec.measured_label + UnitSuffix(rv);
  p.y_label = r.spec.simulated_label + UnitSuffix(rv);
  p.legend_position = "top left";
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  figure::Series points{"conditions", {}, {}, figure::SeriesStyle::kPoints, "#1f4e9a", 1.5, 1.2};
  figure::Series bars{"±1 SD (measured)", {}, {}, figure::SeriesStyle::kLine, "#1f4e9a", 1.0};
  for (const auto& c : rv.conditions) {
    const double y = c.pair.measured;
    const double s = c.pair.simulated;
    const double sd = c.pair.measured_sd.value_or(0.0);
    points.x.push_back(y);
    points.y.push_back(s);
    if (sd > 0.0) {  // One series; NaN separates the bars.
      bars.x.insert(bars.x.end(), {y - sd, y + sd, y});
      bars.y.insert(bars.y.end(), {s, s, kNaN});
    }
    lo = std::min({lo, y - sd, s});
    hi = std::max({hi, y + sd, s});
  }
  const double pad = 0.08 * (hi - lo > 0 ? hi - lo : std::max(1.0, std::abs(hi)));
  lo = std::max(0.0, lo - pad);
  hi += pad;
  const double f = band_pct / 100.0;
  p.series.push_back({"1:1", {lo, hi}, {lo, hi}, figure::SeriesStyle::kLine, "#000000", 1.0});
  p.series.push_back({fmt::format("±{:g} %", band_pct),
                      {lo, hi},
                      {lo * (1 + f), hi * (1 + f)},
                      figure::SeriesStyle::kLine,
                      "#888888",
                      1.0,
                      0.5,
                      true});
  p.series.push_back({"",
                      {lo, hi},
                      {lo * (1 - f), hi * (1 - f)},
                      figure::SeriesStyle::kLine,
                      "#888888",
                      1.0,
                      0.5,
                      true});
  if (!bars.x.empty()) p.series.push_back(bars);
  p.series.push_back(points);
  p.x_range = std::make_pair(lo, hi);
  p.y_range = std::make_pair(lo, hi);
  return p;
}

// z (or RE where no SE is known) against one factor; one series per level of the other factors
// would over-plot with few conditions, so all conditions share one series.
figure::Panel ResidualPanel(const ValidationReport& r, const ResponseValidation& rv,
                            std::size_t factor, bool use_z) {
  figure::Panel p;
  p.title = fmt::format("{} residuals against {}", rv.title, r.factor_titles[factor]);
  p.x_label = r.factor_titles[factor];
  p.y_label = use_z ? "z = (simulated − measured) / SE" : "RE (%)";
  p.legend_position = "top right";
  figure::Series s{use_z ? "z per condition" : "RE per condition",
                   {},
                   {},
                   figure::SeriesStyle::kPoints,
                   "#b03030",
                   1.5,
                   1.2};
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -xmin;
  for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
    const auto x = ParseDouble(rv.conditions[i].factor_values[factor]);
    const auto& m = rv.metrics.rows[i];
    if (!x || (use_z && !m.z)) continue;
    s.x.push_back(*x);
    s.y.push_back(use_z ? *m.z : m.re_pct);
    xmin = std::min(xmin, *x);
    xmax = std::max(xmax, *x);
  }
  if (use_z) p.y_bands.push_back({-2.0, 2.0, "±2 SE", "#4a9a4a", 0.15});
  p.y_lines.push_back({0.0, "", "#000000", true});
  p.series.push_back(s);
  if (xmin < xmax) {
    const double pad = 0.05 * (xmax - xmin);
    p.x_range = std::make_pair(xmin - pad, xmax + pad);
  }
  return p;
}

std::string ZClass(const std::optional<double>& z) {
  if (!z) return "";
  if (std::abs(*z) > 3.0) return "bad";
  if (std::abs(*z) > 2.0) return "warn";
  return "";
}

}  // namespace

Result<HtmlReportSummary> WriteValidationHtml(const ValidationReport& r,
                                              const HtmlReportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  HtmlReportSummary summary;
  report::HtmlReport html(
      fmt::format("Validation: {} against {}", r.spec.simulated_label, r.spec.measured_label));
  html.AddDefinitionList({{"measured", r.experiment_source},
                          {"simulated", r.simulation_source},
                          {"factors", fmt::format("{}", fmt::join(r.spec.factors, ", "))},
                          {"relative error", DescribeDenominator(r)},
                          {"generated by", options.format.generator}});
  if (!r.unmatched.empty()) {
    std::string text = fmt::format("{} condition(s) are on one side only:", r.unmatched.size());
    for (const auto& u : r.unmatched)
      text += fmt::format(" [{} {}:{}: {}]", ToString(u.side), u.source, u.line,
                          fmt::join(u.factor_values, ", "));
    html.AddNotice(text);
  }
  for (const auto& rv : r.responses)
    if (!rv.missing.empty()) {
      std::string text =
          fmt::format("{}: {} condition(s) have an empty cell and are not compared:", rv.response,
                      rv.missing.size());
      for (const auto& m : rv.missing)
        text += fmt::format(" [empty in {}: {}:{}, {}:{}: {}]", ToString(m.table),
                            r.experiment_source, m.experiment_line, r.simulation_source,
                            m.simulation_line, fmt::join(m.factor_values, ", "));
      html.AddNotice(text);
    }
  const FormatOptions& fo = options.format;
  for (const auto& rv : r.responses) {
    const auto& m = rv.metrics;
    html.AddHeading(2, rv.title + UnitSuffix(rv));
    if (!rv.scored) {
      html.AddParagraph(
          "No condition compared: every shared condition is empty on one side (see the notices).");
      continue;
    }
    html.AddParagraph(fmt::format(
        "{} conditions: AARE {:.2f} %, RMSE {:.3g}{}, MAE {:.3g}, mean bias {:+.3g}, R² {}.", m.n,
        m.aare_pct, m.rmse, rv.unit.empty() ? "" : " " + rv.unit, m.mae, m.mean_bias,
        m.r_squared ? fmt::format("{:.3f}", *m.r_squared)
                    : "undefined (" + m.r_squared_note + ")"));
    if (m.chi_square)
      html.AddParagraph(fmt::format(
          "Against the measurement scatter: χ² = {:.1f} on {} conditions, p = {:.3g}; {} "
          "condition(s) beyond 2 SE and {} beyond 3 SE. {}",
          *m.chi_square, m.n_with_se, *m.chi_square_p, m.n_beyond_2se, m.n_beyond_3se,
          *m.chi_square_p < 0.05
              ? "The model differs from the measurements by more than their scatter explains."
              : "The differences are within what the measurement scatter explains."));

    figure::Figure fig;
    fig.width_px = 900;
    fig.panel_height_px = 420;
    fig.panels.push_back(ParityPanel(r, rv, options.parity_band_pct));
    const bool use_z = m.n_with_se > 0;
    for (std::size_t f = 0; f < r.spec.factors.size(); ++f) {
      bool numeric = true;
      for (const auto& c : rv.conditions) numeric = numeric && ParseDouble(c.factor_values[f]);
      if (numeric) fig.panels.push_back(ResidualPanel(r, rv, f, use_z));
    }
    const auto stem = options.out_dir / "figures" / (options.prefix + "_" + rv.response);
    SOILBIN_ASSIGN_OR_RETURN(figure::RenderSummary rendered, figure::Render(fig, stem));
    summary.figures.insert(summary.figures.end(), rendered.files.begin(), rendered.files.end());
    auto svg_path = stem;
    svg_path += ".svg";
    SOILBIN_ASSIGN_OR_RETURN(std::string svg, ReadFileToString(svg_path));
    html.AddSvg(svg, fmt::format("{}: parity plot ({} against {}, ±{:g} % lines, bars ±1 SD of "
                                 "the measured mean) and residuals against each factor.",
                                 rv.title, r.spec.simulated_label, r.spec.measured_label,
                                 options.parity_band_pct));

    std::vector<std::string> header = r.factor_titles;
    for (const char* h : {"measured mean", "SD", "n", "simulated", "RE (%)", "z (SE)"})
      header.emplace_back(h);
    std::vector<std::vector<report::Cell>> rows;
    for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
      const auto& c = rv.conditions[i];
      const auto& row = m.rows[i];
      std::vector<report::Cell> cells;
      for (const auto& v : c.factor_values) cells.emplace_back(v);
      cells.emplace_back(fmt::format("{:.{}f}", c.pair.measured, fo.value_decimals));
      cells.emplace_back(
          c.pair.measured_sd ? fmt::format("{:.{}f}", *c.pair.measured_sd, fo.value_decimals) : "");
      cells.emplace_back(c.pair.measured_n ? std::to_string(*c.pair.measured_n) : "");
      cells.emplace_back(fmt::format("{:.{}f}", c.pair.simulated, fo.value_decimals));
      cells.emplace_back(fmt::format("{:.{}f}", row.re_pct, fo.re_decimals));
      cells.emplace_back(row.z ? fmt::format("{:.2f}", *row.z) : "", ZClass(row.z));
      rows.push_back(std::move(cells));
    }
    html.AddTable(header, rows,
                  fmt::format("{}: per condition (|z| > 2 marked, > 3 in red)", rv.title));
  }
  summary.html = options.out_dir / (options.prefix + ".html");
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(summary.html, html.Render()));
  return summary;
}

}  // namespace soilbin::validation
