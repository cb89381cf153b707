#include "soilbin/validation/report_format.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::validation {

const char* ToString(TableFormat f) {
  switch (f) {
    case TableFormat::kMarkdown:
      return "md";
    case TableFormat::kCsv:
      return "csv";
    case TableFormat::kLatex:
      return "tex";
    case TableFormat::kJson:
      return "json";
  }
  return "md";
}

Result<TableFormat> TableFormatFromString(std::string_view s) {
  for (TableFormat f :
       {TableFormat::kMarkdown, TableFormat::kCsv, TableFormat::kLatex, TableFormat::kJson})
    if (s == ToString(f)) return f;
  if (s == "markdown") return TableFormat::kMarkdown;
  if (s == "latex") return TableFormat::kLatex;
  return InvalidArgumentError(
      fmt::format("unknown table format '{}', expected md, csv, tex or json", s));
}

namespace {

// "mm2" -> "mm²", "m3" -> "m³"; other units unchanged.
std::string PrettyUnit(const std::string& unit) {
  if (EndsWith(unit, "2")) return unit.substr(0, unit.size() - 1) + "²";
  if (EndsWith(unit, "3")) return unit.substr(0, unit.size() - 1) + "³";
  return unit;
}

std::string LatexUnit(const std::string& unit) {
  if (EndsWith(unit, "2")) return unit.substr(0, unit.size() - 1) + "$^2$";
  if (EndsWith(unit, "3")) return unit.substr(0, unit.size() - 1) + "$^3$";
  return unit;
}

std::string LatexEscape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '%':
        out += "\\%";
        break;
      case '_':
        out += "\\_";
        break;
      case '&':
        out += "\\&";
        break;
      case '#':
        out += "\\#";
        break;
      case '$':
        out += "\\$";
        break;
      case '{':
        out += "\\{";
        break;
      case '}':
        out += "\\}";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string Fixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s == "-" + fmt::format("{:.{}f}", 0.0, decimals)) s = s.substr(1);  // No "-0.0".
  return s;
}

std::string OptionalFixed(const std::optional<double>& v, int decimals) {
  return v ? Fixed(*v, decimals) : "";
}

std::string WithUnit(const std::string& title, const std::string& unit) {
  return unit.empty() ? title : fmt::format("{} ({})", title, PrettyUnit(unit));
}

// Column headings shared by Markdown and LaTeX (LaTeX escapes them afterwards).
std::vector<std::string> Headings(const ValidationReport& r, const ResponseValidation& rv) {
  std::vector<std::string> h = r.factor_titles;
  const std::string u = rv.unit.empty() ? "" : " (" + PrettyUnit(rv.unit) + ")";
  h.push_back(r.spec.measured_label + " mean" + u);
  h.push_back("SD" + u);
  h.push_back("n");
  h.push_back(r.spec.simulated_label + u);
  h.push_back("RE (%)");
  h.push_back("z (SE)");
  return h;
}

std::vector<std::string> RowCells(const MatchedCondition& c, const stats::RowMetrics& m,
                                  const FormatOptions& o) {
  std::vector<std::string> cells = c.factor_values;
  cells.push_back(Fixed(c.pair.measured, o.value_decimals));
  cells.push_back(OptionalFixed(c.pair.measured_sd, o.value_decimals));
  cells.push_back(c.pair.measured_n ? std::to_string(*c.pair.measured_n) : "");
  cells.push_back(Fixed(c.pair.simulated, o.value_decimals));
  cells.push_back(Fixed(m.re_pct, o.re_decimals));
  cells.push_back(OptionalFixed(m.z, 2));
  return cells;
}

struct SummaryRow {
  std::string name;
  std::string value;
};

std::vector<SummaryRow> SummaryRows(const ResponseValidation& rv, const FormatOptions& o) {
  const auto& m = rv.metrics;
  const std::string u = rv.unit.empty() ? "" : " (" + PrettyUnit(rv.unit) + ")";
  return {{"AARE (%)", Fixed(m.aare_pct, o.metric_decimals)},
          {"RMSE" + u, Fixed(m.rmse, o.metric_decimals)},
          {"R²", m.r_squared ? Fixed(*m.r_squared, 3) : "undefined"}};
}

std::string UncertaintySentence(const ResponseValidation& rv) {
  const auto& m = rv.metrics;
  if (m.n_with_se == 0)
    return "No SDs given: residuals cannot be compared with measurement scatter.";
  return fmt::format(
      "Residuals in standard errors of the mean: χ² = {:.1f} on {} conditions (p = {:.3g}); "
      "{} beyond 2 SE, {} beyond 3 SE.",
      *m.chi_square, m.n_with_se, *m.chi_square_p, m.n_beyond_2se, m.n_beyond_3se);
}

