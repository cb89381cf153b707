#include "soilbin/diagnose/dataset.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "soilbin/core/numbers.h"
#include "soilbin/core/strings.h"
#include "soilbin/validation/validation_table.h"

namespace soilbin::diagnose {
namespace {

std::string Key(const std::vector<std::string>& values) {
  std::string key;
  for (const auto& v : values) {
    key += std::string(Trim(v));
    key += '\x1f';
  }
  return key;
}

// `allow_unscored`: an output with no shared cell is kept as all missing (a candidate's table),
// not an error (the baseline's, which the diagnosis cannot do without).
Result<validation::ValidationReport> Join(const io::CsvTable& experiment,
                                          const io::CsvTable& simulation,
                                          const std::vector<std::string>& factors,
                                          const std::vector<std::string>& outputs,
                                          bool allow_unscored = false) {
  validation::ValidationSpec spec;
  spec.factors = factors;
  spec.responses = outputs;
  spec.allow_unscored_response = allow_unscored;
  std::string error;
  if (!spec.IsValid(&error)) return InvalidArgumentError(error);
  return validation::BuildValidationReport(experiment, simulation, spec);
}

void NoteUnmatched(const validation::ValidationReport& report, bool experiment_side_too,
                   std::vector<std::string>* notes) {
  if (!notes) return;
  for (const auto& u : report.unmatched) {
    if (u.side == validation::UnmatchedCondition::Side::kExperimentOnly && !experiment_side_too)
      continue;
    notes->push_back(fmt::format("{} condition at {}:{} ({}) is not used",
                                 validation::ToString(u.side), u.source, u.line,
                                 fmt::join(u.factor_values, ", ")));
  }
}

// The value of `output` (its `R` or `R_mean` column) in the row of the simulation table `t` at
// `line`, NaN when empty: for a cell only the experiment lacks. Which cells the lab measured says
// nothing about the DEM runs, so their scatter and the bed's offset are estimated over every
// condition the runs cover (a session whose truth found no rupture at some conditions would
// otherwise estimate them on fewer conditions, and the bed's τ from 4 seeds falls to 0 easily).
double SimulatedAt(const io::CsvTable& t, int line, const std::string& output) {
  std::size_t col = 0;
  if (t.HasColumn(output)) {
    col = *t.ColumnIndex(output);
  } else if (t.HasColumn(output + "_mean")) {
    col = *t.ColumnIndex(output + "_mean");
  } else {
    return kNaN;
  }
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    if (t.line_of_row(r) != line) continue;
    if (Trim(t.cell(r, col)).empty()) return kNaN;
    auto v = t.Number(r, col);
    return v.ok() ? *v : kNaN;
  }
  return kNaN;
}

}  // namespace

const char* ToString(CandidateKind k) {
  return k == CandidateKind::kEffect ? "effect" : "recalibration";
}

Result<CandidateKind> CandidateKindFromString(std::string_view s) {
  if (s == "effect") return CandidateKind::kEffect;
  if (s == "recalibration") return CandidateKind::kRecalibration;
  return InvalidArgumentError(
      fmt::format("unknown candidate kind '{}' (expected 'effect' or 'recalibration')", s));
}

SharedOffsetEstimate EstimateSharedOffset(const std::vector<std::vector<double>>& runs) {
  SharedOffsetEstimate est;
  const int m = static_cast<int>(runs.size());
  if (m < 2) return est;
  std::vector<int> conds;
  for (std::size_t c = 0; c < runs[0].size(); ++c) {
    bool ok = true;
    double mean = 0.0;
    for (const auto& r : runs) {
      ok = ok && c < r.size() && std::isfinite(r[c]);
      if (ok) mean += r[c];
    }
    if (ok && mean != 0.0) conds.push_back(static_cast<int>(c));
  }
  const int nc = static_cast<int>(conds.size());
  if (nc < 2) return est;
  // e_jc = y_jc / ȳ_c − 1.
  std::vector<std::vector<double>> e(m, std::vector<double>(nc));
  for (int k = 0; k < nc; ++k) {
    double mean = 0.0;
    for (int j = 0; j < m; ++j) mean += runs[j][conds[k]];
    mean /= m;
    for (int j = 0; j < m; ++j) e[j][k] = runs[j][conds[k]] / mean - 1.0;
  }
  double ss_run = 0.0, ss_res = 0.0;
  for (int j = 0; j < m; ++j) {
    double bar = 0.0;
    for (double x : e[j]) bar += x;
    bar /= nc;
    ss_run += nc * bar * bar;
    for (double x : e[j]) ss_res += (x - bar) * (x - bar);
  }
  est.runs = m;
  est.conditions = nc;
  est.ms_run = ss_run / (m - 1);
  est.ms_res = ss_res / ((m - 1.0) * (nc - 1.0));
  est.within = std::sqrt(est.ms_res);
  est.tau = std::sqrt(std::max(0.0, (est.ms_run - est.ms_res) / nc));
  return est;
}

