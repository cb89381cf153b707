#include "soilbin/calib/calibrate_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/calib/calibration_file.h"
#include "soilbin/calib/dem_model.h"
#include "soilbin/calib/design_calibration.h"
#include "soilbin/calib/identifiability.h"
#include "soilbin/calib/sequential.h"
#include "soilbin/calib/surrogate.h"
#include "soilbin/calib/synthetic_model.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/figure/figure.h"

namespace soilbin::calib {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kTool[] = "soilbin-calibrate";

struct Context {
  CalibrationFile file;
  std::unique_ptr<ResponseModel> model;
  fs::path out;
};

Result<Context> Prepare(const CalibrateFlags& f) {
  Context c;
  SOILBIN_ASSIGN_OR_RETURN(c.file, LoadCalibrationFile(f.calibration));
  if (f.tolerance > 0) c.file.problem.tolerance = f.tolerance;
  if (f.max_runs > 0) c.file.sequential.max_runs = f.max_runs;
  for (const std::string& fx : f.fix) {
    const auto eq = fx.find('=');
    if (eq == std::string::npos)
      return InvalidArgumentError(fmt::format("--fix '{}': expected NAME=VALUE", fx));
    const std::string name = fx.substr(0, eq);
    const int i = c.file.problem.IndexOfParameter(name);
    if (i < 0) return InvalidArgumentError(fmt::format("--fix: no parameter '{}'", name));
    char* end = nullptr;
    const double v = std::strtod(fx.c_str() + eq + 1, &end);
    if (!end || *end != '\0' || !std::isfinite(v))
      return InvalidArgumentError(fmt::format("--fix '{}': the value is not a number", fx));
    c.file.problem.parameters[i].fixed = true;
    c.file.problem.parameters[i].fixed_value = v;
  }
  SOILBIN_RETURN_IF_ERROR(c.file.problem.Validate());
  // The file's design was built for its free parameters; rebuild it when --fix changed them.
  if (!f.fix.empty()) c.file.design.design.reset();
  c.out = f.out_dir;
  if (f.model == "synthetic") {
    if (f.scheduler != "local") {
      return InvalidArgumentError("--scheduler: the synthetic model runs no DEM");
    }
    const int n = static_cast<int>(c.file.problem.parameters.size());
    const int m = static_cast<int>(c.file.problem.targets.size());
    if (n != 5 || (m != 3 && m != 4))
      return InvalidArgumentError(
          "--model synthetic needs the 5 article parameters and 3 (or 4) targets");
    c.model = std::make_unique<SyntheticModel>(c.file.problem, m == 4);
  } else if (f.model == "dem") {
    DemModelOptions o;
    o.state_directory = f.state_dir.empty() ? c.out / "dem_runs" : fs::path(f.state_dir);
    o.max_parallel = f.max_parallel >= 0 ? f.max_parallel : c.file.max_parallel;
    o.progress = GetVerbosity() != Verbosity::kQuiet;
    if (f.scheduling) {
      SOILBIN_ASSIGN_OR_RETURN(o.scheduling, f.scheduling());
    }
    SOILBIN_ASSIGN_OR_RETURN(c.model, MakeDemModel(c.file, o));
  } else {
    return InvalidArgumentError(fmt::format("--model '{}': expected dem or synthetic", f.model));
  }
  std::error_code ec;
  fs::create_directories(c.out, ec);
  if (ec) return IoError(fmt::format("{}: cannot create: {}", c.out.string(), ec.message()));
  return c;
}

std::string Csv(double v) { return fmt::format("{:.10g}", v); }

// Table 5: measurement, unit, experiment, model, RE (Eq. 2).
Status WriteVerification(const fs::path& path, const CalibrationProblem& p,
                         const std::vector<double>& y, const std::string& column) {
  std::string t = fmt::format("measurement,unit,experiment,{},re_pct\n", column);
  const auto re = p.RelativeErrorsPct(y);
  for (std::size_t i = 0; i < y.size(); ++i)
    t += fmt::format("{},{},{},{},{:.3f}\n", p.targets[i].name, p.targets[i].unit,
                     Csv(p.targets[i].measured), Csv(y[i]), re[i]);
  return WriteFileAtomically(path, t);
}

Status WriteRuns(const fs::path& path, const CalibrationProblem& p,
                 const std::vector<std::vector<double>>& points, const Eigen::MatrixXd& y) {
  std::string t = "run";
  for (const auto& q : p.parameters) t += "," + q.name;
  for (const auto& q : p.targets) t += "," + q.name;
  t += ",max_abs_re_pct\n";
  for (std::size_t r = 0; r < points.size(); ++r) {
    t += std::to_string(r + 1);
    for (double v : points[r]) t += "," + Csv(v);
    std::vector<double> row;
    for (int i = 0; i < y.cols(); ++i) {
      t += "," + Csv(y(static_cast<Eigen::Index>(r), i));
      row.push_back(y(static_cast<Eigen::Index>(r), i));
    }
    t += fmt::format(",{:.4f}\n", p.MaxAbsRelativeErrorPct(row));
  }
  return WriteFileAtomically(path, t);
}

Status WriteParameterFile(const Context& c, const std::vector<double>& values,
                          const std::string& method) {
  json j;
  for (std::size_t i = 0; i < values.size(); ++i)
    j["parameters"][c.file.problem.parameters[i].name] = values[i];
  j["method"] = method;
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / (method + "_parameters.json"), j.dump(2)));
  if (c.file.soil_model.empty()) return Status::Ok();
  std::string header =
      fmt::format("Soil model calibrated by soilbin-calibrate {} from {}\nbase: {}\n", method,
                  c.file.source.string(), c.file.soil_model.string());
  for (std::size_t i = 0; i < values.size(); ++i)
    header += fmt::format("{} = {:.6g} {}\n", c.file.problem.parameters[i].name, values[i],
                          c.file.problem.parameters[i].unit);
  SOILBIN_ASSIGN_OR_RETURN(const std::string yaml,
                           WriteParametersIntoScenarioYaml(
                               c.file.soil_model, c.file.problem.parameters, values, header));
  return WriteFileAtomically(c.out / (method + "_soil_model.yaml"), yaml);
}