std::string FactorText(const ValidationReport& r, const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i)
    out += (i ? ", " : "") + r.spec.factors[i] + " = " + values[i];
  return out;
}

}  // namespace

std::string DescribeDenominator(const ValidationReport& r) {
  const std::string& sim = r.spec.simulated_label;
  const std::string& exp = r.spec.measured_label;
  if (r.spec.denominator == stats::ReDenominator::kMeasured)
    return fmt::format("RE = ({} − {}) / {} × 100 % (Eq. 2; denominator: measured)", sim, exp, exp);
  return fmt::format(
      "RE = ({} − {}) / {} × 100 % (denominator: simulated, as in the article's published RE "
      "columns, not Eq. 2)",
      sim, exp, sim);
}

std::string FormatMarkdown(const ValidationReport& r, const FormatOptions& o) {
  std::string out =
      "# Validation: " + r.spec.simulated_label + " against " + r.spec.measured_label + "\n\n";
  out +=
      fmt::format("Measured: `{}`. Simulated: `{}`.\n\n", r.experiment_source, r.simulation_source);
  out += DescribeDenominator(r) + ". z = (simulated − measured) / SE, SE = sqrt(SD²/n).\n\n";
  for (const auto& rv : r.responses) {
    out += "## " + WithUnit(rv.title, rv.unit) + "\n\n";
    if (!rv.scored) {
      out +=
          "No condition compared: every shared condition is empty on one side (listed under "
          "*Missing values*).\n\n";
      continue;
    }
    const auto headings = Headings(r, rv);
    out += "| " + fmt::format("{}", fmt::join(headings, " | ")) + " |\n|";
    for (std::size_t i = 0; i < headings.size(); ++i) out += "---:|";
    out += "\n";
    for (std::size_t i = 0; i < rv.conditions.size(); ++i)
      out +=
          "| " +
          fmt::format("{}", fmt::join(RowCells(rv.conditions[i], rv.metrics.rows[i], o), " | ")) +
          " |\n";
    for (const auto& s : SummaryRows(rv, o)) {
      std::vector<std::string> cells(headings.size(), "");
      cells[0] = "**" + s.name + "**";
      cells[headings.size() - 2] = s.value;
      out += "| " + fmt::format("{}", fmt::join(cells, " | ")) + " |\n";
    }
    out += "\n" + UncertaintySentence(rv) + "\n\n";
    if (!rv.metrics.r_squared_note.empty())
      out += "R² is undefined: " + rv.metrics.r_squared_note + ".\n\n";
  }
  bool any_missing = false;
  for (const auto& rv : r.responses) any_missing = any_missing || !rv.missing.empty();
  if (any_missing) {
    out += "## Missing values (not compared)\n\n";
    for (const auto& rv : r.responses)
      for (const auto& m : rv.missing)
        out += fmt::format("- {}: empty in {} ({}:{}, {}:{}): {}\n", rv.response, ToString(m.table),
                           r.experiment_source, m.experiment_line, r.simulation_source,
                           m.simulation_line, FactorText(r, m.factor_values));
    out += "\n";
  }
  if (!r.unmatched.empty()) {
    out += "## Unmatched conditions\n\n";
    for (const auto& u : r.unmatched)
      out += fmt::format("- {} ({}:{}): {}\n", ToString(u.side), u.source, u.line,
                         FactorText(r, u.factor_values));
    out += "\n";
  }
  if (!o.generator.empty()) out += "<!-- " + o.generator + " -->\n";
  return out;
}

std::string FormatCsv(const ValidationReport& r) {
  std::vector<std::string> header = {"response"};
  for (const auto& f : r.spec.factors) header.push_back(f);
  for (const char* h : {"measured_mean", "measured_sd", "measured_n", "simulated", "simulated_sd",
                        "simulated_n", "residual", "re_pct", "re_denominator", "standard_error",
                        "z", "experiment_line", "simulation_line"})
    header.emplace_back(h);
  auto num = [](const std::optional<double>& v) { return v ? FormatDoubleRoundTrip(*v) : ""; };
  auto count = [](const std::optional<int>& v) { return v ? std::to_string(*v) : ""; };
  std::vector<std::vector<std::string>> rows;
  for (const auto& rv : r.responses) {
    for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
      const auto& c = rv.conditions[i];
      const auto& m = rv.metrics.rows[i];
      std::vector<std::string> row = {rv.response};
      row.insert(row.end(), c.factor_values.begin(), c.factor_values.end());
      row.push_back(FormatDoubleRoundTrip(c.pair.measured));
      row.push_back(num(c.pair.measured_sd));
      row.push_back(count(c.pair.measured_n));
      row.push_back(FormatDoubleRoundTrip(c.pair.simulated));
      row.push_back(num(c.pair.simulated_sd));
      row.push_back(count(c.pair.simulated_n));
      row.push_back(FormatDoubleRoundTrip(m.residual));
      row.push_back(FormatDoubleRoundTrip(m.re_pct));
      row.push_back(stats::ToString(r.spec.denominator));
      row.push_back(num(m.standard_error));
      row.push_back(num(m.z));
      row.push_back(std::to_string(c.experiment_line));
      row.push_back(std::to_string(c.simulation_line));
      rows.push_back(std::move(row));
    }
  }
  return io::FormatCsv(header, rows);
}

