#include "soilbin/validation/validation_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "soilbin/core/strings.h"

namespace soilbin::validation {

const char* ToString(UnmatchedCondition::Side side) {
  return side == UnmatchedCondition::Side::kExperimentOnly ? "experiment only" : "simulation only";
}

const char* ToString(MissingValue::Table table) {
  switch (table) {
    case MissingValue::Table::kExperiment:
      return "experiment";
    case MissingValue::Table::kSimulation:
      return "simulation";
    case MissingValue::Table::kBoth:
      return "both";
  }
  return "?";
}

bool ValidationSpec::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (factors.empty()) return fail("no factor columns declared (e.g. speed_mm_s,depth_mm)");
  if (responses.empty()) return fail("no response columns declared (e.g. draft_N)");
  for (std::size_t i = 0; i < factors.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (factors[i] == factors[j]) return fail("factor '" + factors[i] + "' is declared twice");
  for (std::size_t i = 0; i < responses.size(); ++i) {
    if (std::find(factors.begin(), factors.end(), responses[i]) != factors.end())
      return fail("'" + responses[i] + "' is declared both as a factor and as a response");
    for (std::size_t j = 0; j < i; ++j)
      if (responses[i] == responses[j])
        return fail("response '" + responses[i] + "' is declared twice");
  }
  if (!(factor_tolerance >= 0.0) || !std::isfinite(factor_tolerance))
    return fail("factor tolerance must be a finite number >= 0");
  return true;
}

namespace {

// A condition key: per factor, the number if the text parses as one, else the trimmed text.
struct Key {
  std::vector<std::optional<double>> numbers;
  std::vector<std::string> texts;
};

Key MakeKey(const io::CsvTable& table, std::size_t row, const std::vector<std::size_t>& columns) {
  Key k;
  for (std::size_t c : columns) {
    const std::string_view cell = Trim(table.cell(row, c));
    k.numbers.push_back(ParseDouble(cell));
    k.texts.emplace_back(cell);
  }
  return k;
}

bool SameKey(const Key& a, const Key& b, double tolerance) {
  for (std::size_t i = 0; i < a.texts.size(); ++i) {
    if (a.numbers[i] && b.numbers[i]) {
      const double x = *a.numbers[i];
      const double y = *b.numbers[i];
      const double scale = std::max(std::abs(x), std::abs(y));
      if (std::abs(x - y) > tolerance * scale) return false;
    } else if (a.texts[i] != b.texts[i]) {
      return false;
    }
  }
  return true;
}

std::string DescribeKey(const std::vector<std::string>& factors, const Key& k) {
  std::string out;
  for (std::size_t i = 0; i < factors.size(); ++i)
    out += (i ? " " : "") + factors[i] + "=" + k.texts[i];
  return out;
}

Result<std::vector<std::size_t>> FactorColumns(const io::CsvTable& t,
                                               const std::vector<std::string>& factors) {
  std::vector<std::size_t> cols;
  for (const auto& f : factors) {
    SOILBIN_ASSIGN_OR_RETURN(std::size_t c, t.ColumnIndex(f));
    cols.push_back(c);
  }
  return cols;
}

// Keys of every row, refusing a condition that appears twice.
Result<std::vector<Key>> RowKeys(const io::CsvTable& t, const std::vector<std::size_t>& cols,
                                 const ValidationSpec& spec) {
  std::vector<Key> keys;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    Key k = MakeKey(t, r, cols);
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (k.texts[i].empty())
        return DataError(fmt::format("{}:{}:{} '{}': empty factor value, expected a level",
                                     t.source(), t.line_of_row(r), cols[i] + 1, spec.factors[i]));
    for (std::size_t q = 0; q < keys.size(); ++q)
      if (SameKey(keys[q], k, spec.factor_tolerance))
        return DataError(fmt::format("{}:{}: condition {} appears again (first at line {})",
                                     t.source(), t.line_of_row(r), DescribeKey(spec.factors, k),
                                     t.line_of_row(q)));
    keys.push_back(std::move(k));
  }
  return keys;
}

Result<std::optional<std::size_t>> OptionalColumn(const io::CsvTable& t, const std::string& name) {
  if (!t.HasColumn(name)) return std::optional<std::size_t>();
  SOILBIN_ASSIGN_OR_RETURN(std::size_t c, t.ColumnIndex(name));
  return std::optional<std::size_t>(c);
}

Result<std::optional<double>> OptionalNumber(const io::CsvTable& t, std::size_t row,
                                             const std::optional<std::size_t>& col) {
  if (!col || Trim(t.cell(row, *col)).empty()) return std::optional<double>();
  SOILBIN_ASSIGN_OR_RETURN(double v, t.Number(row, *col));
  return std::optional<double>(v);
}

Result<std::optional<int>> OptionalCount(const io::CsvTable& t, std::size_t row,
                                         const std::optional<std::size_t>& col) {
  SOILBIN_ASSIGN_OR_RETURN(std::optional<double> v, OptionalNumber(t, row, col));
  if (!v) return std::optional<int>();
  if (*v < 1 || std::floor(*v) != *v)
    return DataError(fmt::format("{}:{}:{} '{}': found {}, expected a whole replicate count >= 1",
                                 t.source(), t.line_of_row(row), *col + 1, t.header()[*col], *v));
  return std::optional<int>(static_cast<int>(*v));
}

// The unit implied by a base name's last underscore-separated part: "draft_N" -> "N".
std::string UnitFromName(const std::string& name) {
  const auto pos = name.rfind('_');
  return pos == std::string::npos ? "" : name.substr(pos + 1);
}

}  // namespace

