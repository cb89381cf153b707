#include "soilbin/optimize/doe_commands.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/stats/report.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json FactorsJson(const std::vector<stats::Factor>& factors) {
  json a = json::array();
  for (std::size_t j = 0; j < factors.size(); ++j)
    a.push_back({{"letter", stats::FactorLetter(static_cast<int>(j))},
                 {"name", factors[j].name},
                 {"unit", factors[j].unit},
                 {"low", factors[j].low},
                 {"high", factors[j].high}});
  return a;
}

json OptionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json AnovaJson(const std::vector<stats::AnovaRow>& rows) {
  json a = json::array();
  for (const auto& r : rows)
    a.push_back({{"source", r.source},
                 {"df", r.df},
                 {"sum_sq", r.sum_sq},
                 {"mean_sq", r.mean_sq},
                 {"f_value", OptionalJson(r.f_value)},
                 {"p_value", OptionalJson(r.p_value)}});
  return a;
}

json FitJson(const stats::ResponseSurface& fit) {
  json coef = json::array();
  for (const auto& c : fit.coefficient_table)
    coef.push_back({{"term", c.term},
                    {"estimate", c.estimate},
                    {"std_error", c.std_error},
                    {"t_value", c.t_value},
                    {"p_value", c.p_value}});
  json j = {{"response", fit.response},
            {"factors", FactorsJson(fit.factors)},
            {"num_runs", fit.num_runs},
            {"num_terms", fit.num_terms},
            {"num_distinct_points", fit.num_distinct_points},
            {"coefficients", coef},
            {"anova_partial", AnovaJson(fit.anova_partial)},
            {"anova_sequential", AnovaJson(fit.anova_sequential)},
            {"mean", fit.mean},
            {"sigma", fit.sigma},
            {"cv_pct", fit.cv_pct},
            {"r_squared", fit.r_squared},
            {"adj_r_squared", fit.adj_r_squared},
            {"pred_r_squared", OptionalJson(fit.pred_r_squared)},
            {"press", OptionalJson(fit.press)},
            {"adequate_precision", fit.adequate_precision},
            {"removed_terms", fit.removed_terms},
            {"equation_coded", fit.EquationCoded(17)},
            {"generator", VersionString()}};
  if (fit.stationary) {
    const auto& sp = *fit.stationary;
    j["stationary_point"] = {
        {"nature", stats::ToString(sp.nature)},
        {"coded", sp.coded},
        {"natural", sp.natural},
        {"predicted", sp.coded.empty() ? json(nullptr) : json(sp.predicted)},
        {"inside_region", sp.inside_region},
        {"eigenvalues", std::vector<double>(sp.eigenvalues.data(),
                                            sp.eigenvalues.data() + sp.eigenvalues.size())}};
  }
  return j;
}

}  // namespace

// A factors table: name (or parameter), unit (optional), low (or minimum), high (or maximum).
Result<std::vector<stats::Factor>> ReadFactorTable(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(path));
  auto column = [&](std::initializer_list<const char*> names) -> Result<std::size_t> {
    for (const char* n : names)
      if (t.HasColumn(n)) return t.ColumnIndex(n);
    return t.ColumnIndex(*names.begin());  // The error lists the columns present.
  };
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t name_col, column({"name", "parameter", "factor"}));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t low_col, column({"low", "minimum", "min"}));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t high_col, column({"high", "maximum", "max"}));
  const bool has_unit = t.HasColumn("unit");
  std::vector<stats::Factor> factors;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    stats::Factor f;
    f.name = std::string(Trim(t.cell(r, name_col)));
    if (has_unit) f.unit = std::string(Trim(t.cell(r, t.ColumnIndex("unit").value())));
    SOILBIN_ASSIGN_OR_RETURN(f.low, t.Number(r, low_col));
    SOILBIN_ASSIGN_OR_RETURN(f.high, t.Number(r, high_col));
    factors.push_back(f);
  }
  const Status s = stats::ValidateFactors(factors);
  if (!s.ok()) return DataError(fmt::format("{}: {}", path.string(), s.message()));
  return factors;
}

// NAME:UNIT:LOW:HIGH
Result<stats::Factor> ParseFactorFlag(const std::string& text) {
  const auto parts = Split(text, ':');
  if (parts.size() != 4)
    return InvalidArgumentError(fmt::format(
        "--factor '{}': expected NAME:UNIT:LOW:HIGH, e.g. speed_mm_s:mm/s:350:450", text));
  const auto low = ParseDouble(parts[2]);
  const auto high = ParseDouble(parts[3]);
  if (!low || !high)
    return InvalidArgumentError(fmt::format("--factor '{}': LOW and HIGH must be numbers", text));
  return stats::Factor{std::string(Trim(parts[0])), std::string(Trim(parts[1])), *low, *high};
}

Result<std::vector<stats::Factor>> GatherFactors(const std::string& file,
                                                 const std::vector<std::string>& flags) {
  std::vector<stats::Factor> factors;
  if (!file.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(factors, ReadFactorTable(file));
  }
  for (const auto& f : flags) {
    SOILBIN_ASSIGN_OR_RETURN(auto factor, ParseFactorFlag(f));
    factors.push_back(factor);
  }
  return factors;
}