// The article's Figure 5: each target over its two most influential parameters (five slices of
// the second), the other parameters at the chosen point.
Status DesignFigures(const Context& c, const DesignCalibrationSummary& s) {
  const auto factors = c.file.problem.FreeFactors();
  const std::vector<double> fixed = [&] {
    std::vector<double> v;
    for (int j : c.file.problem.FreeIndices()) v.push_back(s.chosen[j]);
    return v;
  }();
  for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
    const auto& inf = s.influence[i];
    auto grid = stats::EvaluateSurfaceGrid(s.surfaces[i], inf.first, inf.second, 41, 5, fixed);
    if (!grid.ok()) return grid.status();
    figure::Figure fig;
    fig.title = fmt::format("{}: response surface over its two most influential parameters",
                            c.file.problem.targets[i].name);
    figure::Panel panel;
    panel.x_label = fmt::format("{} ({})", factors[inf.first].name, factors[inf.first].unit);
    panel.y_label =
        fmt::format("{} ({})", c.file.problem.targets[i].name, c.file.problem.targets[i].unit);
    std::string csv = fmt::format("{},{},predicted,std_error\n", factors[inf.first].name,
                                  factors[inf.second].name);
    for (std::size_t iy = 0; iy < grid->y.size(); ++iy) {
      figure::Series ser;
      ser.label = fmt::format("{} = {:.3g}", factors[inf.second].name, grid->y[iy]);
      for (std::size_t ix = 0; ix < grid->x.size(); ++ix) {
        ser.x.push_back(grid->x[ix]);
        ser.y.push_back(grid->predicted[iy * grid->x.size() + ix]);
        csv += fmt::format("{},{},{},{}\n", Csv(grid->x[ix]), Csv(grid->y[iy]),
                           Csv(grid->predicted[iy * grid->x.size() + ix]),
                           Csv(grid->std_error[iy * grid->x.size() + ix]));
      }
      panel.series.push_back(ser);
    }
    panel.y_lines.push_back({c.file.problem.targets[i].measured, "measured", "#000000", true});
    fig.panels.push_back(panel);
    const fs::path stem = c.out / fmt::format("calib_surface_{}", c.file.problem.targets[i].name);
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(stem.string() + ".csv", csv));
    auto r = figure::Render(fig, stem);
    if (!r.ok()) LogWarning("figure {}: {}", stem.string(), r.status().message());
  }
  return Status::Ok();
}