Result<ValidationReport> BuildValidationReport(const io::CsvTable& experiment,
                                               const io::CsvTable& simulation,
                                               const ValidationSpec& spec,
                                               const io::TableSchema* experiment_schema) {
  std::string error;
  if (!spec.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(auto exp_cols, FactorColumns(experiment, spec.factors));
  SOILBIN_ASSIGN_OR_RETURN(auto sim_cols, FactorColumns(simulation, spec.factors));
  SOILBIN_ASSIGN_OR_RETURN(auto exp_keys, RowKeys(experiment, exp_cols, spec));
  SOILBIN_ASSIGN_OR_RETURN(auto sim_keys, RowKeys(simulation, sim_cols, spec));

  ValidationReport report;
  report.spec = spec;
  report.experiment_source = experiment.source();
  report.simulation_source = simulation.source();
  for (const auto& f : spec.factors) {
    const io::FieldSchema* field = experiment_schema ? experiment_schema->Find(f) : nullptr;
    std::string title = field && !field->title.empty() ? field->title : f;
    if (field && !field->title.empty() && !field->unit.empty()) title += " (" + field->unit + ")";
    report.factor_titles.push_back(std::move(title));
  }

  // Pair the rows: experiment order, or sorted by the factors (numbers numerically).
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (experiment row, simulation row)
  std::vector<bool> sim_used(simulation.num_rows(), false);
  for (std::size_t e = 0; e < experiment.num_rows(); ++e) {
    std::optional<std::size_t> match;
    for (std::size_t s = 0; s < simulation.num_rows() && !match; ++s)
      if (SameKey(exp_keys[e], sim_keys[s], spec.factor_tolerance)) match = s;
    if (match) {
      pairs.emplace_back(e, *match);
      sim_used[*match] = true;
    } else {
      report.unmatched.push_back({UnmatchedCondition::Side::kExperimentOnly, experiment.source(),
                                  experiment.line_of_row(e), exp_keys[e].texts});
    }
  }
  for (std::size_t s = 0; s < simulation.num_rows(); ++s)
    if (!sim_used[s])
      report.unmatched.push_back({UnmatchedCondition::Side::kSimulationOnly, simulation.source(),
                                  simulation.line_of_row(s), sim_keys[s].texts});
  if (pairs.empty())
    return FailedPreconditionError(
        fmt::format("no condition of {} ({} rows) matches one of {} ({} rows) on the factors {}",
                    experiment.source(), experiment.num_rows(), simulation.source(),
                    simulation.num_rows(), fmt::join(spec.factors, ", ")));
  if (!spec.keep_order) {
    auto less = [&](const std::pair<std::size_t, std::size_t>& a,
                    const std::pair<std::size_t, std::size_t>& b) {
      const Key& ka = exp_keys[a.first];
      const Key& kb = exp_keys[b.first];
      for (std::size_t i = 0; i < ka.texts.size(); ++i) {
        if (ka.numbers[i] && kb.numbers[i]) {
          if (*ka.numbers[i] != *kb.numbers[i]) return *ka.numbers[i] < *kb.numbers[i];
        } else if (ka.texts[i] != kb.texts[i]) {
          return ka.texts[i] < kb.texts[i];
        }
      }
      return a.first < b.first;
    };
    std::stable_sort(pairs.begin(), pairs.end(), less);
  }

  for (const std::string& response : spec.responses) {
    ResponseValidation rv;
    rv.response = response;
    const std::string mean_name = response + "_mean";
    const io::FieldSchema* field = experiment_schema ? experiment_schema->Find(mean_name) : nullptr;
    rv.title = field && !field->title.empty() ? field->title : response;
    rv.unit = field && !field->unit.empty() ? field->unit : UnitFromName(response);

    SOILBIN_ASSIGN_OR_RETURN(std::size_t exp_mean, experiment.ColumnIndex(mean_name));
    SOILBIN_ASSIGN_OR_RETURN(auto exp_sd, OptionalColumn(experiment, response + "_sd"));
    SOILBIN_ASSIGN_OR_RETURN(auto exp_n, OptionalColumn(experiment, response + "_n"));
    std::size_t sim_value = 0;
    if (simulation.HasColumn(response)) {
      sim_value = *simulation.ColumnIndex(response);
    } else if (simulation.HasColumn(mean_name)) {
      sim_value = *simulation.ColumnIndex(mean_name);
    } else {
      return NotFoundError(
          fmt::format("{}:1: no column '{}' or '{}' for response '{}' (the header has: {})",
                      simulation.source(), response, mean_name, response,
                      fmt::join(simulation.header(), ", ")));
    }
    SOILBIN_ASSIGN_OR_RETURN(auto sim_sd, OptionalColumn(simulation, response + "_sd"));
    SOILBIN_ASSIGN_OR_RETURN(auto sim_n, OptionalColumn(simulation, response + "_n"));

    std::vector<stats::PairedValue> values;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto [e, s] = pairs[k];
      const bool no_measured = Trim(experiment.cell(e, exp_mean)).empty();
      const bool no_simulated = Trim(simulation.cell(s, sim_value)).empty();
      if (no_measured || no_simulated) {
        MissingValue mv;
        mv.table = no_measured && no_simulated ? MissingValue::Table::kBoth
                   : no_measured               ? MissingValue::Table::kExperiment
                                               : MissingValue::Table::kSimulation;
        mv.factor_values = exp_keys[e].texts;
        mv.experiment_line = experiment.line_of_row(e);
        mv.simulation_line = simulation.line_of_row(s);
        mv.order = static_cast<int>(k);
        rv.missing.push_back(std::move(mv));
        continue;
      }
      MatchedCondition mc;
      mc.factor_values = exp_keys[e].texts;
      mc.experiment_line = experiment.line_of_row(e);
      mc.simulation_line = simulation.line_of_row(s);
      mc.order = static_cast<int>(k);
      stats::PairedValue& p = mc.pair;
      p.label = DescribeKey(spec.factors, exp_keys[e]);
      SOILBIN_ASSIGN_OR_RETURN(p.measured, experiment.Number(e, exp_mean));
      SOILBIN_ASSIGN_OR_RETURN(p.measured_sd, OptionalNumber(experiment, e, exp_sd));
      SOILBIN_ASSIGN_OR_RETURN(p.measured_n, OptionalCount(experiment, e, exp_n));
      SOILBIN_ASSIGN_OR_RETURN(p.simulated, simulation.Number(s, sim_value));
      SOILBIN_ASSIGN_OR_RETURN(p.simulated_sd, OptionalNumber(simulation, s, sim_sd));
      SOILBIN_ASSIGN_OR_RETURN(p.simulated_n, OptionalCount(simulation, s, sim_n));
      values.push_back(p);
      rv.conditions.push_back(std::move(mc));
    }
    if (values.empty() && spec.allow_unscored_response) {
      rv.scored = false;
      report.responses.push_back(std::move(rv));
      continue;
    }
    if (values.empty())
      return FailedPreconditionError(fmt::format(
          "response '{}': none of the {} shared conditions has both a measured value ({}, column "
          "{}) and a simulated one ({}): every cell is empty on one side",
          response, pairs.size(), experiment.source(), mean_name, simulation.source()));
    auto metrics = stats::ComputeMetrics(values, {spec.denominator});
    if (!metrics.ok())
      return metrics.status().WithContext(fmt::format("response '{}' ({} vs {})", response,
                                                      experiment.source(), simulation.source()));
    rv.metrics = std::move(metrics).value();
    report.responses.push_back(std::move(rv));
  }
  return report;
}

}  // namespace soilbin::validation