// ---------------------------------------------------------------------------------- design

Result<AxialSetting> AxialSettingFromString(std::string_view text) {
  AxialSetting a;
  if (const auto value = ParseDouble(std::string(text))) {
    if (!(*value > 0.0))
      return InvalidArgumentError(fmt::format("--alpha {}: expected a positive number", text));
    a.rule = stats::AxialDistance::kCustom;
    a.alpha = *value;
    return a;
  }
  const auto rule = stats::AxialDistanceFromString(text);
  if (!rule.ok())
    return InvalidArgumentError(fmt::format(
        "--alpha '{}': expected face, rotatable, orthogonal or a positive number", text));
  if (*rule == stats::AxialDistance::kCustom)
    return InvalidArgumentError("--alpha custom: give the number itself, e.g. --alpha 1.5");
  a.rule = *rule;
  return a;
}

Status RunDesign(const DesignFlags& flags) {
  stats::DesignOptions o;
  o.kind = flags.type;
  SOILBIN_ASSIGN_OR_RETURN(o.factors, GatherFactors(flags.factors_file, flags.factor));
  if (o.factors.empty())
    return InvalidArgumentError("no factors: give --factors FILE or --factor NAME:UNIT:LOW:HIGH");
  for (const auto& g : flags.generator) {
    SOILBIN_ASSIGN_OR_RETURN(auto gen,
                             stats::ParseGenerator(g, static_cast<int>(o.factors.size())));
    o.generators.push_back(gen);
  }
  o.axial = flags.alpha.rule;
  o.alpha = flags.alpha.alpha;
  o.inscribed = flags.inscribed;
  o.centre_points = flags.centre;
  o.levels = flags.levels;
  o.runs = flags.runs;
  o.replicates = flags.replicates;
  o.lhs_candidates = flags.lhs_candidates;
  o.randomise = flags.randomise;
  o.seed = flags.seed;
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const stats::Design d, stats::GenerateDesign(o));
  for (const auto& note : d.notes) LogWarning("{}", note);

  if (flags.check_model) {
    stats::FitOptions fo;
    fo.order = *flags.check_model;
    SOILBIN_RETURN_IF_ERROR(stats::CheckModelSupported(d.factors, d.NaturalMatrix(), fo));
    LogInfo("the design supports the {} model ({} terms, {} runs)", stats::ToString(fo.order),
            stats::ModelTerms(static_cast<int>(d.factors.size()), fo.order).size(), d.num_runs());
  }

  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(flags.out, stats::FormatDesignCsv(d)));
  LogInfo("wrote {} runs ({} design, {} factors{}) to {}", d.num_runs(), stats::ToString(d.kind),
          d.factors.size(),
          d.resolution ? fmt::format(", resolution {}", d.resolution) : std::string(), flags.out);

  std::optional<stats::RunSetComparison> comparison;
  if (!flags.compare.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(flags.compare));
    const int k = static_cast<int>(d.factors.size());
    std::vector<std::size_t> cols;
    bool by_name = true;
    for (const auto& f : d.factors) by_name = by_name && t.HasColumn(f.name);
    if (by_name) {
      for (const auto& f : d.factors) cols.push_back(t.ColumnIndex(f.name).value());
    } else {
      if (static_cast<int>(t.num_columns()) < k)
        return DataError(fmt::format("{}: {} columns, fewer than the {} factors", flags.compare,
                                     t.num_columns(), k));
      for (int j = 0; j < k; ++j) cols.push_back(t.num_columns() - k + j);
      LogInfo("{}: factor names not all found; comparing its last {} columns in factor order",
              flags.compare, k);
    }
    Eigen::MatrixXd other(t.num_rows(), k);
    for (std::size_t r = 0; r < t.num_rows(); ++r)
      for (int j = 0; j < k; ++j) {
        SOILBIN_ASSIGN_OR_RETURN(other(r, j), t.Number(r, cols[j]));
      }
    comparison = stats::CompareRunSets(d.NaturalMatrix(), other);
    if (comparison->equal) {
      LogInfo("{}: the same {} runs as a set", flags.compare, d.num_runs());
    } else {
      for (int i : comparison->unmatched_a)
        LogWarning("generated run {} ({}) is not in {}", d.runs[i].run_order,
                   fmt::join(d.runs[i].natural, ", "), flags.compare);
      for (int i : comparison->unmatched_b) LogWarning("{} has no partner", t.Where(i));
    }
  }

  if (!flags.summary.empty()) {
    std::vector<std::string> gens;
    for (const auto& g : d.generators) gens.push_back(stats::ToString(g));
    json j = {
        {"design", stats::ToString(d.kind)},
        {"factors", FactorsJson(d.factors)},
        {"num_runs", d.num_runs()},
        {"generators", gens},
        {"defining_relation", d.defining_relation},
        {"resolution", d.resolution},
        {"alpha", d.kind == stats::DesignKind::kCentralComposite ? json(d.alpha) : json(nullptr)},
        {"axial", stats::ToString(o.axial)},
        {"inscribed", o.inscribed},
        {"centre_points", o.centre_points},
        {"replicates", o.replicates},
        {"randomised", o.randomise},
        {"seed", o.seed},
        {"notes", d.notes},
        {"generator", VersionString()}};
    if (comparison)
      j["comparison"] = {{"file", flags.compare},
                         {"equal_as_set", comparison->equal},
                         {"unmatched_generated", comparison->unmatched_a.size()},
                         {"unmatched_reference", comparison->unmatched_b.size()}};
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(flags.summary, j.dump(2) + "\n"));
  }
  if (comparison && !comparison->equal)
    return DataError(
        fmt::format("the design differs from {}: {} generated and {} listed runs "
                    "have no partner",
                    flags.compare, comparison->unmatched_a.size(), comparison->unmatched_b.size()));
  return Status::Ok();
}