json DesignJson(const Context& c, const DesignCalibrationSummary& s) {
  json j;
  j["method"] = "design";
  j["design_runs"] = s.design.num_runs();
  j["model_runs"] = s.model_runs;
  j["model_wall_seconds"] = s.model_wall_seconds;
  j["wall_seconds"] = s.wall_seconds;
  j["overall_desirability"] = s.optimum.best.overall;
  for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
    json t;
    const auto& f = s.surfaces[i];
    t["r_squared"] = f.r_squared;
    t["adj_r_squared"] = f.adj_r_squared;
    if (f.pred_r_squared) t["pred_r_squared"] = *f.pred_r_squared;
    t["equation_coded"] = f.EquationCoded(4);
    t["most_influential"] = {c.file.problem.FreeFactors()[s.influence[i].first].name,
                             c.file.problem.FreeFactors()[s.influence[i].second].name};
    t["desirability_limits"] = {s.desirability[i].lower, s.desirability[i].upper};
    t["predicted"] = s.predicted[i];
    if (!s.verified.empty()) t["verified"] = s.verified[i];
    t["re_pct"] = s.relative_error_pct[i];
    for (const auto& row : f.anova_partial) {
      json a = {{"source", row.source}, {"df", row.df}, {"sum_sq", row.sum_sq}};
      if (row.f_value) a["f"] = *row.f_value;
      if (row.p_value) a["p"] = *row.p_value;
      t["anova"].push_back(a);
    }
    j["targets"][c.file.problem.targets[i].name] = t;
  }
  for (std::size_t i = 0; i < s.chosen.size(); ++i)
    j["chosen"][c.file.problem.parameters[i].name] = s.chosen[i];
  return j;
}

void EstimateAndAnnounce(const Context& c, int runs, const std::string& what) {
  LogInfo("{}: {} model runs ({}); {}", kTool, runs, c.model->Describe(), what);
}

// Every model run of a design calibration: the design points and, when it was verified, the
// verification run at the chosen point.
void DesignRuns(const DesignCalibrationSummary& d, std::vector<std::vector<double>>* points,
                Eigen::MatrixXd* y) {
  *points = d.points;
  *y = d.responses;
  if (d.verified.empty()) return;
  points->push_back(d.chosen);
  y->conservativeResize(y->rows() + 1, Eigen::NoChange);
  for (std::size_t i = 0; i < d.verified.size(); ++i)
    (*y)(y->rows() - 1, static_cast<Eigen::Index>(i)) = d.verified[i];
}

Result<DesignCalibrationSummary> DoDesign(const Context& c, const CalibrateFlags& f) {
  DesignCalibrationOptions o = c.file.design;
  const auto factors = c.file.problem.FreeFactors();
  stats::DesignOptions d = o.design ? *o.design : DefaultCalibrationDesign(factors);
  d.factors = factors;
  SOILBIN_ASSIGN_OR_RETURN(const stats::Design preview, stats::GenerateDesign(d));
  EstimateAndAnnounce(c, preview.num_runs() + 1,
                      "the design, then one verification run; with the DEM about one reduced "
                      "virtual-test set per run (docs/soilbin-calibrate.md has the measured time)");
  o.design = d;
  SOILBIN_ASSIGN_OR_RETURN(auto s, RunDesignCalibration(c.file.problem, c.model.get(), o));
  SOILBIN_RETURN_IF_ERROR(
      WriteRuns(c.out / "design_runs.csv", c.file.problem, s.points, s.responses));
  if (!s.verified.empty())
    SOILBIN_RETURN_IF_ERROR(
        WriteVerification(c.out / "design_verification.csv", c.file.problem, s.verified, "model"));
  SOILBIN_RETURN_IF_ERROR(WriteParameterFile(c, s.chosen, "design"));
  SOILBIN_RETURN_IF_ERROR(
      WriteFileAtomically(c.out / "design_summary.json", DesignJson(c, s).dump(2)));
  if (f.figures) SOILBIN_RETURN_IF_ERROR(DesignFigures(c, s));
  std::cout << fmt::format(
      "design: {} model runs, {:.1f} s; D = {:.3f}; max |RE| {:.2f} %\n", s.model_runs,
      s.wall_seconds, s.optimum.best.overall,
      c.file.problem.MaxAbsRelativeErrorPct(s.verified.empty() ? s.predicted : s.verified));
  return s;
}

