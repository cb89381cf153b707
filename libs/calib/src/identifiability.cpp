#include "soilbin/calib/identifiability.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "affine_design.h"

namespace soilbin::calib {

bool IdentifiabilityOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(step > 0 && step <= 0.5)) return fail("step must be in (0, 0.5]");
  if (!(identifiable_ratio > 0 && identifiable_ratio < 1))
    return fail("identifiable_ratio must be in (0, 1)");
  if (!(acceptance_sigma > 0)) return fail("acceptance_sigma must be > 0");
  if (!(max_accepted_fraction > 0 && max_accepted_fraction <= 1))
    return fail("max_accepted_fraction must be in (0, 1]");
  if (samples < 0) return fail("samples must be >= 0");
  for (double n : model_noise)
    if (!(n >= 0) || !std::isfinite(n)) return fail("model_noise must be finite and >= 0");
  return true;
}

std::string IdentifiabilitySummary::DirectionText(int q) const {
  std::string out;
  for (int j = 0; j < directions.rows(); ++j) {
    const double c = directions(j, q);
    if (std::abs(c) < 0.1) continue;
    if (out.empty())
      out += fmt::format("{:.2f}·{}", c, parameters[j]);
    else
      out += fmt::format(" {} {:.2f}·{}", c < 0 ? "−" : "+", std::abs(c), parameters[j]);
  }
  return out;
}

std::vector<std::string> IdentifiabilitySummary::IdentifiableNames() const {
  std::vector<std::string> out;
  for (const auto& v : verdicts)
    if (v.identifiable) out.push_back(v.name);
  return out;
}

std::vector<std::string> IdentifiabilitySummary::FreeNames() const {
  std::vector<std::string> out;
  for (const auto& v : verdicts)
    if (!v.identifiable) out.push_back(v.name);
  return out;
}

