#include "soilbin/stats/report.h"

#include <fmt/format.h>

#include <cmath>

#include "soilbin/core/strings.h"

namespace soilbin::stats {

namespace {

std::string Escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Num(double v) { return std::isnan(v) ? "" : FormatDoubleRoundTrip(v); }
std::string Opt(const std::optional<double>& v) { return v ? Num(*v) : ""; }

std::string Line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s + "\n";
}

std::string AnovaRowCsv(const AnovaRow& r) {
  return Line({Escape(r.source), std::to_string(r.df), Num(r.sum_sq), Num(r.mean_sq),
               Opt(r.f_value), Opt(r.p_value)});
}

std::string PValue(const std::optional<double>& p) {
  if (!p) return "";
  if (*p < 1e-4) return "< 0.0001";
  return fmt::format("{:.4f}", *p);
}

}  // namespace

std::string FormatDesignCsv(const Design& design) {
  std::vector<std::string> header = {"std_order", "run_order", "point_type"};
  for (const Factor& f : design.factors) header.push_back(Escape(f.name));
  for (const Factor& f : design.factors) header.push_back(Escape(f.name + "_coded"));
  std::string out = Line(header);
  for (const DesignRun& r : design.runs) {
    std::vector<std::string> row = {std::to_string(r.standard_order), std::to_string(r.run_order),
                                    ToString(r.type)};
    for (double v : r.natural) row.push_back(Num(v));
    for (double v : r.coded) row.push_back(Num(v));
    out += Line(row);
  }
  return out;
}

std::string FormatCoefficientsCsv(const ResponseSurface& fit) {
  std::string out = "term,estimate,std_error,t_value,p_value\n";
  for (const CoefficientRow& c : fit.coefficient_table)
    out +=
        Line({Escape(c.term), Num(c.estimate), Num(c.std_error), Num(c.t_value), Num(c.p_value)});
  return out;
}

std::string FormatAnovaCsv(const ResponseSurface& fit, bool sequential) {
  std::string out = "source,df,sum_sq,mean_sq,f_value,p_value\n";
  for (const AnovaRow& r : sequential ? fit.anova_sequential : fit.anova_partial)
    out += AnovaRowCsv(r);
  return out;
}

std::string FormatFittedCsv(const ResponseSurface& fit, const Eigen::MatrixXd& natural) {
  std::vector<std::string> header = {"run"};
  for (const Factor& f : fit.factors) header.push_back(Escape(f.name));
  for (const char* c : {"observed", "fitted", "residual", "leverage"}) header.push_back(c);
  std::string out = Line(header);
  for (Eigen::Index i = 0; i < fit.fitted.size(); ++i) {
    std::vector<std::string> row = {std::to_string(i + 1)};
    for (Eigen::Index j = 0; j < natural.cols(); ++j) row.push_back(Num(natural(i, j)));
    row.push_back(Num(fit.fitted(i) + fit.residuals(i)));
    row.push_back(Num(fit.fitted(i)));
    row.push_back(Num(fit.residuals(i)));
    row.push_back(Num(fit.leverage(i)));
    out += Line(row);
  }
  return out;
}

std::string FormatSurfaceGridCsv(const ResponseSurface& fit, const SurfaceGrid& grid) {
  std::string out = Line({Escape(fit.factors[grid.factor_x].name),
                          Escape(fit.factors[grid.factor_y].name), "predicted", "std_error"});
  const std::size_t nx = grid.x.size();
  for (std::size_t iy = 0; iy < grid.y.size(); ++iy)
    for (std::size_t ix = 0; ix < nx; ++ix)
      out += Line({Num(grid.x[ix]), Num(grid.y[iy]), Num(grid.predicted[iy * nx + ix]),
                   Num(grid.std_error[iy * nx + ix])});
  return out;
}