// `problem`: c.file.problem, or a copy with a tighter tolerance (compare).
Result<SequentialSummary> DoSequential(const Context& c, const CalibrationProblem& problem) {
  SequentialOptions o = c.file.sequential;
  o.progress = GetVerbosity() != Verbosity::kQuiet;
  EstimateAndAnnounce(
      c, o.max_runs,
      fmt::format("at most; stops when every |RE| <= {:.3g} %", 100 * problem.tolerance));
  SOILBIN_ASSIGN_OR_RETURN(auto s, RunSequentialCalibration(problem, c.model.get(), o));
  SOILBIN_RETURN_IF_ERROR(
      WriteRuns(c.out / "sequential_runs.csv", c.file.problem, s.points, s.responses));
  SOILBIN_RETURN_IF_ERROR(WriteVerification(c.out / "sequential_verification.csv", c.file.problem,
                                            s.responses_at_chosen, "model"));
  SOILBIN_RETURN_IF_ERROR(WriteParameterFile(c, s.chosen, "sequential"));
  json j;
  j["method"] = "sequential";
  j["converged"] = s.converged;
  j["termination"] = s.termination;
  j["model_runs"] = s.model_runs;
  j["best_run"] = s.best_run + 1;
  j["model_wall_seconds"] = s.model_wall_seconds;
  j["wall_seconds"] = s.wall_seconds;
  for (std::size_t i = 0; i < s.chosen.size(); ++i)
    j["chosen"][c.file.problem.parameters[i].name] = s.chosen[i];
  for (std::size_t i = 0; i < s.relative_error_pct.size(); ++i)
    j["re_pct"][c.file.problem.targets[i].name] = s.relative_error_pct[i];
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "sequential_summary.json", j.dump(2)));
  std::cout << fmt::format("sequential: {} model runs, {:.1f} s; {}; max |RE| {:.2f} %\n",
                           s.model_runs, s.wall_seconds, s.termination,
                           c.file.problem.MaxAbsRelativeErrorPct(s.responses_at_chosen));
  return s;
}