std::string FormatSummaryCsv(const ValidationReport& r) {
  const std::vector<std::string> header = {"response",     "unit",        "n",
                                           "aare_pct",     "rmse",        "mae",
                                           "mean_bias",    "r_squared",   "re_denominator",
                                           "n_with_se",    "chi_square",  "chi_square_p",
                                           "n_beyond_2se", "n_beyond_3se"};
  auto num = [](const std::optional<double>& v) { return v ? FormatDoubleRoundTrip(*v) : ""; };
  std::vector<std::vector<std::string>> rows;
  for (const auto& rv : r.responses) {
    const auto& m = rv.metrics;
    if (!rv.scored) {  // No condition compared: n = 0 and no metric.
      rows.push_back({rv.response, rv.unit, "0", "", "", "", "", "",
                      stats::ToString(r.spec.denominator), "0", "", "", "0", "0"});
      continue;
    }
    rows.push_back({rv.response, rv.unit, std::to_string(m.n), FormatDoubleRoundTrip(m.aare_pct),
                    FormatDoubleRoundTrip(m.rmse), FormatDoubleRoundTrip(m.mae),
                    FormatDoubleRoundTrip(m.mean_bias), num(m.r_squared),
                    stats::ToString(r.spec.denominator), std::to_string(m.n_with_se),
                    num(m.chi_square), num(m.chi_square_p), std::to_string(m.n_beyond_2se),
                    std::to_string(m.n_beyond_3se)});
  }
  return io::FormatCsv(header, rows);
}

std::string FormatLatex(const ValidationReport& r, const FormatOptions& o) {
  std::string out = "% Requires \\usepackage{booktabs}.\n";
  if (!o.generator.empty()) out += "% " + o.generator + "\n";
  out += "% " + LatexEscape(DescribeDenominator(r)) + "\n";
  for (const auto& rv : r.responses) {
    if (!rv.scored) {
      out += "% " + LatexEscape(rv.title) +
             ": no condition compared (every cell empty on a side).\n\n";
      continue;
    }
    auto headings = Headings(r, rv);
    const std::string u = rv.unit.empty() ? "" : " (" + LatexUnit(rv.unit) + ")";
    for (auto& h : headings) h = LatexEscape(h);
    // Units need math mode, so rebuild the unit-bearing headings from the raw parts.
    const std::size_t nf = r.factor_titles.size();
    headings[nf] = LatexEscape(r.spec.measured_label) + " mean" + u;
    headings[nf + 1] = "SD" + u;
    headings[nf + 3] = LatexEscape(r.spec.simulated_label) + u;
    headings[nf + 5] = "$z$ (SE)";
    out += "\\begin{table}[htbp]\n\\centering\n";
    out += "\\caption{" + LatexEscape(rv.title) + ": " + LatexEscape(r.spec.simulated_label) +
           " against " + LatexEscape(r.spec.measured_label) + ".}\n";
    out += "\\begin{tabular}{" + std::string(headings.size(), 'r') + "}\n\\toprule\n";
    out += fmt::format("{}", fmt::join(headings, " & ")) + " \\\\\n\\midrule\n";
    for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
      auto cells = RowCells(rv.conditions[i], rv.metrics.rows[i], o);
      for (auto& c : cells) c = LatexEscape(c);
      out += fmt::format("{}", fmt::join(cells, " & ")) + " \\\\\n";
    }
    out += "\\midrule\n";
    for (const auto& s : SummaryRows(rv, o)) {
      std::vector<std::string> cells(headings.size(), "");
      std::string name = s.name == "R²" ? "$R^2$" : LatexEscape(s.name);
      if (StartsWith(s.name, "RMSE")) name = "RMSE" + u;
      cells[0] = "\\multicolumn{" + std::to_string(nf) + "}{l}{" + name + "}";
      cells.erase(cells.begin() + 1, cells.begin() + static_cast<long>(nf));
      cells[cells.size() - 2] = s.value;
      out += fmt::format("{}", fmt::join(cells, " & ")) + " \\\\\n";
    }
    out += "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  }
  return out;
}

