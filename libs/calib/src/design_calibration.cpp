#include "soilbin/calib/design_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace soilbin::calib {

bool DesignCalibrationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!fit.IsValid(error)) return false;
  if (!optimize.IsValid(error)) return false;
  if (!(desirability_shape > 0)) return fail("desirability_shape must be > 0");
  if (!(window > 0)) return fail("window must be > 0");
  return true;
}

stats::DesignOptions DefaultCalibrationDesign(const std::vector<stats::Factor>& factors) {
  stats::DesignOptions d;
  d.kind = stats::DesignKind::kCentralComposite;
  d.axial = stats::AxialDistance::kFaceCentred;
  d.factors = factors;
  d.centre_points = 2;
  if (factors.size() == 5) {
    // The article's Table 3: half fraction E = −ABCD.
    d.generators.push_back(stats::Generator{4, {0, 1, 2, 3}, -1});
  }
  return d;
}

Result<DesignCalibrationSummary> RunDesignCalibration(const CalibrationProblem& problem,
                                                      ResponseModel* model,
                                                      const DesignCalibrationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SOILBIN_RETURN_IF_ERROR(problem.Validate());
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("design calibration: " + error);
  const std::vector<stats::Factor> factors = problem.FreeFactors();
  const int k = static_cast<int>(factors.size());
  const int m = static_cast<int>(problem.targets.size());

  stats::DesignOptions design_options =
      options.design ? *options.design : DefaultCalibrationDesign(factors);
  design_options.factors = factors;
  DesignCalibrationSummary s;
  SOILBIN_ASSIGN_OR_RETURN(s.design, stats::GenerateDesign(design_options));
  SOILBIN_RETURN_IF_ERROR(
      stats::CheckModelSupported(factors, s.design.NaturalMatrix(), options.fit));

  for (const stats::DesignRun& run : s.design.runs)
    s.points.push_back(problem.FullFromCoded(run.coded));
  const auto m0 = std::chrono::steady_clock::now();
  SOILBIN_ASSIGN_OR_RETURN(const auto ys, model->EvaluateBatch(s.points));
  s.model_wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
  s.model_runs = static_cast<int>(s.points.size());
  if (static_cast<int>(ys.size()) != s.design.num_runs())
    return InternalError("design calibration: the model returned the wrong number of points");
  s.responses.resize(s.design.num_runs(), m);
  for (int r = 0; r < s.design.num_runs(); ++r) {
    if (static_cast<int>(ys[r].size()) != m)
      return InternalError(fmt::format("design calibration: run {} returned {} responses, not {}",
                                       r + 1, ys[r].size(), m));
    for (int i = 0; i < m; ++i) s.responses(r, i) = ys[r][i];
  }

  const Eigen::MatrixXd natural = s.design.NaturalMatrix();
  for (int i = 0; i < m; ++i) {
    SOILBIN_ASSIGN_OR_RETURN(stats::ResponseSurface fit,
                             stats::FitResponseSurface(factors, natural, s.responses.col(i),
                                                       options.fit, problem.targets[i].name));
    // Influence: summed partial SS of every term containing the factor.
    TargetInfluence inf;
    inf.target = problem.targets[i].name;
    inf.factor_sum_sq.assign(k, 0.0);
    for (std::size_t t = 0; t < fit.terms.size(); ++t) {
      if (fit.terms[t].is_intercept()) continue;
      double ss = -1.0;
      for (const stats::AnovaRow& row : fit.anova_partial)
        if (row.source == fit.term_names[t]) ss = row.sum_sq;
      if (ss < 0.0 || !std::isfinite(ss)) {
        // No residual df (exact fit): fall back to the squared coefficient.
        ss = fit.coefficients(static_cast<Eigen::Index>(t)) *
             fit.coefficients(static_cast<Eigen::Index>(t));
      }
      for (int j = 0; j < k; ++j)
        if (fit.terms[t].powers[j] > 0) inf.factor_sum_sq[j] += ss;
    }
    std::vector<int> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return inf.factor_sum_sq[a] > inf.factor_sum_sq[b]; });
    inf.first = order[0];
    inf.second = k > 1 ? order[1] : order[0];
    s.influence.push_back(inf);

    // Two-sided desirability around the measured value.
    const double target = problem.targets[i].measured;
    double lo = s.responses.col(i).minCoeff(), hi = s.responses.col(i).maxCoeff();
    const double w = options.window * std::abs(target);
    if (!(lo < target)) lo = target - w;
    if (!(hi > target)) hi = target + w;
    stats::DesirabilitySpec spec;
    spec.goal = stats::Goal::kTarget;
    spec.lower = lo;
    spec.upper = hi;
    spec.target = target;
    spec.shape = options.desirability_shape;
    spec.upper_shape = options.desirability_shape;
    s.desirability.push_back(spec);
    s.surfaces.push_back(std::move(fit));
  }

  std::vector<const stats::ResponseSurface*> ptrs;
  for (const auto& f : s.surfaces) ptrs.push_back(&f);
  stats::OptimizeOptions opt = options.optimize;
  // The start scan is scan_points^k; keep it affordable for five or more parameters.
  if (k >= 5) opt.scan_points = std::min(opt.scan_points, 9);
  SOILBIN_ASSIGN_OR_RETURN(s.optimum, stats::MaximizeDesirability(ptrs, s.desirability, opt));
  s.chosen = problem.FullFromCoded(s.optimum.best.coded);
  s.predicted = s.optimum.best.responses;
  if (options.verify) {
    const auto v0 = std::chrono::steady_clock::now();
    SOILBIN_ASSIGN_OR_RETURN(const auto yv, model->EvaluateBatch({s.chosen}));
    s.model_wall_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
    s.verified = yv.at(0);
    s.model_runs += 1;
    s.relative_error_pct = problem.RelativeErrorsPct(s.verified);
  } else {
    s.relative_error_pct = problem.RelativeErrorsPct(s.predicted);
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace soilbin::calib