// `points`, `responses`: every model run of the calibration (all methods); `chosen`: the solution.
// `design`: the CCD with its fitted surfaces when one was run (compare, design --identify), else
// null. With quadratic sensitivities the point is the CCD's optimum, where the surfaces meet the
// targets, and the cheap model is the surfaces (fitted on the design runs).
Status DoIdentify(const Context& c, const CalibrateFlags& f,
                  const std::vector<std::vector<double>>& points, const Eigen::MatrixXd& responses,
                  std::vector<double> chosen, const DesignCalibrationSummary* design) {
  const CalibrationProblem& p = c.file.problem;
  const int k = p.num_free();
  int n = static_cast<int>(points.size());
  Eigen::MatrixXd x(n, k);
  for (int r = 0; r < n; ++r) {
    const auto cr = p.FreeCodedFromFull(points[r]);
    for (int j = 0; j < k; ++j) x(r, j) = cr[j];
  }
  SOILBIN_ASSIGN_OR_RETURN(const SensitivitySource requested,
                           SensitivitySourceFromString(f.sensitivity));
  const SensitivitySource source = ResolveSensitivitySource(
      requested, design != nullptr && !design->surfaces.empty(), f.model == "dem");
  if (source == SensitivitySource::kQuadratic && (design == nullptr || design->surfaces.empty()))
    return InvalidArgumentError(
        "--sensitivity quadratic needs the CCD's response surfaces: use compare or design "
        "--identify");
  std::string mode = ToString(source);
  if (mode == "regression" && n < k + 3) {
    LogWarning(
        "identify: {} model runs are too few for planes in {} parameters (need {}); "
        "using the surrogate's derivatives, which read DEM scatter as slope",
        n, k, k + 3);
    mode = "surrogate";
  }
  IdentifiabilityOptions o;
  o.samples = f.samples;
  CodedModel cm;
  std::optional<RunRegression> reg;
  std::optional<MultiSurrogate> sur;
  std::optional<SurfaceSensitivity> quad;
  if (mode == "quadratic") {
    SOILBIN_ASSIGN_OR_RETURN(quad, MakeSurfaceSensitivity(design->surfaces, k));
    o.model_noise.assign(quad->residual_sd.data(),
                         quad->residual_sd.data() + quad->residual_sd.size());
    cm = [&quad](const Eigen::VectorXd& xc) { return quad->Predict(xc); };
    chosen = design->chosen;
    n = design->design.num_runs();
  } else if (mode == "regression") {
    SOILBIN_ASSIGN_OR_RETURN(reg, RegressRuns(x, responses));
    o.model_noise.assign(reg->residual_sd.data(),
                         reg->residual_sd.data() + reg->residual_sd.size());
    cm = [&reg](const Eigen::VectorXd& xc) { return reg->Predict(xc); };
  } else {
    // The surrogate on every model run so far (the cheap model that the sampling needs).
    SOILBIN_ASSIGN_OR_RETURN(sur, MultiSurrogate::Fit(x, responses));
    cm = [&sur](const Eigen::VectorXd& xc) { return sur->Predict(xc); };
  }
  SOILBIN_ASSIGN_OR_RETURN(const auto id, AnalyseIdentifiability(p, cm, chosen, o));
  json j;
  j["sensitivity_source"] = mode;
  j["model_runs"] = n;
  for (std::size_t q = 0; q < chosen.size(); ++q) j["point"][p.parameters[q].name] = chosen[q];
  if (quad) {
    const auto xs = p.FreeCodedFromFull(chosen);
    const Eigen::MatrixXd g = quad->Gradient(Eigen::Map<const Eigen::VectorXd>(xs.data(), k));
    for (int i = 0; i < g.rows(); ++i) {
      std::vector<double> row;
      for (int q = 0; q < k; ++q) row.push_back(g(i, q));
      const auto& sf = quad->surfaces[i];
      json t = {{"target", p.targets[i].name},
                {"slope_per_half_range", row},
                {"residual_sd", quad->residual_sd(i)},
                {"residual_df", sf.residual.df}};
      if (sf.lack_of_fit && sf.lack_of_fit->p_value) t["lack_of_fit_p"] = *sf.lack_of_fit->p_value;
      j["quadratic"].push_back(t);
    }
  }
  j["parameters"] = id.parameters;
  j["targets"] = id.targets;
  j["target_scale"] = id.target_scale;
  if (reg) {
    j["regression"]["dof"] = reg->dof;
    for (int i = 0; i < reg->slope.rows(); ++i) {
      std::vector<double> b, se;
      for (int q = 0; q < k; ++q) {
        b.push_back(reg->slope(i, q));
        se.push_back(reg->slope_se(i, q));
      }
      j["regression"]["slope"].push_back(b);
      j["regression"]["slope_se"].push_back(se);
      j["regression"]["residual_sd"].push_back(reg->residual_sd(i));
    }
  }
  for (int i = 0; i < id.scaled_sensitivity.rows(); ++i) {
    std::vector<double> srow, nrow;
    for (int q = 0; q < k; ++q) {
      srow.push_back(id.scaled_sensitivity(i, q));
      nrow.push_back(id.normalised_sensitivity(i, q));
    }
    j["scaled_sensitivity"].push_back(srow);
    j["normalised_sensitivity"].push_back(nrow);
  }
  for (int a = 0; a < k; ++a) {
    std::vector<double> row;
    for (int b = 0; b < k; ++b) row.push_back(id.correlation(a, b));
    j["correlation"].push_back(row);
  }
  for (int q = 0; q < k; ++q) {
    j["singular_values"].push_back(id.singular_values(q));
    j["directions"].push_back(id.DirectionText(q));
  }
  j["free_directions"] = id.free_directions;
  j["samples"] = id.samples;
  j["accepted"] = id.accepted;
  std::string csv =
      "parameter,unit,value,identifiable,posterior_ratio,sd,accepted_min,accepted_q05,"
      "accepted_q95,accepted_max,fraction_of_range,locally_identifiable\n";
  const auto free = p.FreeIndices();
  for (std::size_t q = 0; q < id.verdicts.size(); ++q) {
    const auto& v = id.verdicts[q];
    csv += fmt::format("{},{},{},{},{:.3f},{},{},{},{},{},{:.3f},{}\n", v.name,
                       p.parameters[free[q]].unit, Csv(v.value), v.identifiable ? "yes" : "no",
                       v.posterior_ratio, Csv(v.sd_natural), Csv(v.accepted_min),
                       Csv(v.accepted_q05), Csv(v.accepted_q95), Csv(v.accepted_max),
                       v.accepted_fraction_of_range, v.locally_identifiable ? "yes" : "no");
    j["verdicts"].push_back({{"name", v.name},
                             {"identifiable", v.identifiable},
                             {"locally_identifiable", v.locally_identifiable},
                             {"posterior_ratio", v.posterior_ratio},
                             {"sd", v.sd_natural},
                             {"accepted_q05", v.accepted_q05},
                             {"accepted_q95", v.accepted_q95}});
  }
  std::string sens = "target";
  for (const auto& n : id.parameters) sens += "," + n;
  sens += "\n";
  for (int i = 0; i < id.normalised_sensitivity.rows(); ++i) {
    sens += id.targets[i];
    for (int q = 0; q < k; ++q) sens += fmt::format(",{:.4f}", id.normalised_sensitivity(i, q));
    sens += "\n";
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "identifiability.csv", csv));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "sensitivity.csv", sens));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "identifiability.json", j.dump(2)));
  if (reg || quad)
    for (int i = 0; i < static_cast<int>(p.targets.size()); ++i)
      std::cout << fmt::format("  {}: model scatter {:.4g}, scale with it {:.4g} {}\n",
                               p.targets[i].name, reg ? reg->residual_sd(i) : quad->residual_sd(i),
                               id.target_scale[i], p.targets[i].unit);
  std::cout << fmt::format("identifiability ({} model runs, {}): pinned: {}; free: {}\n", n, mode,
                           fmt::join(id.IdentifiableNames(), ", "),
                           fmt::join(id.FreeNames(), ", "));
  for (int q : id.free_directions)
    std::cout << fmt::format("  unseen direction (sigma {:.3g}): {}\n", id.singular_values(q),
                             id.DirectionText(q));
  return Status::Ok();
}