int Dataset::CandidateIndex(const std::string& name) const {
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (candidates[k].name == name) return static_cast<int>(k);
  return -1;
}

Status Dataset::Validate() const {
  const std::size_t no = outputs.size(), nc = conditions.size();
  if (no == 0) return InvalidArgumentError("the dataset has no outputs");
  if (nc == 0) return InvalidArgumentError("the dataset has no conditions");
  auto grid_ok = [&](const Grid& g, const std::string& what) -> Status {
    if (g.size() != no) return InternalError(what + ": wrong number of outputs");
    for (const auto& row : g)
      if (row.size() != nc) return InternalError(what + ": wrong number of conditions");
    return Status::Ok();
  };
  SOILBIN_RETURN_IF_ERROR(grid_ok(measured_mean, "measured means"));
  SOILBIN_RETURN_IF_ERROR(grid_ok(measured_sd, "measured SDs"));
  SOILBIN_RETURN_IF_ERROR(grid_ok(baseline, "baseline"));
  for (const auto& g : baseline_seeds) SOILBIN_RETURN_IF_ERROR(grid_ok(g, "seed run"));
  std::set<std::string> names;
  for (const auto& c : candidates) {
    SOILBIN_RETURN_IF_ERROR(grid_ok(c.simulated, "candidate " + c.name));
    if (c.name.empty()) return InvalidArgumentError("a candidate has no name");
    if (!names.insert(c.name).second)
      return InvalidArgumentError("candidate '" + c.name + "' is given twice");
    if (!(std::isfinite(c.ValuePerTheta()) && c.ValuePerTheta() != 0.0))
      return InvalidArgumentError(
          fmt::format("candidate '{}': reference_value ({}) must differ from baseline_value ({})",
                      c.name, c.reference_value, c.baseline_value));
  }
  if (confirmation) {
    SOILBIN_RETURN_IF_ERROR(grid_ok(confirmation->simulated, "confirmation"));
    if (CandidateIndex(confirmation->candidate) < 0)
      return InvalidArgumentError("the confirmation run names candidate '" +
                                  confirmation->candidate + "', which is not a candidate");
  }
  if (measured_n.size() != no) return InternalError("replicate counts: wrong size");
  for (std::size_t o = 0; o < no; ++o) {
    int cells = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const std::string where = fmt::format("{} at {}", outputs[o], conditions[c].label);
      // NaN is a missing cell (not measured, or the run gave no value); ±inf is an error.
      if (std::isinf(measured_mean[o][c]) || std::isinf(baseline[o][c]))
        return DataError(where + ": measured mean and baseline must be finite (or missing)");
      if (!(measured_sd[o][c] >= 0.0) && !std::isnan(measured_sd[o][c]))
        return DataError(where + ": negative SD");
      if (measured_n[o][c] < 1) return DataError(where + ": replicate count below 1");
      if (HasCell(static_cast<int>(o), static_cast<int>(c))) ++cells;
    }
    if (cells == 0)
      return DataError(fmt::format("{}: no condition has both a measured mean and a baseline value",
                                   outputs[o]));
  }
  return Status::Ok();
}