std::string FormatJson(const ValidationReport& r, const FormatOptions& o) {
  using nlohmann::ordered_json;
  ordered_json doc;
  if (!o.generator.empty()) doc["generator"] = o.generator;
  doc["experiment"] = r.experiment_source;
  doc["simulation"] = r.simulation_source;
  doc["re_denominator"] = stats::ToString(r.spec.denominator);
  doc["re_definition"] = DescribeDenominator(r);
  doc["factors"] = r.spec.factors;
  auto opt = [](const auto& v) { return v ? ordered_json(*v) : ordered_json(nullptr); };
  ordered_json responses = ordered_json::array();
  for (const auto& rv : r.responses) {
    const auto& m = rv.metrics;
    ordered_json j;
    j["response"] = rv.response;
    j["title"] = rv.title;
    j["unit"] = rv.unit;
    if (!rv.scored) j["scored"] = false;  // No condition compared: the metrics are empty.
    j["n"] = m.n;
    j["aare_pct"] = m.aare_pct;
    j["rmse"] = m.rmse;
    j["mae"] = m.mae;
    j["mean_bias"] = m.mean_bias;
    j["r_squared"] = opt(m.r_squared);
    if (!m.r_squared_note.empty()) j["r_squared_note"] = m.r_squared_note;
    j["n_with_se"] = m.n_with_se;
    j["chi_square"] = opt(m.chi_square);
    j["chi_square_p"] = opt(m.chi_square_p);
    j["n_beyond_2se"] = m.n_beyond_2se;
    j["n_beyond_3se"] = m.n_beyond_3se;
    ordered_json conditions = ordered_json::array();
    for (std::size_t i = 0; i < rv.conditions.size(); ++i) {
      const auto& c = rv.conditions[i];
      ordered_json cj;
      ordered_json factors;
      for (std::size_t f = 0; f < r.spec.factors.size(); ++f)
        factors[r.spec.factors[f]] = c.factor_values[f];
      cj["factors"] = factors;
      cj["measured_mean"] = c.pair.measured;
      cj["measured_sd"] = opt(c.pair.measured_sd);
      cj["measured_n"] = opt(c.pair.measured_n);
      cj["simulated"] = c.pair.simulated;
      cj["simulated_sd"] = opt(c.pair.simulated_sd);
      cj["simulated_n"] = opt(c.pair.simulated_n);
      cj["re_pct"] = m.rows[i].re_pct;
      cj["standard_error"] = opt(m.rows[i].standard_error);
      cj["z"] = opt(m.rows[i].z);
      cj["experiment_line"] = c.experiment_line;
      cj["simulation_line"] = c.simulation_line;
      conditions.push_back(cj);
    }
    j["conditions"] = conditions;
    if (!rv.missing.empty()) {  // Only when there are some: older readers see the same file.
      ordered_json missing = ordered_json::array();
      for (const auto& mv : rv.missing) {
        ordered_json mj;
        ordered_json factors;
        for (std::size_t f = 0; f < r.spec.factors.size(); ++f)
          factors[r.spec.factors[f]] = mv.factor_values[f];
        mj["factors"] = factors;
        mj["empty_in"] = ToString(mv.table);
        mj["experiment_line"] = mv.experiment_line;
        mj["simulation_line"] = mv.simulation_line;
        missing.push_back(mj);
      }
      j["missing"] = missing;
    }
    responses.push_back(j);
  }
  doc["responses"] = responses;
  ordered_json unmatched = ordered_json::array();
  for (const auto& u : r.unmatched) {
    ordered_json uj;
    uj["side"] = ToString(u.side);
    uj["source"] = u.source;
    uj["line"] = u.line;
    ordered_json factors;
    for (std::size_t f = 0; f < r.spec.factors.size(); ++f)
      factors[r.spec.factors[f]] = u.factor_values[f];
    uj["factors"] = factors;
    unmatched.push_back(uj);
  }
  doc["unmatched"] = unmatched;
  return doc.dump(2) + "\n";
}

std::string Format(const ValidationReport& r, TableFormat format, const FormatOptions& o) {
  switch (format) {
    case TableFormat::kMarkdown:
      return FormatMarkdown(r, o);
    case TableFormat::kCsv:
      return FormatCsv(r);
    case TableFormat::kLatex:
      return FormatLatex(r, o);
    case TableFormat::kJson:
      return FormatJson(r, o);
  }
  return "";
}

}  // namespace soilbin::validation