Status Compare(const Context& c, const DesignCalibrationSummary& d, const SequentialSummary& s,
               bool figures) {
  const auto& p = c.file.problem;
  const double ccd_err = p.MaxAbsRelativeErrorPct(d.verified.empty() ? d.predicted : d.verified);
  const int seq_to_ccd = RunsToReach(p, s.responses, ccd_err);
  std::string t = "method,model_runs,wall_seconds,max_abs_re_pct";
  for (const auto& q : p.targets) t += ",re_" + q.name;
  t += ",runs_to_reach_ccd_error\n";
  t += fmt::format("design_ccd,{},{:.2f},{:.3f}", d.model_runs, d.wall_seconds, ccd_err);
  for (double re : d.relative_error_pct) t += fmt::format(",{:.3f}", re);
  t += fmt::format(",{}\n", d.model_runs);
  t += fmt::format("sequential_ceres,{},{:.2f},{:.3f}", s.model_runs, s.wall_seconds,
                   p.MaxAbsRelativeErrorPct(s.responses_at_chosen));
  for (double re : s.relative_error_pct) t += fmt::format(",{:.3f}", re);
  t += fmt::format(",{}\n", seq_to_ccd);
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "comparison.csv", t));
  std::cout << fmt::format(
      "compare: CCD {} runs -> max |RE| {:.2f} %; sequential reached that after {} runs and "
      "{:.2f} % after {}\n",
      d.model_runs, ccd_err, seq_to_ccd, p.MaxAbsRelativeErrorPct(s.responses_at_chosen),
      s.model_runs);
  if (!figures) return Status::Ok();
  figure::Figure fig;
  fig.title = "Target error against model runs";
  figure::Panel panel;
  panel.x_label = "model (DEM) runs";
  panel.y_label = "best max |RE| so far (%)";
  figure::Series ser;
  ser.label = "sequential (Ceres on RBF surrogate)";
  ser.style = figure::SeriesStyle::kLinePoints;
  double best = INFINITY;
  for (int r = 0; r < s.responses.rows(); ++r) {
    std::vector<double> y(s.responses.cols());
    for (int i = 0; i < s.responses.cols(); ++i) y[i] = s.responses(r, i);
    best = std::min(best, p.MaxAbsRelativeErrorPct(y));
    ser.x.push_back(r + 1);
    ser.y.push_back(best);
  }
  panel.series.push_back(ser);
  figure::Series ccd;
  ccd.label = "CCD + response surface (verification run)";
  ccd.style = figure::SeriesStyle::kPoints;
  ccd.point_size = 2.0;
  ccd.x = {static_cast<double>(d.model_runs)};
  ccd.y = {ccd_err};
  panel.series.push_back(ccd);
  panel.y_lines.push_back({100 * p.tolerance, "tolerance", "#888888", true});
  fig.panels.push_back(panel);
  auto r = figure::Render(fig, c.out / "calib_convergence");
  if (!r.ok()) LogWarning("figure: {}", r.status().message());
  return Status::Ok();
}