Result<Dataset> LoadBaseline(const io::CsvTable& experiment, const io::CsvTable& baseline,
                             const std::vector<std::string>& factors,
                             const std::vector<std::string>& outputs) {
  SOILBIN_ASSIGN_OR_RETURN(validation::ValidationReport report,
                           Join(experiment, baseline, factors, outputs));
  Dataset d;
  d.factors = factors;
  d.outputs = outputs;
  d.experiment_source = experiment.source();
  d.baseline_source = baseline.source();
  NoteUnmatched(report, /*experiment_side_too=*/true, &d.notes);
  if (report.responses.empty() || report.responses[0].conditions.empty())
    return DataError(fmt::format("{} and {} share no condition (factors {})", experiment.source(),
                                 baseline.source(), fmt::join(factors, ", ")));
  // Every shared condition is, for each response, either compared or missing (an empty cell on a
  // side); the conditions of the dataset are all of them, in the report's common order.
  struct Shared {
    int order;
    const std::vector<std::string>* factor_values;
    int experiment_line;
  };
  std::vector<Shared> shared;
  for (const auto& mc : report.responses[0].conditions)
    shared.push_back({mc.order, &mc.factor_values, mc.experiment_line});
  for (const auto& mv : report.responses[0].missing)
    shared.push_back({mv.order, &mv.factor_values, mv.experiment_line});
  std::sort(shared.begin(), shared.end(),
            [](const Shared& a, const Shared& b) { return a.order < b.order; });
  std::map<int, int> index_of_order;
  for (const auto& sc : shared) {
    index_of_order[sc.order] = static_cast<int>(d.conditions.size());
    Condition c;
    c.factor_values = *sc.factor_values;
    c.experiment_line = sc.experiment_line;
    for (std::size_t f = 0; f < factors.size(); ++f) {
      c.factor_numbers.push_back(ParseDouble(Trim((*sc.factor_values)[f])).value_or(kNaN));
      c.label += fmt::format("{}{}={}", f ? " " : "", factors[f], (*sc.factor_values)[f]);
    }
    d.conditions.push_back(std::move(c));
  }
  const std::size_t nc = d.conditions.size();
  d.measured_mean.assign(outputs.size(), std::vector<double>(nc, kNaN));
  d.measured_sd = d.measured_mean;
  d.baseline = d.measured_mean;
  d.measured_n.assign(outputs.size(), std::vector<int>(nc, 1));
  for (std::size_t o = 0; o < report.responses.size(); ++o) {
    const auto& rv = report.responses[o];
    d.output_titles.push_back(rv.title.empty() ? rv.response : rv.title);
    if (rv.conditions.size() + rv.missing.size() != nc)
      return InternalError("the join gave different condition sets per output");
    for (const auto& mc : rv.conditions) {
      const int c = index_of_order.at(mc.order);
      const auto& p = mc.pair;
      d.measured_mean[o][c] = p.measured;
      d.measured_sd[o][c] = p.measured_sd.value_or(kNaN);
      d.measured_n[o][c] = p.measured_n.value_or(1);
      d.baseline[o][c] = p.simulated;
    }
    // A missing cell: the diagnosis leaves it out (Dataset::HasCell). A baseline value where
    // only the measurement is missing is kept for the DEM's scatter (SimulatedAt).
    for (const auto& mv : rv.missing) {
      const int c = index_of_order.at(mv.order);
      const bool exp_empty = mv.table != validation::MissingValue::Table::kSimulation;
      const bool sim_empty = mv.table != validation::MissingValue::Table::kExperiment;
      if (!sim_empty) d.baseline[o][c] = SimulatedAt(baseline, mv.simulation_line, outputs[o]);
      d.notes.push_back(
          fmt::format("{} at {}: no {}{}{} ({}); the cell is left out of the diagnosis", outputs[o],
                      d.conditions[c].label, exp_empty ? "measured value" : "",
                      exp_empty && sim_empty ? " and no " : "", sim_empty ? "baseline value" : "",
                      exp_empty && sim_empty
                          ? fmt::format("{}:{}, {}:{}", experiment.source(), mv.experiment_line,
                                        baseline.source(), mv.simulation_line)
                      : exp_empty ? fmt::format("{}:{}", experiment.source(), mv.experiment_line)
                                  : fmt::format("{}:{}", baseline.source(), mv.simulation_line)));
    }
  }
  SOILBIN_RETURN_IF_ERROR(d.Validate());
  return d;
}

Result<Grid> AlignSimulation(const Dataset& dataset, const io::CsvTable& experiment,
                             const io::CsvTable& simulation, std::vector<std::string>* notes) {
  SOILBIN_ASSIGN_OR_RETURN(validation::ValidationReport report,
                           Join(experiment, simulation, dataset.factors, dataset.outputs,
                                /*allow_unscored=*/true));
  NoteUnmatched(report, /*experiment_side_too=*/false, notes);
  std::map<std::string, int> index;
  for (int c = 0; c < dataset.num_conditions(); ++c)
    index[Key(dataset.conditions[c].factor_values)] = c;
  Grid g(dataset.outputs.size(), std::vector<double>(dataset.conditions.size(), kNaN));
  for (std::size_t o = 0; o < report.responses.size(); ++o)
    for (const auto& mc : report.responses[o].conditions) {
      const auto it = index.find(Key(mc.factor_values));
      if (it != index.end()) g[o][it->second] = mc.pair.simulated;
    }
  // Where only the experiment is empty the run's value is kept (SimulatedAt).
  for (std::size_t o = 0; o < report.responses.size(); ++o)
    for (const auto& mv : report.responses[o].missing) {
      if (mv.table != validation::MissingValue::Table::kExperiment) continue;
      const auto it = index.find(Key(mv.factor_values));
      if (it != index.end())
        g[o][it->second] = SimulatedAt(simulation, mv.simulation_line, dataset.outputs[o]);
    }
  // An empty cell of this table (the run gave no value there) stays NaN; said once per cell.
  if (notes)
    for (std::size_t o = 0; o < report.responses.size(); ++o)
      for (const auto& mv : report.responses[o].missing)
        if (mv.table != validation::MissingValue::Table::kExperiment)
          notes->push_back(fmt::format("{}:{}: no {} value; that cell is not covered by this table",
                                       simulation.source(), mv.simulation_line,
                                       dataset.outputs[o]));
  return g;
}

