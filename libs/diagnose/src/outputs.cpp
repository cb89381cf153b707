#include "soilbin/diagnose/outputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "soilbin/core/file_util.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/strings.h"
#include "soilbin/figure/figure.h"
#include "soilbin/report/html_report.h"
#include "soilbin/stats/metrics.h"
#include "soilbin/validation/report_format.h"
#include "soilbin/validation/validation_table.h"

namespace soilbin::diagnose {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string Num(double v) { return std::isfinite(v) ? FormatDoubleRoundTrip(v) : ""; }
std::string Fix(double v, int d) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, d) : "–"; }
std::string Sig(double v, int d = 3) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, d) : "–";
}
ordered_json JNum(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

// The chosen candidate's strength the outputs act on: the corrected one after a disagreeing
// confirmation, else θ̂.
double FinalTheta(const Diagnosis& d) {
  if (d.chosen < 0) return 0.0;
  if (d.confirmation && d.confirmation->candidate == d.candidates[d.chosen].name &&
      !d.confirmation->agrees)
    return d.confirmation->theta_corrected;
  return d.candidates[d.chosen].theta;
}

std::vector<std::string> FactorHeader(const Dataset& ds) { return ds.factors; }

// Levels of factor f in first-seen order, sorted numerically where possible.
std::vector<std::string> Levels(const Dataset& ds, std::size_t f) {
  std::vector<std::pair<double, std::string>> levels;
  std::set<std::string> seen;
  for (const auto& c : ds.conditions)
    if (seen.insert(c.factor_values[f]).second)
      levels.push_back({c.factor_numbers[f], c.factor_values[f]});
  std::stable_sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) {
    return std::isfinite(a.first) && std::isfinite(b.first) ? a.first < b.first : false;
  });
  std::vector<std::string> out;
  for (auto& l : levels) out.push_back(l.second);
  return out;
}

// z over the conditions of output o for a simulated grid, NaN where the grid has none.
std::vector<double> ZOf(const Dataset& ds, const Diagnosis& d, const Grid& sim, int o) {
  std::vector<double> z(ds.num_conditions(), kNaN);
  for (const auto& cell : d.cells)
    if (cell.output == o && std::isfinite(sim[o][cell.condition]))
      z[cell.condition] = (sim[o][cell.condition] - cell.measured) / cell.se;
  return z;
}

// The residual map of one output: rows = levels of factor 1 (depth), columns = factor 0 (speed);
// cells beyond 2 and 3 SE are starred, the colour saturates at ±4 SE for every map alike.
figure::Panel MapOf(const Dataset& ds, const std::vector<double>& z, const std::string& title) {
  figure::Panel panel;
  panel.title = title;
  const std::size_t fx = 0, fy = ds.factors.size() > 1 ? 1 : 0;
  figure::HeatMap m;
  m.x_labels = Levels(ds, fx);
  m.y_labels = ds.factors.size() > 1 ? Levels(ds, fy) : std::vector<std::string>{""};
  m.decimals = 1;
  m.marks = {2.0, 3.0};
  panel.x_label = ds.factors[fx];
  panel.y_label = ds.factors.size() > 1 ? ds.factors[fy] : "";
  m.values.assign(m.y_labels.size() * m.x_labels.size(), kNaN);
  for (int c = 0; c < ds.num_conditions(); ++c) {
    const auto& fv = ds.conditions[c].factor_values;
    const auto col = std::find(m.x_labels.begin(), m.x_labels.end(), fv[fx]) - m.x_labels.begin();
    const auto row =
        ds.factors.size() > 1
            ? std::find(m.y_labels.begin(), m.y_labels.end(), fv[fy]) - m.y_labels.begin()
            : 0;
    m.values[row * m.x_labels.size() + col] = z[c];
  }
  panel.heat_map = std::move(m);
  panel.color_scale = figure::ColorScale::kDiverging;
  panel.color_range = std::make_pair(-4.0, 4.0);
  panel.color_label = "z (SE)";
  return panel;
}

figure::Figure MapsFigure(const std::string& title, std::vector<figure::Panel> panels) {
  figure::Figure fig;
  fig.title = title;
  fig.width_px = 760;
  fig.panel_height_px = 300;
  fig.panels = std::move(panels);
  return fig;
}

Status WriteFile(const fs::path& path, const std::string& text, WriteSummary* summary) {
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(path, text));
  summary->files.push_back(path);
  return Status::Ok();
}

}  // namespace