// The model at one point: the --fix values, the file's fixed values, the others at the box
// centre. The point does not change the problem (every parameter may be given).
Status DoEvaluate(const Context& c, const std::vector<std::string>& at) {
  const CalibrationProblem& p = c.file.problem;
  std::vector<double> point;
  for (const auto& q : p.parameters)
    point.push_back(q.fixed ? q.fixed_value : q.AsFactor().centre());
  for (const std::string& fx : at) {
    const auto eq = fx.find('=');
    const int i = eq == std::string::npos ? -1 : p.IndexOfParameter(fx.substr(0, eq));
    char* end = nullptr;
    const double v = i < 0 ? 0.0 : std::strtod(fx.c_str() + eq + 1, &end);
    if (i < 0 || !end || *end != '\0' || !std::isfinite(v))
      return InvalidArgumentError(
          fmt::format("--fix '{}': expected NAME=VALUE with a parameter of the file", fx));
    point[i] = v;
  }
  EstimateAndAnnounce(c, 1, "one point");
  SOILBIN_ASSIGN_OR_RETURN(const auto y, c.model->EvaluateBatch({point}));
  if (y.size() != 1 || y[0].size() != p.targets.size())
    return InternalError("evaluate: the model returned the wrong number of responses");
  std::string t = "target,unit,value\n";
  for (std::size_t i = 0; i < p.targets.size(); ++i) {
    t += fmt::format("{},{},{}\n", p.targets[i].name, p.targets[i].unit, Csv(y[0][i]));
    std::cout << fmt::format("{} = {} {}\n", p.targets[i].name, Csv(y[0][i]), p.targets[i].unit);
  }
  std::string params = "parameter,unit,value\n";
  for (std::size_t j = 0; j < p.parameters.size(); ++j)
    params += fmt::format("{},{},{}\n", p.parameters[j].name, p.parameters[j].unit, Csv(point[j]));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(c.out / "evaluate_parameters.csv", params));
  return WriteFileAtomically(c.out / "evaluate.csv", t);
}

// --sensitivity checked before any model run (a typo should not cost a DEM calibration).
Status CheckSensitivity(const CalibrateFlags& f, bool have_ccd) {
  SOILBIN_ASSIGN_OR_RETURN(const SensitivitySource s, SensitivitySourceFromString(f.sensitivity));
  if (s == SensitivitySource::kQuadratic && !have_ccd)
    return InvalidArgumentError(
        "--sensitivity quadratic needs the CCD's response surfaces: use compare or design "
        "--identify");
  return Status::Ok();
}

}  // namespace