bool UncertaintyOptions::IsValid(std::string* error) const {
  if (!(preparation_cv < 0.0 || (preparation_cv >= 0.0 && preparation_cv < 1.0))) {
    if (error) *error = "the preparation CV must be in [0, 1) (or negative: estimate it)";
    return false;
  }
  return true;
}

Result<std::vector<OutputUncertainty>> ComputeUncertainty(const Dataset& d,
                                                          const UncertaintyOptions& options) {
  SOILBIN_RETURN_IF_ERROR(d.Validate());
  std::vector<OutputUncertainty> out(d.outputs.size());
  const int nc = d.num_conditions();
  for (int o = 0; o < d.num_outputs(); ++o) {
    OutputUncertainty& u = out[o];
    // Replicate CV pooled with the degrees of freedom as weights.
    double sum = 0.0;
    for (int c = 0; c < nc; ++c) {
      const int dof = d.measured_n[o][c] - 1;
      const double sd = d.measured_sd[o][c];
      const double mean = d.measured_mean[o][c];
      if (dof < 1 || !std::isfinite(sd) || !std::isfinite(mean)) continue;
      if (mean == 0.0)
        return DataError(fmt::format("{} at {}: the measured mean is 0, so its CV is undefined",
                                     d.outputs[o], d.conditions[c].label));
      sum += dof * (sd / mean) * (sd / mean);
      u.cv_dof += dof;
    }
    if (u.cv_dof == 0)
      return DataError(fmt::format(
          "{}: no condition has a replicate SD with n ≥ 2, so the measurement uncertainty is "
          "unknown (give {}_sd and {}_n)",
          d.outputs[o], d.outputs[o], d.outputs[o]));
    u.cv_pooled = std::sqrt(sum / u.cv_dof);
    // DEM run-to-run CV over the baseline and its seed runs (the individual runs when the
    // baseline is their mean).
    const bool averaged = !d.baseline_runs.empty();
    std::vector<const Grid*> run_grids;
    if (averaged) {
      for (const auto& g : d.baseline_runs) run_grids.push_back(&g);
    } else {
      run_grids.push_back(&d.baseline);
      for (const auto& g : d.baseline_seeds) run_grids.push_back(&g);
    }
    double dem_sum = 0.0;
    if (options.include_dem_scatter) {
      for (int c = 0; c < nc; ++c) {
        if (!std::isfinite(d.baseline[o][c])) continue;
        std::vector<double> runs;
        for (const Grid* g : run_grids)
          if (std::isfinite((*g)[o][c])) runs.push_back((*g)[o][c]);
        if (runs.size() < 2) continue;
        double mean = 0.0;
        for (double v : runs) mean += v;
        mean /= runs.size();
        double var = 0.0;
        for (double v : runs) var += (v - mean) * (v - mean);
        var /= runs.size() - 1;
        if (mean == 0.0) continue;
        dem_sum += var / (mean * mean) * (runs.size() - 1);
        u.dem_dof += static_cast<int>(runs.size()) - 1;
      }
      if (u.dem_dof > 0) u.dem_cv = std::sqrt(dem_sum / u.dem_dof);
    }
    // The shared offset of the bed, and of the lab's preparation.
    double s_cv = u.dem_cv;  // The CV of a cell's independent DEM scatter.
    if (options.shared_offset) {
      if (options.include_dem_scatter && run_grids.size() >= 2) {
        std::vector<std::vector<double>> runs;
        for (const Grid* g : run_grids) runs.push_back((*g)[o]);
        const SharedOffsetEstimate est = EstimateSharedOffset(runs);
        if (est.runs >= 2) {
          u.bed_cv = est.tau;
          u.bed_dof = est.runs - 1;
          u.within_dem_cv = est.within;
          s_cv = est.within;
        }
      }
      if (options.preparation_cv >= 0.0) {
        u.preparation_cv = options.preparation_cv;
        u.preparation_source = "given";
      } else if (!d.lab_preparations.empty()) {
        std::vector<std::vector<double>> runs{d.measured_mean[o]};
        for (const auto& g : d.lab_preparations) runs.push_back(g[o]);
        const SharedOffsetEstimate est = EstimateSharedOffset(runs);
        u.preparation_cv = est.tau;
        u.preparation_source = fmt::format("{} lab preparations", est.runs);
      } else if (options.reference_is_dem) {
        u.preparation_cv = u.bed_cv;
        u.preparation_source = "reference is DEM";
      } else {
        u.preparation_source = "unknown";
      }
    }
    for (int c = 0; c < nc; ++c) {
      if (!d.HasCell(o, c)) {  // A missing cell: no residual, no standard error.
        u.se_measured.push_back(kNaN);
        u.s_dem.push_back(kNaN);
        u.s_reference.push_back(kNaN);
        u.se.push_back(kNaN);
        u.shared_sd.push_back(kNaN);
        u.runs_averaged.push_back(0);
        continue;
      }
      // The baseline is the mean of m runs: its independent scatter and its bed's offset are
      // one run's over √m (the lab's parts are not).
      int m = 1;
      if (averaged) {
        m = 0;
        for (const Grid* g : run_grids) m += std::isfinite((*g)[o][c]) ? 1 : 0;
        m = std::max(m, 1);
      }
      u.runs_averaged.push_back(m);
      const double root_m = std::sqrt(static_cast<double>(m));
      const int n = d.measured_n[o][c];
      double se_m;
      if (options.pool_cv || !std::isfinite(d.measured_sd[o][c]) || n < 2) {
        se_m = u.cv_pooled * std::abs(d.measured_mean[o][c]) / std::sqrt(static_cast<double>(n));
      } else {
        se_m = d.measured_sd[o][c] / std::sqrt(static_cast<double>(n));
      }
      const double s_dem = s_cv * std::abs(d.baseline[o][c]) / root_m;
      u.se_measured.push_back(se_m);
      u.s_dem.push_back(s_dem);
      const double s_ref = options.reference_is_dem ? s_cv * std::abs(d.measured_mean[o][c]) : 0.0;
      u.s_reference.push_back(s_ref);
      const double se = std::sqrt(se_m * se_m + s_dem * s_dem + s_ref * s_ref);
      if (!(se > 0.0))
        return DataError(
            fmt::format("{} at {}: the standard error is 0", d.outputs[o], d.conditions[c].label));
      u.se.push_back(se);
      const double yb = u.bed_cv * d.baseline[o][c] / root_m,
                   ym = u.preparation_cv * d.measured_mean[o][c];
      u.shared_sd.push_back(std::sqrt(yb * yb + ym * ym));
    }
  }
  return out;
}