std::string FormatFitReport(const ResponseSurface& fit) {
  std::string s = fmt::format("Response {}: {} model terms, {} runs ({} distinct settings)\n",
                              fit.response, fit.num_terms, fit.num_runs, fit.num_distinct_points);
  s += "  factors (coded −1..+1): ";
  for (std::size_t j = 0; j < fit.factors.size(); ++j)
    s += fmt::format("{}{} = {} [{}, {}] {}", j ? "; " : "", FactorLetter(static_cast<int>(j)),
                     fit.factors[j].name, fit.factors[j].low, fit.factors[j].high,
                     fit.factors[j].unit);
  s += "\n\n  ANOVA (partial sums of squares, type III)\n";
  s += fmt::format("  {:<20} {:>14} {:>4} {:>14} {:>10} {:>9}\n", "source", "sum of squares", "df",
                   "mean square", "F", "p");
  for (const AnovaRow& r : fit.anova_partial)
    s += fmt::format("  {:<20} {:>14.6g} {:>4} {:>14.6g} {:>10} {:>9}\n", r.source, r.sum_sq, r.df,
                     r.mean_sq, r.f_value ? fmt::format("{:.4g}", *r.f_value) : "",
                     PValue(r.p_value));
  s += fmt::format(
      "\n  std. dev. {:.6g}   mean {:.6g}   C.V. {:.3g} %   R² {:.4f}   adj. R² {:.4f}   pred. "
      "R² {}   PRESS {}   adeq. precision {:.3g}\n",
      fit.sigma, fit.mean, fit.cv_pct, fit.r_squared, fit.adj_r_squared,
      fit.pred_r_squared ? fmt::format("{:.4f}", *fit.pred_r_squared) : "n/a",
      fit.press ? fmt::format("{:.6g}", *fit.press) : "n/a", fit.adequate_precision);
  if (fit.pred_r_squared && fit.adj_r_squared - *fit.pred_r_squared > 0.2)
    s += "  note: predicted R² is more than 0.2 below adjusted R²: the model may not predict new "
         "points well (few runs, influential points, or a model too large)\n";
  if (!fit.removed_terms.empty())
    s += fmt::format("  removed by backward elimination: {}\n", fmt::join(fit.removed_terms, ", "));
  s += "\n  coefficients (coded units)\n";
  s += fmt::format("  {:<12} {:>14} {:>12} {:>9} {:>9}\n", "term", "estimate", "std. error", "t",
                   "p");
  for (const CoefficientRow& c : fit.coefficient_table)
    s += fmt::format("  {:<12} {:>14.6g} {:>12.4g} {:>9.3f} {:>9}\n", c.term, c.estimate,
                     c.std_error, c.t_value, PValue(c.p_value));
  s += "\n  " + fit.EquationCoded() + "\n";
  if (fit.stationary) {
    const StationaryPoint& sp = *fit.stationary;
    if (sp.nature == StationaryNature::kRidge) {
      s += "  stationary point: none (a ridge: B is singular)\n";
    } else {
      s += fmt::format("  stationary point ({}{}): ", ToString(sp.nature),
                       sp.inside_region ? ", inside the region" : ", outside the region");
      for (std::size_t j = 0; j < sp.natural.size(); ++j)
        s += fmt::format("{}{} = {:.6g} {} (coded {:.4g})", j ? ", " : "", fit.factors[j].name,
                         sp.natural[j], fit.factors[j].unit, sp.coded[j]);
      s += fmt::format("; predicted {:.6g}\n", sp.predicted);
    }
    s += "  canonical eigenvalues:";
    for (Eigen::Index j = 0; j < sp.eigenvalues.size(); ++j)
      s += fmt::format(" {:.6g}", sp.eigenvalues(j));
    s += "\n";
  }
  return s;
}

std::string FormatDesirabilityPointsCsv(const std::vector<const ResponseSurface*>& surfaces,
                                        const std::vector<DesirabilityPoint>& points) {
  std::vector<std::string> header;
  SOILBIN_CHECK(!surfaces.empty());
  for (const Factor& f : surfaces[0]->factors) header.push_back(Escape(f.name));
  for (const auto* s : surfaces) header.push_back(Escape(s->response));
  for (const auto* s : surfaces) header.push_back(Escape("d_" + s->response));
  header.push_back("D");
  std::string out = Line(header);
  for (const DesirabilityPoint& p : points) {
    std::vector<std::string> row;
    for (double v : p.natural) row.push_back(Num(v));
    for (double v : p.responses) row.push_back(Num(v));
    for (double v : p.desirabilities) row.push_back(Num(v));
    row.push_back(Num(p.overall));
    out += Line(row);
  }
  return out;
}

}  // namespace soilbin::stats