// ---------------------------------------------------------------------------------- fit

Status RunFit(const FitFlags& flags, std::ostream* print) {
  if (flags.grid == 1 || flags.grid < 0) return InvalidArgumentError("--grid must be 0 or ≥ 2");
  stats::FitOptions fo;
  fo.order = flags.model;
  fo.backward_elimination = flags.backward;
  fo.alpha_to_remove = flags.alpha_out;
  fo.hierarchical = !flags.no_hierarchy;
  std::string error;
  if (!fo.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(flags.data));
  SOILBIN_ASSIGN_OR_RETURN(std::vector<stats::Factor> factors,
                           GatherFactors(flags.factors_file, flags.factor));
  std::vector<std::string> columns = SplitList(flags.factor_columns);
  if (factors.empty() && columns.empty())
    return InvalidArgumentError(
        "give the factors: --factors FILE, --factor NAME:UNIT:LOW:HIGH, or --factor-columns "
        "(ranges then default to the observed ones)");
  const bool observed_ranges = factors.empty();
  if (observed_ranges)
    for (const auto& c : columns) factors.push_back({c, "", 0, 0});
  const std::size_t n = t.num_rows();
  const int k = static_cast<int>(factors.size());
  Eigen::MatrixXd x(n, k);
  for (int j = 0; j < k; ++j) {
    SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(factors[j].name));
    for (std::size_t r = 0; r < n; ++r) {
      SOILBIN_ASSIGN_OR_RETURN(x(r, j), t.Number(r, c));
    }
    if (observed_ranges) {
      factors[j].low = x.col(j).minCoeff();
      factors[j].high = x.col(j).maxCoeff();
      LogInfo("factor {}: observed range [{}, {}] is coded −1..+1", factors[j].name, factors[j].low,
              factors[j].high);
    }
  }
  const auto responses = SplitList(flags.responses);
  if (responses.empty()) return InvalidArgumentError("--response names no column");
  const fs::path dir(flags.out_dir.empty() ? "." : flags.out_dir);
  for (const auto& response : responses) {
    SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(response));
    Eigen::VectorXd y(n);
    for (std::size_t r = 0; r < n; ++r) {
      SOILBIN_ASSIGN_OR_RETURN(y(r), t.Number(r, c));
    }
    auto fit_or = stats::FitResponseSurface(factors, x, y, fo, response);
    if (!fit_or.ok())
      return fit_or.status().WithContext(fmt::format("{}: {}", flags.data, response));
    const stats::ResponseSurface& fit = *fit_or;
    const std::string stem = (flags.prefix.empty() ? "" : flags.prefix + "_") + response;
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (stem + "_coefficients.csv"), stats::FormatCoefficientsCsv(fit)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (stem + "_anova.csv"), stats::FormatAnovaCsv(fit, false)));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / (stem + "_anova_sequential.csv"),
                                                stats::FormatAnovaCsv(fit, true)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (stem + "_fitted.csv"), stats::FormatFittedCsv(fit, x)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (stem + "_fit.json"), FitJson(fit).dump(2) + "\n"));
    if (flags.grid > 0 && k >= 2) {
      std::vector<double> centre;
      for (const auto& f : factors) centre.push_back(f.centre());
      SOILBIN_ASSIGN_OR_RETURN(
          const stats::SurfaceGrid g,
          stats::EvaluateSurfaceGrid(fit, 0, 1, flags.grid, flags.grid, centre));
      SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / (stem + "_surface_grid.csv"),
                                                  stats::FormatSurfaceGridCsv(fit, g)));
    }
    const std::string report = stats::FormatFitReport(fit);
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / (stem + "_report.txt"), report));
    if (print != nullptr) *print << report << "\n";
    LogInfo("{}: R² = {:.4f}, adj. R² = {:.4f}, pred. R² = {}; wrote {}/{}_*.csv", response,
            fit.r_squared, fit.adj_r_squared,
            fit.pred_r_squared ? fmt::format("{:.4f}", *fit.pred_r_squared) : "n/a", dir.string(),
            stem);
  }
  return Status::Ok();
}

}  // namespace soilbin::optimize