Dataset AverageBaselineSeeds(const Dataset& d) {
  if (d.baseline_seeds.empty() || !d.baseline_runs.empty()) return d;
  Dataset a = d;
  a.baseline_runs.push_back(d.baseline);
  for (const auto& g : d.baseline_seeds) a.baseline_runs.push_back(g);
  for (int o = 0; o < d.num_outputs(); ++o)
    for (int c = 0; c < d.num_conditions(); ++c) {
      // A missing baseline cell stays missing (the seeds do not fill it: Dataset::HasCell).
      if (!std::isfinite(d.baseline[o][c])) continue;
      double sum = 0.0;
      int m = 0;
      for (const auto& g : a.baseline_runs)
        if (std::isfinite(g[o][c])) {
          sum += g[o][c];
          ++m;
        }
      a.baseline[o][c] = sum / m;
    }
  // Each fingerprint keeps its paired difference to the runs on its own beds.
  for (auto& cand : a.candidates)
    for (int o = 0; o < d.num_outputs(); ++o)
      for (int c = 0; c < d.num_conditions(); ++c)
        cand.simulated[o][c] = a.baseline[o][c] + (cand.simulated[o][c] - d.baseline[o][c]);
  // The confirmation rerun runs on seed 1's bed too.
  if (a.confirmation)
    for (int o = 0; o < d.num_outputs(); ++o)
      for (int c = 0; c < d.num_conditions(); ++c)
        a.confirmation->simulated[o][c] =
            a.baseline[o][c] + (a.confirmation->simulated[o][c] - d.baseline[o][c]);
  return a;
}

}  // namespace soilbin::diagnose