Result<IdentifiabilitySummary> AnalyseIdentifiability(const CalibrationProblem& problem,
                                                      const CodedModel& model,
                                                      const std::vector<double>& solution_full,
                                                      const IdentifiabilityOptions& options) {
  SOILBIN_RETURN_IF_ERROR(problem.Validate());
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("identifiability: " + error);
  if (solution_full.size() != problem.parameters.size())
    return InvalidArgumentError("identifiability: solution has the wrong number of parameters");
  const std::vector<int> free = problem.FreeIndices();
  const int k = static_cast<int>(free.size());
  const int m = static_cast<int>(problem.targets.size());
  if (!options.model_noise.empty() && static_cast<int>(options.model_noise.size()) != m)
    return InvalidArgumentError("identifiability: model_noise needs one value per target");
  IdentifiabilitySummary s;
  for (int j : free) s.parameters.push_back(problem.parameters[j].name);
  for (const auto& t : problem.targets) s.targets.push_back(t.name);
  // s_i' = √(s_i² + σ_i²).
  for (int i = 0; i < m; ++i) {
    const double si = problem.TargetScale(i);
    const double ni = options.model_noise.empty() ? 0.0 : options.model_noise[i];
    s.target_scale.push_back(std::sqrt(si * si + ni * ni));
  }

  const std::vector<double> xs = problem.FreeCodedFromFull(solution_full);
  Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(xs.data(), k);
  s.scaled_sensitivity.resize(m, k);
  s.normalised_sensitivity.resize(m, k);
  for (int j = 0; j < k; ++j) {
    // Central difference, one-sided at a bound (coded box [−1, 1]).
    Eigen::VectorXd xp = x0, xm = x0;
    xp(j) = std::min(1.0, x0(j) + options.step);
    xm(j) = std::max(-1.0, x0(j) - options.step);
    const double h = xp(j) - xm(j);
    const std::vector<double> yp = model(xp), ym = model(xm);
    if (static_cast<int>(yp.size()) != m || static_cast<int>(ym.size()) != m)
      return InvalidArgumentError("identifiability: model returned the wrong number of targets");
    for (int i = 0; i < m; ++i) {
      const double d = (yp[i] - ym[i]) / h;
      s.scaled_sensitivity(i, j) = d / s.target_scale[i];
      s.normalised_sensitivity(i, j) = d / std::abs(problem.targets[i].measured);
    }
  }
  const Eigen::MatrixXd& S = s.scaled_sensitivity;
  s.correlation.resize(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      const double na = S.col(a).norm(), nb = S.col(b).norm();
      s.correlation(a, b) = (na > 0 && nb > 0) ? S.col(a).dot(S.col(b)) / (na * nb) : 0.0;
    }
  // SᵀS = V Σ² Vᵀ gives all k right singular vectors, including the null space.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S.transpose() * S);
  s.singular_values.resize(k);
  s.directions.resize(k, k);
  for (int q = 0; q < k; ++q) {
    const int src = k - 1 - q;  // Descending.
    s.singular_values(q) = std::sqrt(std::max(0.0, eig.eigenvalues()(src)));
    Eigen::VectorXd v = eig.eigenvectors().col(src);
    // Sign convention: the largest component positive.
    Eigen::Index imax;
    v.cwiseAbs().maxCoeff(&imax);
    if (v(imax) < 0) v = -v;
    s.directions.col(q) = v;
    if (s.singular_values(q) < 1.0) s.free_directions.push_back(q);
  }
  const Eigen::MatrixXd C = (S.transpose() * S + Eigen::MatrixXd::Identity(k, k)).inverse();

  // Acceptance sampling.
  std::vector<std::vector<double>> accepted;  // Coded.
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unif(-1.0, 1.0);
  Eigen::VectorXd x(k);
  for (int n = 0; n < options.samples; ++n) {
    for (int j = 0; j < k; ++j) x(j) = unif(rng);
    const std::vector<double> y = model(x);
    bool ok = true;
    for (int i = 0; i < m && ok; ++i)
      ok = std::abs(y[i] - problem.targets[i].measured) <=
           options.acceptance_sigma * s.target_scale[i];
    if (ok) accepted.emplace_back(x.data(), x.data() + k);
  }
  s.samples = options.samples;
  s.accepted = static_cast<int>(accepted.size());

  for (int j = 0; j < k; ++j) {
    const Parameter& p = problem.parameters[free[j]];
    const stats::Factor f = p.AsFactor();
    ParameterVerdict v;
    v.name = p.name;
    v.value = solution_full[free[j]];
    v.posterior_ratio = std::sqrt(C(j, j));
    v.sd_natural = v.posterior_ratio * f.half_range();
    v.locally_identifiable = v.posterior_ratio < options.identifiable_ratio;
    v.identifiable = v.locally_identifiable;
    if (accepted.empty()) {
      v.accepted_min = v.accepted_max = v.accepted_q05 = v.accepted_q95 =
          std::numeric_limits<double>::quiet_NaN();
      v.accepted_fraction_of_range = std::numeric_limits<double>::quiet_NaN();
    } else {
      std::vector<double> col;
      for (const auto& a : accepted) col.push_back(f.ToNatural(a[j]));
      std::sort(col.begin(), col.end());
      auto q = [&](double p) {
        const double pos = p * (col.size() - 1);
        const std::size_t i = static_cast<std::size_t>(std::floor(pos));
        const std::size_t i1 = std::min(i + 1, col.size() - 1);
        return col[i] + (pos - i) * (col[i1] - col[i]);
      };
      v.accepted_min = col.front();
      v.accepted_max = col.back();
      v.accepted_q05 = q(0.05);
      v.accepted_q95 = q(0.95);
      v.accepted_fraction_of_range = (v.accepted_q95 - v.accepted_q05) / (f.high - f.low);
      v.identifiable =
          v.locally_identifiable && v.accepted_fraction_of_range <= options.max_accepted_fraction;
    }
    s.verdicts.push_back(v);
  }
  const std::size_t keep = std::min<std::size_t>(accepted.size(), 2000);
  for (std::size_t a = 0; a < keep; ++a) {
    std::vector<double> nat(k);
    for (int j = 0; j < k; ++j)
      nat[j] = problem.parameters[free[j]].AsFactor().ToNatural(accepted[a][j]);
    s.accepted_points.push_back(nat);
  }
  return s;
}

const char* ToString(SensitivitySource s) {
  switch (s) {
    case SensitivitySource::kAuto:
      return "auto";
    case SensitivitySource::kRegression:
      return "regression";
    case SensitivitySource::kSurrogate:
      return "surrogate";
    case SensitivitySource::kQuadratic:
      return "quadratic";
  }
  return "auto";
}

Result<SensitivitySource> SensitivitySourceFromString(std::string_view s) {
  for (SensitivitySource v : {SensitivitySource::kAuto, SensitivitySource::kRegression,
                              SensitivitySource::kSurrogate, SensitivitySource::kQuadratic})
    if (s == ToString(v)) return v;
  return InvalidArgumentError(
      fmt::format("sensitivity source '{}': expected auto, regression, surrogate or quadratic", s));
}