Result<std::vector<StageMetrics>> ComputeStages(const Dataset& ds, const Diagnosis& d) {
  std::vector<std::pair<std::string, Grid>> grids{{"baseline", ds.baseline}};
  if (d.chosen >= 0)
    grids.push_back({"predicted", PredictedSimulation(ds, d.chosen, d.candidates[d.chosen].theta)});
  if (ds.confirmation) grids.push_back({"confirmed", ds.confirmation->simulated});
  std::vector<StageMetrics> out;
  for (auto& [name, grid] : grids) {
    StageMetrics s;
    s.stage = name;
    s.simulated = grid;
    for (int o = 0; o < ds.num_outputs(); ++o) {
      std::vector<stats::PairedValue> pairs;
      double chi2 = 0.0;
      int beyond = 0;
      for (const auto& cell : d.cells) {
        if (cell.output != o || !std::isfinite(grid[o][cell.condition])) continue;
        stats::PairedValue p;
        p.label = ds.conditions[cell.condition].label;
        p.measured = cell.measured;
        p.simulated = grid[o][cell.condition];
        pairs.push_back(p);
        const double z = (p.simulated - p.measured) / cell.se;
        chi2 += z * z;
        if (std::abs(z) > 2.0) ++beyond;
      }
      if (pairs.empty()) {
        s.aare_pct.push_back(kNaN);
        s.rmse.push_back(kNaN);
        s.r_squared.push_back(kNaN);
      } else {
        SOILBIN_ASSIGN_OR_RETURN(stats::ValidationMetrics m, stats::ComputeMetrics(pairs));
        s.aare_pct.push_back(m.aare_pct);
        s.rmse.push_back(m.rmse);
        s.r_squared.push_back(m.r_squared.value_or(kNaN));
      }
      s.chi2.push_back(chi2);
      s.beyond_2se.push_back(beyond);
      s.chi2_total += chi2;
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string FormatResidualsCsv(const Dataset& ds, const Diagnosis& d,
                               const std::vector<StageMetrics>& stages) {
  std::vector<std::string> header = FactorHeader(ds);
  for (const char* h : {"output", "measured_mean", "measured_sd", "measured_n", "baseline",
                        "se_measured", "s_dem", "se", "z_baseline", "flag"})
    header.push_back(h);
  for (std::size_t s = 1; s < stages.size(); ++s) {
    header.push_back(stages[s].stage);
    header.push_back("z_" + stages[s].stage);
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& cell : d.cells) {
    std::vector<std::string> row = ds.conditions[cell.condition].factor_values;
    const double az = std::abs(cell.z);
    row.insert(row.end(),
               {ds.outputs[cell.output], Num(cell.measured),
                Num(ds.measured_sd[cell.output][cell.condition]),
                std::to_string(ds.measured_n[cell.output][cell.condition]), Num(cell.baseline),
                Num(cell.se_measured), Num(cell.s_dem), Num(cell.se), Num(cell.z),
                az > 3.0   ? "beyond 3 SE"
                : az > 2.0 ? "beyond 2 SE"
                           : ""});
    for (std::size_t s = 1; s < stages.size(); ++s) {
      const double v = stages[s].simulated[cell.output][cell.condition];
      row.push_back(Num(v));
      row.push_back(std::isfinite(v) ? Num((v - cell.measured) / cell.se) : "");
    }
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string FormatCandidatesCsv(const Dataset& ds, const Diagnosis& d) {
  const std::vector<std::string> header{"candidate",
                                        "group",
                                        "effect",
                                        "pair",
                                        "parameter",
                                        "unit",
                                        "theta",
                                        "theta_se",
                                        "theta_ci_low",
                                        "theta_ci_high",
                                        "value",
                                        "value_se",
                                        "value_ci_low",
                                        "value_ci_high",
                                        "fingerprint_norm",
                                        "chi2",
                                        "delta_chi2",
                                        "share_explained",
                                        "p_boundary",
                                        "aicc",
                                        "log_bayes_factor",
                                        "posterior",
                                        "group_posterior",
                                        "loo_rms",
                                        "loo_wins",
                                        "verdict",
                                        "fingerprint_noise_norm",
                                        "kind",
                                        "theta_net",
                                        "theta_net_se",
                                        "p_net",
                                        "detectable_theta",
                                        "breaks_calibration"};
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < d.candidates.size(); ++k) {
    const CandidateScore& s = d.candidates[k];
    const Candidate& c = ds.candidates[k];
    rows.push_back({s.name,
                    d.groups[s.group].name,
                    c.effect,
                    c.pair,
                    c.parameter,
                    c.unit,
                    Num(s.theta),
                    Num(s.theta_se),
                    Num(s.theta_ci_low),
                    Num(s.theta_ci_high),
                    Num(s.value),
                    Num(s.value_se),
                    Num(s.value_ci_low),
                    Num(s.value_ci_high),
                    Num(s.fingerprint_norm),
                    Num(s.chi2),
                    Num(s.delta_chi2),
                    Num(s.share_explained),
                    Num(s.p_boundary),
                    Num(s.aicc),
                    Num(s.log_bayes_factor),
                    Num(s.posterior),
                    Num(d.groups[s.group].posterior),
                    Num(s.loo_rms),
                    std::to_string(s.loo_wins),
                    s.verdict,
                    Num(s.fingerprint_noise_norm),
                    s.kind,
                    s.has_net ? Num(s.theta_net) : "",
                    s.has_net ? Num(s.theta_net_se) : "",
                    s.has_net ? Num(s.p_net) : "",
                    Num(s.detectable_theta),
                    s.breaks_calibration ? "true" : "false"});
  }
  std::vector<std::string> none(header.size(), "");
  none[0] = "none";
  none[1] = "none";
  none[6] = "0";
  none[15] = Num(d.chi2_scoring);
  none[16] = "0";
  none[17] = "0";
  none[18] = "1";
  none[19] = Num(d.aicc_none);
  none[20] = "0";
  none[21] = Num(d.posterior_none);
  none[22] = Num(d.posterior_none);
  none[23] = Num(d.loo_rms_none);
  none[25] = d.chosen < 0 && d.chosen_shift < 0 ? "chosen" : "";
  rows.push_back(none);
  // The common shifts (one per output), after "none".
  for (const CandidateScore& s : d.shifts) {
    std::vector<std::string> row(header.size(), "");
    row[0] = s.name;
    row[1] = s.name;
    row[4] = "relative shift (θ = 1: 10 %)";
    row[6] = Num(s.theta);
    row[7] = Num(s.theta_se);
    row[8] = Num(s.theta_ci_low);
    row[9] = Num(s.theta_ci_high);
    row[10] = Num(s.value);
    row[11] = Num(s.value_se);
    row[14] = Num(s.fingerprint_norm);
    row[15] = Num(s.chi2);
    row[16] = Num(s.delta_chi2);
    row[17] = Num(s.share_explained);
    row[18] = Num(s.p_boundary);
    row[19] = Num(s.aicc);
    row[20] = Num(s.log_bayes_factor);
    row[21] = Num(s.posterior);
    row[22] = Num(s.posterior);
    row[25] = s.verdict;
    row[27] = "shift";
    row[31] = Num(s.detectable_theta);
    row[32] = "false";
    rows.push_back(std::move(row));
  }

  return io::FormatCsv(header, rows);
}

std::string FormatLooCsv(const Dataset& ds, const Diagnosis& d) {
  std::vector<std::string> header = FactorHeader(ds);
  header.push_back("winner_without");
  header.push_back("changes_winner");
  header.push_back("none_error");
  for (const auto& c : ds.candidates) header.push_back("theta_" + c.name);
  std::vector<std::vector<std::string>> rows;
  for (const auto& l : d.loo) {
    std::vector<std::string> row = ds.conditions[l.condition].factor_values;
    row.push_back(l.winner);
    row.push_back(l.changes_winner ? "true" : "false");
    row.push_back(Num(l.none_error));
    for (double t : l.theta) row.push_back(Num(t));
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string FormatStagesCsv(const Dataset& ds, const std::vector<StageMetrics>& stages) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : stages)
    for (int o = 0; o < ds.num_outputs(); ++o)
      rows.push_back({s.stage, ds.outputs[o], Num(s.aare_pct[o]), Num(s.rmse[o]),
                      Num(s.r_squared[o]), Num(s.chi2[o]), std::to_string(s.beyond_2se[o])});
  return io::FormatCsv({"stage", "output", "aare_pct", "rmse", "r_squared", "chi2", "beyond_2se"},
                       rows);
}

std::string FormatSimulationCsv(const Dataset& ds, const Grid& grid, const std::string& comment) {
  std::vector<std::string> header = FactorHeader(ds);
  for (const auto& o : ds.outputs) header.push_back(o);
  std::vector<std::vector<std::string>> rows;
  for (int c = 0; c < ds.num_conditions(); ++c) {
    bool any = false;
    std::vector<std::string> row = ds.conditions[c].factor_values;
    for (int o = 0; o < ds.num_outputs(); ++o) {
      row.push_back(Num(grid[o][c]));
      any = any || std::isfinite(grid[o][c]);
    }
    if (any) rows.push_back(std::move(row));
  }
  std::string text;
  for (const auto& line : SplitList(comment, '\n')) text += "# " + line + "\n";
  return text + io::FormatCsv(header, rows);
}

std::string FormatEffectOverrideJson(const Dataset& ds, const Diagnosis& d,
                                     const std::string& baseline_scenario,
                                     const std::string& generator) {
  // No override from a screening pass: the leading fingerprints are completed first.
  // Only an effect is handed to the DEM as an override: a recalibration is a change of the
  // calibrated scenario, a shift or a look-alike no model change at all.
  if (d.chosen < 0 || d.screening ||
      (d.verdict != Verdict::kEffect && d.verdict != Verdict::kGroup))
    return "";
  const Candidate& c = ds.candidates[d.chosen];
  const CandidateScore& s = d.candidates[d.chosen];
  const double theta = FinalTheta(d);
  std::string status = "predicted";
  double lo = s.value_ci_low, hi = s.value_ci_high;
  if (d.confirmation && d.confirmation->candidate == c.name) {
    const auto& cc = *d.confirmation;
    status = cc.agrees ? "confirmed" : (cc.rerun_recommended ? "rerun-recommended" : "corrected");
    if (!cc.agrees) {
      const double a = c.StrengthToValue(cc.theta_corrected_ci_low),
                   b = c.StrengthToValue(cc.theta_corrected_ci_high);
      lo = std::min(a, b);
      hi = std::max(a, b);
    }
  }
  ordered_json j;
  j["format"] = "soilbin-effect-override/1";
  j["generator"] = generator;
  j["baseline_scenario"] = baseline_scenario;
  j["note"] =
      "Apply on top of the baseline scenario; the baseline file itself is unchanged. Written by "
      "soilbin-diagnose.";
  j["status"] = status;
  ordered_json e;
  e["name"] = c.name;
  e["effect"] = c.effect;
  e["pair"] = c.pair;
  e["parameter"] = c.parameter;
  e["unit"] = c.unit;
  e["value"] = c.StrengthToValue(theta);
  e["value_ci95"] = {JNum(lo), JNum(hi)};
  e["baseline_value"] = c.baseline_value;
  e["reference_value"] = c.reference_value;
  e["theta"] = theta;
  e["posterior"] = s.posterior;
  ordered_json alternatives = ordered_json::array();
  if (d.chosen_group >= 0)
    for (int m : d.groups[d.chosen_group].members) {
      if (m == d.chosen) continue;
      const Candidate& a = ds.candidates[m];
      alternatives.push_back({{"name", a.name},
                              {"effect", a.effect},
                              {"pair", a.pair},
                              {"parameter", a.parameter},
                              {"value", a.StrengthToValue(d.candidates[m].theta)},
                              {"posterior", d.candidates[m].posterior}});
    }
  j["effects"] = ordered_json::array({e});
  j["indistinguishable_alternatives"] = alternatives;
  return j.dump(2) + "\n";
}

std::string FormatNextRunsCsv(const Dataset& ds, const Diagnosis& d) {
  std::vector<std::vector<std::string>> rows;
  if (d.screening) {
    for (int k : d.leading) {
      const Candidate& c = ds.candidates[k];
      for (int cond = 0; cond < ds.num_conditions(); ++cond) {
        // Not run there (every output empty); a run that gave no value for one output (no
        // rupture found) would give the same again (Diagnosis::no_value_cells).
        bool missing = true;
        for (int o = 0; o < ds.num_outputs(); ++o)
          missing = missing && !std::isfinite(c.simulated[o][cond]);
        if (!missing) continue;
        std::vector<std::string> row{"complete-fingerprint", c.name, c.parameter,
                                     Num(c.reference_value)};
        for (const auto& v : ds.conditions[cond].factor_values) row.push_back(v);
        rows.push_back(std::move(row));
      }
    }
  } else if (d.chosen >= 0 && d.verdict != Verdict::kAgrees) {
    const Candidate& c = ds.candidates[d.chosen];
    const bool need = !d.confirmation || d.confirmation->rerun_recommended;
    if (need) {
      const double value = c.StrengthToValue(FinalTheta(d));
      for (int cond = 0; cond < ds.num_conditions(); ++cond) {
        std::vector<std::string> row{d.confirmation ? "correction-rerun" : "confirmation", c.name,
                                     c.parameter, Num(value)};
        for (const auto& v : ds.conditions[cond].factor_values) row.push_back(v);
        rows.push_back(std::move(row));
      }
    }
  }
  std::vector<std::string> header{"action", "candidate", "parameter", "value"};
  for (const auto& f : ds.factors) header.push_back(f);
  return io::FormatCsv(header, rows);
}

std::string FormatDiagnosisJson(const Dataset& ds, const Diagnosis& d,
                                const std::vector<StageMetrics>& stages, const RunBudget& budget,
                                const std::string& generator) {
  ordered_json j;
  j["format"] = "soilbin-diagnosis/1";
  j["generator"] = generator;
  j["verdict"] = ToString(d.verdict);
  j["summary"] = d.summary;
  j["inputs"] = {{"experiment", ds.experiment_source},
                 {"baseline", ds.baseline_source},
                 {"seeds", ds.seed_sources}};
  ordered_json cands = ordered_json::array();
  for (const auto& c : ds.candidates) cands.push_back({{"name", c.name}, {"table", c.source}});
  j["inputs"]["candidates"] = cands;
  if (ds.confirmation)
    j["inputs"]["confirmation"] = {{"candidate", ds.confirmation->candidate},
                                   {"value", ds.confirmation->value},
                                   {"table", ds.confirmation->source}};
  j["factors"] = ds.factors;
  j["outputs"] = ds.outputs;
  j["options"] = {{"gate_alpha", d.options.gate_alpha},
                  {"prior", ToString(d.options.prior)},
                  {"prior_scale", d.options.prior_scale},
                  {"prior_mass_none", 0.5},
                  {"similarity_threshold", d.options.similarity_threshold},
                  {"pool_cv", d.options.uncertainty.pool_cv},
                  {"include_dem_scatter", d.options.uncertainty.include_dem_scatter},
                  {"confirm_tolerance_rel", d.options.confirm_tolerance_rel},
                  {"confirm_tolerance_abs", d.options.confirm_tolerance_abs},
                  {"profile_delta_chi2", d.options.profile_delta},
                  {"reference_is_dem", d.options.uncertainty.reference_is_dem},
                  {"fingerprint_correlation", d.options.fingerprint_correlation}};
  ordered_json unc = ordered_json::array();
  for (int o = 0; o < ds.num_outputs(); ++o)
    unc.push_back({{"output", ds.outputs[o]},
                   {"cv_pooled", d.uncertainty[o].cv_pooled},
                   {"cv_dof", d.uncertainty[o].cv_dof},
                   {"dem_cv", d.uncertainty[o].dem_cv},
                   {"dem_dof", d.uncertainty[o].dem_dof},
                   {"bed_cv", d.uncertainty[o].bed_cv},
                   {"bed_dof", d.uncertainty[o].bed_dof},
                   {"within_dem_cv", d.uncertainty[o].within_dem_cv},
                   {"preparation_cv", d.uncertainty[o].preparation_cv},
                   {"preparation_source", d.uncertainty[o].preparation_source}});
  j["uncertainty"] = unc;
  // The structured verdict: what the text says, as data.
  {
    const VerdictStatement& st = d.statement;
    ordered_json sj;
    sj["verdict"] = ToString(st.verdict);
    sj["named"] = st.named;
    sj["misses_something"] = st.misses_something;
    sj["resolution_limited"] = st.resolution_limited;
    sj["warnings"] = st.warnings;
    ordered_json steps = ordered_json::array();
    for (const auto& s : d.steps)
      steps.push_back({{"added", s.name},
                       {"joint", s.names},
                       {"theta", s.theta},
                       {"theta_se", s.theta_se},
                       {"theta_dof", s.theta_dof},
                       {"chi2_before", s.chi2_before},
                       {"chi2_after", s.chi2_after},
                       {"p_added", s.p_added},
                       {"p_left", s.p_left}});
    sj["steps"] = steps;
    if (st.outside.checked) {
      const OutsideListCheck& x = st.outside;
      ordered_json per = ordered_json::array();
      for (int o = 0; o < ds.num_outputs(); ++o)
        per.push_back({{"output", ds.outputs[o]},
                       {"theta", JNum(x.theta_per_output[o])},
                       {"theta_se", JNum(x.se_per_output[o])}});
      sj["outside_list"] = {{"candidate", ds.candidates[x.candidate].name},
                            {"per_output", per},
                            {"ratio_q", x.ratio_q},
                            {"ratio_dof", x.ratio_dof},
                            {"ratio_p", x.ratio_p},
                            {"ratio_theta", JNum(x.ratio_theta)},
                            {"ratio_fires", x.ratio_fires},
                            {"value_beyond_range", x.value_beyond_range},
                            {"interval_beyond_range", x.interval_beyond_range},
                            {"unoffered_alike", x.unoffered_alike},
                            {"evidence", x.evidence}};
    }
    ordered_json pat = ordered_json::array();
    for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(d.pattern.outputs.size()); ++o) {
      const auto& po = d.pattern.outputs[o];
      ordered_json trends = ordered_json::object();
      for (std::size_t f = 0; f < po.trend_t.size() && f < ds.factors.size(); ++f)
        trends[ds.factors[f]] = {{"slope_se_per_unit", JNum(po.slope_per_factor[f])},
                                 {"t", po.trend_t[f]}};
      pat.push_back({{"output", ds.outputs[o]},
                     {"mean_z", po.mean_z},
                     {"rms_z", po.rms_z},
                     {"beyond_2se", po.beyond_2se},
                     {"trends", trends}});
    }
    sj["residual_pattern"] = pat;
    ordered_json det = ordered_json::array();
    for (const auto* list : {&d.candidates, &d.shifts})
      for (const auto& s : *list)
        det.push_back({{"name", s.name},
                       {"kind", s.kind},
                       {"theta", JNum(s.detectable_theta)},
                       {"change_pct", s.detectable_change_pct}});
    sj["detectable"] = det;
    sj["detect_power"] = d.options.detect_power;
    ordered_json bud = ordered_json::array();
    for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(d.budget.size()); ++o) {
      const auto& b = d.budget[o];
      bud.push_back(
          {{"output", ds.outputs[o]},
           {"measurement", b.measurement},
           {"dem_scatter", b.dem_scatter},
           {"bed", b.bed},
           {"resolution", b.resolution >= 0 ? ordered_json(b.resolution) : ordered_json(nullptr)},
           {"residual", b.residual}});
    }
    sj["error_budget"] = bud;
    sj["gate"] = {{"chi2_gls", d.chi2_gls},
                  {"p_omnibus", d.chi2_baseline_p},
                  {"shift_t", d.shift_t},
                  {"shift_p", d.shift_p},
                  {"p", d.gate_p}};
    j["statement"] = sj;
  }
  j["misfit"] = {{"chi2", d.chi2_baseline},      {"cells", static_cast<int>(d.cells.size())},
                 {"p", d.chi2_baseline_p},       {"gate_passed", d.gate_passed},
                 {"scoring_cells", d.num_cells}, {"chi2_scoring", d.chi2_scoring},
                 {"screening", d.screening},     {"no_value_cells", d.no_value_cells}};
  ordered_json cs = ordered_json::array();
  for (std::size_t k = 0; k < d.candidates.size(); ++k) {
    const auto& s = d.candidates[k];
    cs.push_back({{"name", s.name},
                  {"group", d.groups[s.group].name},
                  {"theta", s.theta},
                  {"theta_unclipped", s.theta_unclipped},
                  {"theta_se", JNum(s.theta_se)},
                  {"theta_ci95", {JNum(s.theta_ci_low), JNum(s.theta_ci_high)}},
                  {"value", s.value},
                  {"value_ci95", {JNum(s.value_ci_low), JNum(s.value_ci_high)}},
                  {"unit", ds.candidates[k].unit},
                  {"fingerprint_norm", s.fingerprint_norm},
                  {"fingerprint_noise_norm", s.fingerprint_noise_norm},
                  {"chi2", s.chi2},
                  {"chi2_p", s.chi2_p},
                  {"delta_chi2", s.delta_chi2},
                  {"share_explained", s.share_explained},
                  {"p_boundary", s.p_boundary},
                  {"aicc", s.aicc},
                  {"log_bayes_factor", s.log_bayes_factor},
                  {"posterior", s.posterior},
                  {"loo_rms", s.loo_rms},
                  {"loo_wins", s.loo_wins},
                  {"verdict", s.verdict}});
  }
  cs.push_back({{"name", "none"},
                {"chi2", d.chi2_scoring},
                {"aicc", d.aicc_none},
                {"log_bayes_factor", 0.0},
                {"posterior", d.posterior_none},
                {"loo_rms", d.loo_rms_none}});
  j["candidates"] = cs;
  ordered_json groups = ordered_json::array();
  for (const auto& g : d.groups) groups.push_back({{"name", g.name}, {"posterior", g.posterior}});
  j["groups"] = groups;
  j["similarity"] = d.similarity;
  j["chosen"] = d.chosen >= 0 ? ordered_json(d.candidates[d.chosen].name) : ordered_json(nullptr);
  j["chosen_group"] =
      d.chosen_group >= 0 ? ordered_json(d.groups[d.chosen_group].name) : ordered_json(nullptr);
  ordered_json infl = ordered_json::array();
  for (int c : d.influential_conditions) infl.push_back(ds.conditions[c].label);
  j["influential_conditions"] = infl;
  ordered_json lead = ordered_json::array();
  for (int k : d.leading) lead.push_back(ds.candidates[k].name);
  j["leading_candidates"] = lead;
  if (d.confirmation) {
    const auto& cc = *d.confirmation;
    j["confirmation"] = {{"candidate", cc.candidate},
                         {"theta_run", cc.theta_run},
                         {"chi2_predicted", cc.chi2_predicted},
                         {"chi2_actual", cc.chi2_actual},
                         {"agrees", cc.agrees},
                         {"theta_corrected", cc.theta_corrected},
                         {"theta_corrected_ci95",
                          {JNum(cc.theta_corrected_ci_low), JNum(cc.theta_corrected_ci_high)}},
                         {"value_corrected", cc.value_corrected},
                         {"chi2_corrected_predicted", cc.chi2_corrected_predicted},
                         {"rerun_recommended", cc.rerun_recommended}};
  }
  ordered_json st = ordered_json::array();
  for (const auto& s : stages)
    for (int o = 0; o < ds.num_outputs(); ++o)
      st.push_back({{"stage", s.stage},
                    {"output", ds.outputs[o]},
                    {"aare_pct", JNum(s.aare_pct[o])},
                    {"rmse", JNum(s.rmse[o])},
                    {"r_squared", JNum(s.r_squared[o])},
                    {"chi2", s.chi2[o]},
                    {"beyond_2se", s.beyond_2se[o]}});
  j["stages"] = st;
  j["run_budget"] = {{"conditions", budget.conditions},
                     {"seeds", budget.seeds},
                     {"candidates", budget.candidates},
                     {"screening_conditions", budget.screening_conditions},
                     {"baseline_runs", budget.baseline_runs},
                     {"seed_runs", budget.seed_runs},
                     {"fingerprint_runs", budget.fingerprint_runs},
                     {"confirmation_runs", budget.confirmation_runs},
                     {"correction_runs", budget.correction_runs},
                     {"total", budget.total}};
  j["notes"] = ds.notes;
  return j.dump(2) + "\n";
}

namespace {

// ---- figures ----------------------------------------------------------------------------------

Result<std::string> RenderFigure(const figure::Figure& fig, const fs::path& stem,
                                 WriteSummary* summary) {
  SOILBIN_ASSIGN_OR_RETURN(figure::RenderSummary r, figure::Render(fig, stem));
  for (const auto& f : r.files) summary->files.push_back(f);
  return ReadFileToString(fs::path(stem.string() + ".svg"));
}

figure::Figure TrendsFigure(const Dataset& ds, const Diagnosis& d) {
  figure::Figure fig;
  fig.title = "Standardised residuals z = (DEM − measured)/SE against each factor";
  fig.panel_height_px = 300;
  static const char* kColors[] = {"#1f4e9a", "#c0392b", "#2e8b57", "#8e44ad"};
  for (std::size_t f = 0; f < ds.factors.size(); ++f) {
    figure::Panel p;
    p.x_label = ds.factors[f];
    p.y_label = "z (SE)";
    p.y_bands.push_back({-2.0, 2.0, "±2 SE", "#999999", 0.15});
    p.y_lines.push_back({0.0, "", "#000000", false});
    for (int o = 0; o < ds.num_outputs(); ++o) {
      figure::Series pts{ds.outputs[o],  {},  {}, figure::SeriesStyle::kPoints,
                         kColors[o % 4], 1.5, 1.3};
      std::map<double, std::pair<double, int>> mean;
      for (const auto& cell : d.cells) {
        if (cell.output != o) continue;
        const double x = ds.conditions[cell.condition].factor_numbers[f];
        if (!std::isfinite(x)) continue;
        // A small offset per output so that the points do not hide each other.
        pts.x.push_back(x);
        pts.y.push_back(cell.z);
        mean[x].first += cell.z;
        ++mean[x].second;
      }
      figure::Series line{
          ds.outputs[o] + " (mean)", {}, {}, figure::SeriesStyle::kLine, kColors[o % 4], 1.2};
      line.dashed = true;
      for (const auto& [x, m] : mean) {
        line.x.push_back(x);
        line.y.push_back(m.first / m.second);
      }
      if (!pts.x.empty()) {
        p.series.push_back(pts);
        p.series.push_back(line);
      }
    }
    if (!p.series.empty()) fig.panels.push_back(p);
  }
  return fig;
}

figure::Figure ProfileFigure(const Dataset& ds, const Diagnosis& d) {
  const CandidateScore& s = d.candidates[d.chosen];
  const std::vector<double> r = ResidualVector(d);
  const std::vector<double> f = FingerprintVector(ds, d, d.chosen);
  double hi = std::max({2.0 * s.theta + 3.0 * s.theta_se, s.theta_ci_high * 1.3, 0.5});
  if (d.confirmation)
    hi = std::max(hi, 1.3 * std::max(d.confirmation->theta_run, d.confirmation->theta_corrected));
  figure::Panel p;
  p.title = "Misfit profile of " + s.name;
  p.x_label = "θ (strength relative to the reference run)";
  p.y_label = "χ²";
  const std::vector<double>& v = d.fingerprint_noise;
  const bool noisy = std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  figure::Series lin{"linear model χ²(θ) = Σ(r − θf)²", {},        {},
                     figure::SeriesStyle::kLine,        "#1f4e9a", 2.0};
  figure::Series with_noise{"with the fingerprint's DEM noise: Σ(r − θf)²/(1 + vθ(θ − 1))",
                            {},
                            {},
                            figure::SeriesStyle::kLine,
                            "#888888",
                            1.2};
  with_noise.dashed = true;
  for (int i = 0; i <= 200; ++i) {
    const double th = hi * i / 200.0;
    lin.x.push_back(th);
    lin.y.push_back(MisfitProfile(r, f, {}, th));
    with_noise.x.push_back(th);
    with_noise.y.push_back(MisfitProfile(r, f, v, th));
  }
  p.series.push_back(lin);
  if (noisy) p.series.push_back(with_noise);
  p.x_intervals.push_back(
      {s.theta_ci_low, std::min(s.theta_ci_high, hi), "95 % interval", "#1f4e9a", 0.12});
  // The interval is the profile's Δχ² = 3.84 for exact fingerprints; with noisy ones it comes
  // from the corrected estimator's SE (docs/diagnose.md), so no line is drawn.
  if (!noisy)
    p.y_lines.push_back(
        {s.profile_min + d.options.profile_delta, "minimum + 3.84", "#555555", true});
  // The two DEM runs behind the linear model: the baseline (θ = 0) and the reference (θ = 1).
  double chi2_ref = 0.0;
  for (std::size_t c = 0; c < r.size(); ++c) chi2_ref += (r[c] - f[c]) * (r[c] - f[c]);
  figure::Series runs{"DEM runs: baseline (θ = 0), reference (θ = 1)",
                      {0.0, 1.0},
                      {d.chi2_scoring, chi2_ref},
                      figure::SeriesStyle::kPoints,
                      "#000000",
                      1.5,
                      1.6};
  if (d.confirmation && d.confirmation->candidate == s.name) {
    const auto& cc = *d.confirmation;
    figure::Series conf{"confirmation rerun",
                        {cc.theta_run},
                        {cc.chi2_actual},
                        figure::SeriesStyle::kPoints,
                        "#c0392b",
                        1.5,
                        2.0};
    p.series.push_back(conf);
    // The secant (chord) model through the baseline and the rerun.
    figure::Series chord{"secant model through the runs", {},        {},
                         figure::SeriesStyle::kLine,      "#c0392b", 1.5};
    chord.dashed = true;
    const double a = d.chi2_scoring;
    // χ²(θ) on the chord is quadratic: a − 2bθ + Gθ², fitted through θ = 0, the rerun, and the
    // corrected minimum.
    const double t1 = cc.theta_run, y1 = cc.chi2_actual;
    const double tm = cc.theta_corrected, ym = cc.chi2_corrected_predicted;
    // G from the minimum: ym = a − G tm² (vertex of a − 2bθ + Gθ², b = G tm).
    const double G = tm > 0 ? (a - ym) / (tm * tm) : (y1 - a) / (t1 * t1);
    for (int i = 0; i <= 200; ++i) {
      const double th = hi * i / 200.0;
      chord.x.push_back(th);
      chord.y.push_back(a - 2.0 * G * tm * th + G * th * th);
    }
    p.series.push_back(chord);
  }
  p.series.push_back(runs);
  p.x_range = std::make_pair(0.0, hi);
  figure::Figure fig;
  fig.panels.push_back(p);
  fig.panel_height_px = 360;
  return fig;
}

figure::Figure ParityFigure(const Dataset& ds, const Diagnosis& d,
                            const std::vector<StageMetrics>& stages) {
  figure::Figure fig;
  fig.title = "Parity: DEM against measured, before and after adding the effect";
  static const char* kColors[] = {"#888888", "#1f4e9a", "#c0392b"};
  for (int o = 0; o < ds.num_outputs(); ++o) {
    figure::Panel p;
    p.title = ds.output_titles[o];
    p.x_label = "measured";
    p.y_label = "DEM";
    p.legend_position = "top left";
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t s = 0; s < stages.size(); ++s) {
      figure::Series pts{stages[s].stage, {},  {}, figure::SeriesStyle::kPoints,
                         kColors[s % 3],  1.5, 1.2};
      for (const auto& cell : d.cells) {
        if (cell.output != o) continue;
        const double v = stages[s].simulated[o][cell.condition];
        if (!std::isfinite(v)) continue;
        pts.x.push_back(cell.measured);
        pts.y.push_back(v);
        lo = std::min({lo, cell.measured, v});
        hi = std::max({hi, cell.measured, v});
      }
      p.series.push_back(pts);
    }
    if (!(hi > lo)) continue;
    const double pad = 0.05 * (hi - lo);
    p.series.push_back({"1:1",
                        {lo - pad, hi + pad},
                        {lo - pad, hi + pad},
                        figure::SeriesStyle::kLine,
                        "#000000",
                        1.0});
    fig.panels.push_back(p);
  }
  return fig;
}

}  // namespace

Result<WriteSummary> WriteDiagnosis(const Dataset& ds, const Diagnosis& d, const RunBudget& budget,
                                    const WriteOptions& opt) {
  WriteSummary summary;
  const fs::path dir = opt.out_dir;
  // Inputs are never outputs.
  auto check = [&](const fs::path& out) -> Status {
    std::error_code ec;
    for (const auto& in : opt.inputs)
      if (fs::exists(in, ec) && fs::exists(out, ec) && fs::equivalent(in, out, ec))
        return InvalidArgumentError("refusing to overwrite the input " + in.string() + " with " +
                                    out.string());
    return Status::Ok();
  };
  auto write = [&](const std::string& name, const std::string& text) -> Status {
    const fs::path p = dir / name;
    SOILBIN_RETURN_IF_ERROR(check(p));
    return WriteFile(p, text, &summary);
  };
  SOILBIN_ASSIGN_OR_RETURN(std::vector<StageMetrics> stages, ComputeStages(ds, d));
  SOILBIN_RETURN_IF_ERROR(write("residuals.csv", FormatResidualsCsv(ds, d, stages)));
  SOILBIN_RETURN_IF_ERROR(write("candidates.csv", FormatCandidatesCsv(ds, d)));
  SOILBIN_RETURN_IF_ERROR(write("loo.csv", FormatLooCsv(ds, d)));
  SOILBIN_RETURN_IF_ERROR(write("stages.csv", FormatStagesCsv(ds, stages)));
  SOILBIN_RETURN_IF_ERROR(
      write("diagnosis.json", FormatDiagnosisJson(ds, d, stages, budget, opt.generator)));
  SOILBIN_RETURN_IF_ERROR(write("next_runs.csv", FormatNextRunsCsv(ds, d)));
  const std::string override_json =
      FormatEffectOverrideJson(ds, d, opt.baseline_scenario, opt.generator);
  if (!override_json.empty()) {
    SOILBIN_RETURN_IF_ERROR(write("effect_override.json", override_json));
    const Candidate& c = ds.candidates[d.chosen];
    SOILBIN_RETURN_IF_ERROR(write(
        "predicted_simulation.csv",
        FormatSimulationCsv(ds, PredictedSimulation(ds, d.chosen, d.candidates[d.chosen].theta),
                            fmt::format("Predicted by soilbin-diagnose (linear response, NOT a "
                                        "DEM run): baseline + θ·(fingerprint − baseline)\n"
                                        "{} = {:.6g} {} (θ = {:.4g})",
                                        c.parameter, d.candidates[d.chosen].value, c.unit,
                                        d.candidates[d.chosen].theta))));
  }
  // The article-layout validation tables before and after.
  if (opt.experiment) {
    validation::ValidationSpec spec;
    spec.factors = ds.factors;
    spec.responses = ds.outputs;
    // A prediction is NaN where its fingerprint has no value (e.g. no rupture found), possibly
    // at every condition the lab measured: that output is then written as not compared.
    spec.allow_unscored_response = true;
    for (const auto& s : stages) {
      SOILBIN_ASSIGN_OR_RETURN(
          io::CsvTable sim,
          io::ParseCsv(FormatSimulationCsv(ds, s.simulated, s.stage), "diagnose " + s.stage));
      SOILBIN_ASSIGN_OR_RETURN(validation::ValidationReport rep,
                               validation::BuildValidationReport(*opt.experiment, sim, spec));
      validation::FormatOptions fo;
      fo.generator = opt.generator;
      const std::string stem =
          s.stage == "baseline" ? "validation_before" : "validation_" + s.stage;
      SOILBIN_RETURN_IF_ERROR(write(stem + ".md", validation::FormatMarkdown(rep, fo)));
      SOILBIN_RETURN_IF_ERROR(write(stem + ".csv", validation::FormatSummaryCsv(rep)));
    }
  }
  if (!opt.html) return summary;

  // ---- the report -----------------------------------------------------------------------------
  const fs::path figs = dir / "figures";
  report::HtmlReport html("soilbin-diagnose: where the model fails and what is missing");
  html.AddHeading(2, "Verdict");
  html.AddParagraph(d.summary);
  if (d.verdict == Verdict::kAgrees)
    html.AddNotice("No effect is proposed: the gate found the baseline within the uncertainties.");
  if (!d.influential_conditions.empty()) {
    std::vector<std::string> labels;
    for (int c : d.influential_conditions) labels.push_back(ds.conditions[c].label);
    html.AddNotice(
        fmt::format("Leaving out {} changes the winner: one condition drives the "
                    "choice. Check those measurements before trusting the verdict.",
                    fmt::join(labels, "; ")));
  }
  for (const auto& n : ds.notes) html.AddNotice(n);
  // The structured verdict: the steps, what the data can see, the error budget.
  if (!d.steps.empty()) {
    std::vector<std::vector<report::Cell>> rows;
    for (std::size_t i = 0; i < d.steps.size(); ++i) {
      const DiagnosisStep& s = d.steps[i];
      std::vector<std::string> th;
      for (std::size_t j = 0; j < s.names.size(); ++j)
        th.push_back(fmt::format("{} {} ± {}", s.names[j], Sig(s.theta[j]),
                                 std::isfinite(s.theta_se[j]) ? Sig(s.theta_se[j]) : "∞"));
      rows.push_back({std::to_string(i + 1), s.name, Fix(s.chi2_before, 1), Fix(s.chi2_after, 1),
                      Sig(s.p_added), Sig(s.p_left), fmt::format("{}", fmt::join(th, ", "))});
    }
    html.AddTable({"step", "added", "χ² before", "χ² after", "p (added)", "p (left)", "joint θ"},
                  rows,
                  "The explanations added one after the other, each fitted jointly with those "
                  "before (generalised least squares with the shared offset).");
  }
  {
    std::vector<std::vector<report::Cell>> rows;
    for (const auto* list : {&d.candidates, &d.shifts})
      for (const auto& s : *list) {
        std::vector<std::string> ch;
        for (int o = 0;
             o < ds.num_outputs() && o < static_cast<int>(s.detectable_change_pct.size()); ++o)
          ch.push_back(fmt::format("{} {:+.1f} %", ds.outputs[o], s.detectable_change_pct[o]));
        rows.push_back({s.name, s.kind, Sig(s.detectable_theta),
                        fmt::format("{}", fmt::join(ch, ", ")), s.has_net ? Sig(s.theta_net) : "",
                        s.has_net ? Sig(s.p_net) : "",
                        s.breaks_calibration ? s.calibration_note : ""});
      }
    html.AddTable({"candidate", "kind", "detectable θ", "its change of the outputs", "θ net",
                   "p net", "breaks the calibration"},
                  rows,
                  fmt::format("What the diagnosis can see: the strength found at the gate's level "
                              "with {:.0f} % probability (shifts: θ = 1 is 10 %), and the effects' "
                              "fit jointly with the recalibrations.",
                              100.0 * d.options.detect_power));
  }
  {
    std::vector<std::vector<report::Cell>> rows;
    for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(d.budget.size()); ++o) {
      const ErrorBudgetLine& b = d.budget[o];
      const OutputUncertainty& u = d.uncertainty[o];
      rows.push_back({ds.outputs[o], Fix(100.0 * b.measurement, 2) + " %",
                      Fix(100.0 * b.dem_scatter, 2) + " %",
                      fmt::format("{:.2f} % (τ {:.2f} %, preparation {:.2f} %: {})", 100.0 * b.bed,
                                  100.0 * u.bed_cv, 100.0 * u.preparation_cv, u.preparation_source),
                      b.resolution >= 0 ? Fix(100.0 * b.resolution, 2) + " %" : "not given",
                      Fix(100.0 * b.residual, 2) + " %"});
    }
    html.AddTable(
        {"output", "measurement", "DEM scatter", "bed / preparation (shared)",
         "numerical (resolution)", "residual"},
        rows,
        "Error budget: RMS relative sizes over the conditions" +
            (ds.resolution_label.empty() ? std::string()
                                         : " (second resolution: " + ds.resolution_label + ")") +
            ".");
  }
  html.AddDefinitionList(
      {{"experiment", ds.experiment_source},
       {"baseline", ds.baseline_source},
       {"extra seed runs", std::to_string(ds.baseline_seeds.size())},
       {"candidates", std::to_string(ds.candidates.size())},
       {"conditions", std::to_string(ds.num_conditions())},
       {"prior on θ", fmt::format("{} (scale {:g}); P(none) = ½", ToString(d.options.prior),
                                  d.options.prior_scale)},
       {"gate", fmt::format("agrees when p > {:g}", d.options.gate_alpha)},
       {"generator", opt.generator}});
  html.AddRawHtml("<pre>" + report::HtmlEscape(budget.ToText()) + "</pre>");

  html.AddHeading(2, "Where the model fails");
  {
    std::vector<std::vector<report::Cell>> rows;
    for (int o = 0; o < ds.num_outputs(); ++o) {
      const auto& u = d.uncertainty[o];
      double chi2 = 0.0;
      int n = 0, b2 = 0, b3 = 0;
      for (const auto& c : d.cells)
        if (c.output == o) {
          chi2 += c.z * c.z;
          ++n;
          b2 += std::abs(c.z) > 2.0;
          b3 += std::abs(c.z) > 3.0;
        }
      rows.push_back({ds.outputs[o], Fix(100.0 * u.cv_pooled, 2) + " %", std::to_string(u.cv_dof),
                      Fix(100.0 * u.dem_cv, 2) + " %", std::to_string(u.dem_dof), Fix(chi2, 1),
                      std::to_string(n), Sig(stats::ChiSquareUpperTail(chi2, n)),
                      std::to_string(b2), std::to_string(b3)});
    }
    rows.push_back({"all", "", "", "", "", Fix(d.chi2_baseline, 1), std::to_string(d.cells.size()),
                    Sig(d.chi2_baseline_p), "", ""});
    html.AddTable(
        {"output", "pooled CV", "dof", "DEM CV", "dof", "χ²", "cells", "p", "> 2 SE", "> 3 SE"},
        rows,
        "Uncertainty and misfit per output. SE² = (CV_pool·ȳ)²/n + s_DEM², "
        "s_DEM = CV_DEM·ŷ.");
  }
  {
    std::vector<figure::Panel> maps;
    for (int o = 0; o < ds.num_outputs(); ++o)
      maps.push_back(MapOf(ds, ZOf(ds, d, ds.baseline, o), ds.outputs[o] + " (baseline)"));
    SOILBIN_ASSIGN_OR_RETURN(
        std::string svg,
        RenderFigure(MapsFigure("Residual map z = (DEM − measured)/SE; * beyond 2 SE, ** beyond 3",
                                std::move(maps)),
                     figs / "diagnose_residual_map", &summary));
    html.AddSvg(svg,
                "Standardised residuals of the baseline over speed × depth (red: the DEM "
                "over-predicts, blue: it under-predicts).");
  }
  {
    std::vector<std::vector<report::Cell>> rows;
    for (const auto& c : d.cells)
      if (std::abs(c.z) > 2.0)
        rows.push_back({ds.conditions[c.condition].label, ds.outputs[c.output], Sig(c.measured, 5),
                        Sig(c.baseline, 5), Sig(c.se, 3),
                        report::Cell(Fix(c.z, 2), std::abs(c.z) > 3.0 ? "bad" : "warn")});
    if (!rows.empty())
      html.AddTable({"condition", "output", "measured", "baseline", "SE", "z"}, rows,
                    "Conditions beyond 2 SE (beyond 3 SE marked).");
  }
  const figure::Figure trends = TrendsFigure(ds, d);
  if (!trends.panels.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(std::string svg,
                             RenderFigure(trends, figs / "diagnose_trends", &summary));
    html.AddSvg(svg,
                "Residuals against each factor, with the mean per level (dashed): a trend "
                "is a missing effect, scatter is noise.");
  }

  html.AddHeading(2, "Which effect is missing");
  if (!d.candidates.empty()) {
    std::vector<std::vector<report::Cell>> rows;
    for (std::size_t k = 0; k < d.candidates.size(); ++k) {
      const auto& s = d.candidates[k];
      const auto& c = ds.candidates[k];
      const std::string cls = static_cast<int>(k) == d.chosen ? "good" : "";
      rows.push_back({report::Cell(s.name, cls), d.groups[s.group].name,
                      fmt::format("{} ± {}", Sig(s.theta), Sig(s.theta_se, 2)),
                      fmt::format("{}–{}", Sig(s.theta_ci_low), Sig(s.theta_ci_high)),
                      fmt::format("{} {} ({}–{})", Sig(s.value, 4), c.unit, Sig(s.value_ci_low, 4),
                                  Sig(s.value_ci_high, 4)),
                      Fix(s.delta_chi2, 1), Fix(100.0 * s.share_explained, 1) + " %",
                      Sig(s.p_boundary), Fix(s.aicc, 1), Sig(std::exp(s.log_bayes_factor)),
                      Fix(100.0 * s.posterior, 1) + " %", Fix(s.loo_rms, 2),
                      report::Cell(s.verdict, cls)});
    }
    rows.push_back({report::Cell("none", d.chosen < 0 ? "good" : ""), "none", "0", "", "", "0",
                    "0 %", "1", Fix(d.aicc_none, 1), "1", Fix(100.0 * d.posterior_none, 1) + " %",
                    Fix(d.loo_rms_none, 2), d.chosen < 0 ? "chosen" : ""});
    html.AddTable({"candidate", "group", "θ ± SE", "θ 95 %", "value (95 %)", "Δχ²", "explained",
                   "p (boundary)", "AICc", "BF vs none", "posterior", "LOO error", "verdict"},
                  rows,
                  "θ is the strength relative to the reference run; Δχ² the misfit removed; p "
                  "the chi-bar-square p-value; BF the Bayes factor against no effect; LOO error "
                  "the RMS leave-one-condition-out prediction error in SE.");
    figure::Figure post;
    post.width_px = 760;
    post.panel_height_px = 320;
    figure::Panel bars_panel;
    bars_panel.title = "Posterior probability (none has half the prior mass)";
    bars_panel.y_label = "posterior (%)";
    bars_panel.y_range = std::make_pair(0.0, 100.0);
    bars_panel.legend = false;
    figure::Bars bars;
    figure::BarGroup posterior{"posterior", {}, {}, "#1f4e9a"};
    for (const auto& s : d.candidates) {
      bars.categories.push_back(s.name);
      posterior.values.push_back(100.0 * s.posterior);
    }
    bars.categories.push_back("none");
    posterior.values.push_back(100.0 * d.posterior_none);
    bars.groups = {posterior};
    bars_panel.bars = std::move(bars);
    post.panels = {bars_panel};
    SOILBIN_ASSIGN_OR_RETURN(std::string bsvg,
                             RenderFigure(post, figs / "diagnose_posterior", &summary));
    html.AddSvg(bsvg, "Posterior over the candidates and 'none'.");
    figure::Panel sim_panel;
    sim_panel.title = fmt::format("Fingerprint similarity cos(f_j, f_k); above {:g}: one group",
                                  d.options.similarity_threshold);
    figure::HeatMap sim;
    sim.decimals = 2;
    for (const auto& s : d.candidates) {
      sim.x_labels.push_back(s.name);
      sim.y_labels.push_back(s.name);
    }
    for (const auto& row : d.similarity)
      sim.values.insert(sim.values.end(), row.begin(), row.end());
    sim_panel.heat_map = std::move(sim);
    sim_panel.color_scale = figure::ColorScale::kDiverging;
    sim_panel.color_range = std::make_pair(-1.0, 1.0);
    sim_panel.color_label = "cosine";
    SOILBIN_ASSIGN_OR_RETURN(
        std::string ssvg,
        RenderFigure(MapsFigure("", {sim_panel}), figs / "diagnose_similarity", &summary));
    html.AddSvg(ssvg, "Cosine similarity of the fingerprints in standardised units.");
    if (!d.loo.empty()) {
      std::vector<std::vector<report::Cell>> lrows;
      for (const auto& l : d.loo)
        lrows.push_back({ds.conditions[l.condition].label,
                         report::Cell(l.winner, l.changes_winner ? "bad" : ""),
                         Fix(l.none_error, 1)});
      html.AddTable({"left out", "winner without it", "Σ r² there"}, lrows,
                    "Leave-one-condition-out: the winner refitted without each condition.");
    }
    if (d.screening) {
      std::vector<std::string> lead;
      for (int k : d.leading) lead.push_back(ds.candidates[k].name);
      html.AddNotice(fmt::format(
          "Screening pass ({} of {} cells). Complete the fingerprints of: {}; the others can be "
          "dropped (next_runs.csv lists the runs).",
          d.num_cells, d.cells.size(), fmt::join(lead, ", ")));
    }
  } else {
    html.AddParagraph("No candidate fingerprints were given.");
  }

  if (d.chosen >= 0 && d.verdict != Verdict::kAgrees && d.verdict != Verdict::kNoneExplains) {
    html.AddHeading(2, "Add it and watch the error fall");
    SOILBIN_ASSIGN_OR_RETURN(
        std::string psvg, RenderFigure(ProfileFigure(ds, d), figs / "diagnose_profile", &summary));
    html.AddSvg(
        psvg,
        "Misfit profile of the chosen effect (dashed: with the fingerprint's own DEM noise, "
        "where seed runs measure it), the 95 % interval, and the DEM runs.");
    if (d.confirmation) {
      const auto& cc = *d.confirmation;
      html.AddDefinitionList(
          {{"rerun at θ", Sig(cc.theta_run, 4)},
           {"χ² predicted", Fix(cc.chi2_predicted, 1)},
           {"χ² of the rerun", Fix(cc.chi2_actual, 1)},
           {"agrees", cc.agrees ? "yes" : "no"},
           {"secant θ'",
            fmt::format("{} ({}–{})", Sig(cc.theta_corrected, 4), Sig(cc.theta_corrected_ci_low, 3),
                        Sig(cc.theta_corrected_ci_high, 3))},
           {"value at θ'", Sig(cc.value_corrected, 5) + " " + ds.candidates[d.chosen].unit},
           {"rerun recommended", cc.rerun_recommended ? "yes (next_runs.csv)" : "no"}});
    }
  }
  {
    std::vector<std::vector<report::Cell>> rows;
    for (const auto& s : stages)
      for (int o = 0; o < ds.num_outputs(); ++o)
        rows.push_back({s.stage, ds.outputs[o], Fix(s.aare_pct[o], 2), Sig(s.rmse[o], 4),
                        Fix(s.r_squared[o], 3), Fix(s.chi2[o], 1),
                        std::to_string(s.beyond_2se[o])});
    html.AddTable({"stage", "output", "AARE %", "RMSE", "R²", "χ²", "> 2 SE"}, rows,
                  "Validation metrics before and after (predicted: linear response at θ̂; "
                  "confirmed: the DEM rerun).");
    if (stages.size() > 1) {
      figure::Figure falls;
      falls.width_px = 760;
      falls.panel_height_px = 340;
      figure::Panel fp;
      fp.title = "The error falls: AARE per output";
      fp.y_label = "AARE (%)";
      fp.legend_position = "outside right top";
      figure::Bars bars;
      static const char* kColors[] = {"#888888", "#1f4e9a", "#c0392b"};
      for (int o = 0; o < ds.num_outputs(); ++o) bars.categories.push_back(ds.outputs[o]);
      for (std::size_t s = 0; s < stages.size(); ++s) {
        figure::BarGroup g{stages[s].stage, {}, {}, kColors[s % 3]};
        for (int o = 0; o < ds.num_outputs(); ++o) g.values.push_back(stages[s].aare_pct[o]);
        bars.groups.push_back(std::move(g));
      }
      fp.bars = std::move(bars);
      // The noise level: the AARE a perfect model would show, ≈ √(2/π)·CV/√n.
      static const char* kNoiseColors[] = {"#444444", "#8e44ad", "#2e8b57", "#d35400"};
      for (int o = 0; o < ds.num_outputs(); ++o) {
        double mean_n = 0.0;
        for (int n : ds.measured_n[o]) mean_n += n;
        mean_n /= ds.num_conditions();
        fp.y_lines.push_back(
            {100.0 * std::sqrt(2.0 / M_PI) * d.uncertainty[o].cv_pooled / std::sqrt(mean_n),
             "noise " + ds.outputs[o], kNoiseColors[o % 4], true});
      }
      falls.panels = {fp};
      SOILBIN_ASSIGN_OR_RETURN(std::string esvg,
                               RenderFigure(falls, figs / "diagnose_error_falls", &summary));
      html.AddSvg(esvg,
                  "AARE before (baseline), predicted with the effect, and confirmed by the "
                  "rerun; dashed: the AARE expected from measurement noise alone.");
      std::vector<figure::Panel> maps;
      for (std::size_t s = 1; s < stages.size(); ++s)
        for (int o = 0; o < ds.num_outputs(); ++o)
          maps.push_back(MapOf(ds, ZOf(ds, d, stages[s].simulated, o),
                               ds.outputs[o] + " (" + stages[s].stage + ")"));
      SOILBIN_ASSIGN_OR_RETURN(
          std::string msvg,
          RenderFigure(
              MapsFigure("Residual map after adding the effect (same scale)", std::move(maps)),
              figs / "diagnose_residual_map_after", &summary));
      html.AddSvg(msvg, "Standardised residuals with the effect added.");
      SOILBIN_ASSIGN_OR_RETURN(
          std::string parity,
          RenderFigure(ParityFigure(ds, d, stages), figs / "diagnose_parity", &summary));
      html.AddSvg(parity, "Parity before and after.");
    }
  }
  html.AddHeading(2, "Files");
  std::string list;
  for (const auto& f : summary.files) list += fs::relative(f, dir).string() + "\n";
  html.AddRawHtml("<pre>" + report::HtmlEscape(list) + "</pre>");
  summary.html = dir / "diagnosis.html";
  SOILBIN_RETURN_IF_ERROR(check(summary.html));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(summary.html, html.Render()));
  summary.files.push_back(summary.html);
  return summary;
}

}  // namespace soilbin::diagnose