const char* ToString(CalibrateCommand c) {
  switch (c) {
    case CalibrateCommand::kDesign:
      return "design";
    case CalibrateCommand::kSequential:
      return "sequential";
    case CalibrateCommand::kIdentify:
      return "identify";
    case CalibrateCommand::kCompare:
      return "compare";
    case CalibrateCommand::kEvaluate:
      return "evaluate";
  }
  return "?";
}

Result<CalibrateCommand> CalibrateCommandFromString(const std::string& s) {
  for (CalibrateCommand c :
       {CalibrateCommand::kDesign, CalibrateCommand::kSequential, CalibrateCommand::kIdentify,
        CalibrateCommand::kCompare, CalibrateCommand::kEvaluate}) {
    if (s == ToString(c)) return c;
  }
  return InvalidArgumentError(fmt::format(
      "unknown command '{}': expected design, sequential, identify, compare or evaluate", s));
}

Status RunCalibrateCommand(CalibrateCommand command, const CalibrateFlags& f) {
  switch (command) {
    case CalibrateCommand::kDesign: {
      if (f.identify) SOILBIN_RETURN_IF_ERROR(CheckSensitivity(f, true));
      SOILBIN_ASSIGN_OR_RETURN(Context c, Prepare(f));
      SOILBIN_ASSIGN_OR_RETURN(const auto d, DoDesign(c, f));
      if (!f.identify) return Status::Ok();
      std::vector<std::vector<double>> points;
      Eigen::MatrixXd y;
      DesignRuns(d, &points, &y);
      return DoIdentify(c, f, points, y, d.chosen, &d);
    }
    case CalibrateCommand::kSequential: {
      SOILBIN_ASSIGN_OR_RETURN(Context c, Prepare(f));
      return DoSequential(c, c.file.problem).status();
    }
    case CalibrateCommand::kIdentify: {
      SOILBIN_RETURN_IF_ERROR(CheckSensitivity(f, false));
      SOILBIN_ASSIGN_OR_RETURN(Context c, Prepare(f));
      SOILBIN_ASSIGN_OR_RETURN(const auto s, DoSequential(c, c.file.problem));
      return DoIdentify(c, f, s.points, s.responses, s.chosen, nullptr);
    }
    case CalibrateCommand::kCompare: {
      SOILBIN_RETURN_IF_ERROR(CheckSensitivity(f, true));
      SOILBIN_ASSIGN_OR_RETURN(Context c, Prepare(f));
      SOILBIN_ASSIGN_OR_RETURN(const auto d, DoDesign(c, f));
      // The same target error: the sequential run stops at the CCD's verified error when that is
      // tighter than the file's tolerance.
      CalibrationProblem same = c.file.problem;
      const double ccd = same.MaxAbsRelativeErrorPct(d.verified.empty() ? d.predicted : d.verified);
      same.tolerance = std::max(1e-6, std::min(same.tolerance, ccd / 100.0));
      SOILBIN_ASSIGN_OR_RETURN(const auto s, DoSequential(c, same));
      SOILBIN_RETURN_IF_ERROR(Compare(c, d, s, f.figures));
      // Every DEM run of both methods informs the sensitivities.
      std::vector<std::vector<double>> points;
      Eigen::MatrixXd y;
      DesignRuns(d, &points, &y);
      points.insert(points.end(), s.points.begin(), s.points.end());
      Eigen::MatrixXd all(y.rows() + s.responses.rows(), y.cols());
      all << y, s.responses;
      y = all;
      return DoIdentify(c, f, points, y, s.chosen, &d);
    }
    case CalibrateCommand::kEvaluate: {
      CalibrateFlags g = f;
      g.fix.clear();  // The point, not fixed parameters: all five may be given.
      SOILBIN_ASSIGN_OR_RETURN(Context c, Prepare(g));
      return DoEvaluate(c, f.fix);
    }
  }
  return InternalError("unknown calibrate command");
}

}  // namespace soilbin::calib