SensitivitySource ResolveSensitivitySource(SensitivitySource requested, bool have_surfaces,
                                           bool noisy_model) {
  if (requested != SensitivitySource::kAuto) return requested;
  if (have_surfaces) return SensitivitySource::kQuadratic;
  return noisy_model ? SensitivitySource::kRegression : SensitivitySource::kSurrogate;
}

std::vector<double> SurfaceSensitivity::Predict(const Eigen::VectorXd& coded) const {
  const std::vector<double> x(coded.data(), coded.data() + coded.size());
  std::vector<double> y;
  y.reserve(surfaces.size());
  for (const auto& f : surfaces) y.push_back(f.PredictCoded(x));
  return y;
}

Eigen::MatrixXd SurfaceSensitivity::Gradient(const Eigen::VectorXd& coded) const {
  const int k = static_cast<int>(coded.size());
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(surfaces.size()), k);
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const auto& f = surfaces[i];
    for (std::size_t t = 0; t < f.terms.size(); ++t) {
      const auto& pw = f.terms[t].powers;
      // ∂/∂x_j Π_l x_l^{p_l} = p_j x_j^{p_j − 1} Π_{l≠j} x_l^{p_l}.
      for (int j = 0; j < k; ++j) {
        if (pw[j] == 0) continue;
        double d = pw[j] * std::pow(coded(j), pw[j] - 1);
        for (int l = 0; l < k; ++l)
          if (l != j) d *= std::pow(coded(l), pw[l]);
        g(static_cast<Eigen::Index>(i), j) += f.coefficients(static_cast<Eigen::Index>(t)) * d;
      }
    }
  }
  return g;
}

Result<SurfaceSensitivity> MakeSurfaceSensitivity(std::vector<stats::ResponseSurface> surfaces,
                                                  int num_free) {
  if (surfaces.empty())
    return FailedPreconditionError("quadratic sensitivities: no fitted response surfaces");
  SurfaceSensitivity s;
  s.residual_sd.resize(static_cast<Eigen::Index>(surfaces.size()));
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const auto& f = surfaces[i];
    if (static_cast<int>(f.factors.size()) != num_free)
      return InvalidArgumentError(
          fmt::format("quadratic sensitivities: surface '{}' has {} factors, the problem {} free "
                      "parameters",
                      f.response, f.factors.size(), num_free));
    if (f.residual.df < 1 || !std::isfinite(f.sigma))
      return FailedPreconditionError(fmt::format(
          "quadratic sensitivities: surface '{}' has no residual degree of freedom ({} runs, {} "
          "terms): its scatter is unknown",
          f.response, f.num_runs, f.num_terms));
    s.residual_sd(static_cast<Eigen::Index>(i)) = f.sigma;
  }
  s.surfaces = std::move(surfaces);
  return s;
}

std::vector<double> RunRegression::Predict(const Eigen::VectorXd& coded) const {
  const Eigen::VectorXd y = intercept + slope * coded;
  return std::vector<double>(y.data(), y.data() + y.size());
}

Result<RunRegression> RegressRuns(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  const int n = static_cast<int>(x.rows());
  const int k = static_cast<int>(x.cols());
  const int m = static_cast<int>(y.cols());
  if (y.rows() != n) return InvalidArgumentError("RegressRuns: x and y rows differ");
  if (n < k + 3)
    return FailedPreconditionError(fmt::format(
        "RegressRuns: {} runs leave fewer than 2 residual degrees of freedom for a plane in {} "
        "parameters (need {})",
        n, k, k + 3));
  if (!x.allFinite() || !y.allFinite()) return DataError("RegressRuns: a value is not finite");
  // Affine independence: [1 X] must have full column rank.
  SOILBIN_ASSIGN_OR_RETURN(const Eigen::MatrixXd p, internal::AffineDesign(x, "RegressRuns"));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(p);
  const Eigen::MatrixXd pinv = (p.transpose() * p).inverse();
  RunRegression r;
  r.dof = n - k - 1;
  r.intercept.resize(m);
  r.slope.resize(m, k);
  r.slope_se.resize(m, k);
  r.residual_sd.resize(m);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd beta = qr.solve(y.col(i));
    const double rss = (y.col(i) - p * beta).squaredNorm();
    const double sd = std::sqrt(rss / r.dof);
    r.intercept(i) = beta(0);
    r.slope.row(i) = beta.tail(k).transpose();
    for (int j = 0; j < k; ++j) r.slope_se(i, j) = sd * std::sqrt(pinv(j + 1, j + 1));
    r.residual_sd(i) = sd;
  }
  return r;
}

}  // namespace soilbin::calib
