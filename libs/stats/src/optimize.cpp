#include "soilbin/stats/optimize.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace soilbin::stats {

namespace {

Status CheckProblem(const std::vector<const ResponseSurface*>& surfaces,
                    const std::vector<DesirabilitySpec>& specs) {
  if (surfaces.empty()) return InvalidArgumentError("no response surfaces to optimise");
  if (surfaces.size() != specs.size())
    return InvalidArgumentError(fmt::format("{} surfaces but {} desirability specifications",
                                            surfaces.size(), specs.size()));
  const auto& f0 = surfaces[0]->factors;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    SOILBIN_CHECK(surfaces[i] != nullptr);
    std::string error;
    if (!specs[i].IsValid(&error))
      return InvalidArgumentError(fmt::format("response '{}': {}", surfaces[i]->response, error));
    const auto& fi = surfaces[i]->factors;
    bool same = fi.size() == f0.size();
    for (std::size_t j = 0; same && j < fi.size(); ++j)
      same = fi[j].name == f0[j].name && fi[j].low == f0[j].low && fi[j].high == f0[j].high;
    if (!same)
      return InvalidArgumentError(fmt::format(
          "response '{}' was fitted on other factors or ranges than '{}'; every surface must "
          "share the factors",
          surfaces[i]->response, surfaces[0]->response));
  }
  return Status::Ok();
}

DesirabilityPoint EvaluateCoded(const std::vector<const ResponseSurface*>& surfaces,
                                const std::vector<DesirabilitySpec>& specs,
                                const std::vector<double>& coded) {
  DesirabilityPoint p;
  p.coded = coded;
  const auto& factors = surfaces[0]->factors;
  for (std::size_t j = 0; j < coded.size(); ++j)
    p.natural.push_back(factors[j].ToNatural(coded[j]));
  std::vector<double> w;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    p.responses.push_back(surfaces[i]->PredictCoded(coded));
    p.desirabilities.push_back(Desirability(specs[i], p.responses.back()));
    w.push_back(specs[i].importance);
  }
  p.overall = CombineDesirabilities(p.desirabilities, w);
  return p;
}

double CentreDistance(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s;
}

// Better: higher D; on a tie, nearer the box centre.
bool Better(const DesirabilityPoint& a, const DesirabilityPoint& b) {
  if (a.overall != b.overall) return a.overall > b.overall;
  return CentreDistance(a.coded) < CentreDistance(b.coded);
}

// Box-constrained Nelder–Mead maximising D from `start`; counts evaluations.
DesirabilityPoint NelderMead(const std::vector<const ResponseSurface*>& surfaces,
                             const std::vector<DesirabilitySpec>& specs,
                             const std::vector<double>& start, const OptimizeOptions& options,
                             int* evaluations) {
  const int k = static_cast<int>(start.size());
  auto clamp = [](std::vector<double> x) {
    for (double& v : x) v = std::clamp(v, -1.0, 1.0);
    return x;
  };
  auto eval = [&](const std::vector<double>& x) {
    ++*evaluations;
    return EvaluateCoded(surfaces, specs, clamp(x));
  };
  std::vector<DesirabilityPoint> simplex;
  simplex.push_back(eval(start));
  for (int j = 0; j < k; ++j) {
    std::vector<double> x = start;
    x[j] += (x[j] > 0.9 ? -0.1 : 0.1);
    simplex.push_back(eval(x));
  }
  int used = k + 1;
  while (used < options.max_evaluations) {
    std::sort(simplex.begin(), simplex.end(), Better);
    if (simplex.front().overall - simplex.back().overall <= options.tolerance) {
      double size = 0.0;
      for (int v = 1; v <= k; ++v)
        for (int j = 0; j < k; ++j)
          size = std::max(size, std::abs(simplex[v].coded[j] - simplex[0].coded[j]));
      if (size < 1e-9) break;
      if (simplex.front().overall > 0.0 && size < 1e-6) break;
    }
    std::vector<double> centroid(k, 0.0);
    for (int v = 0; v < k; ++v)
      for (int j = 0; j < k; ++j) centroid[j] += simplex[v].coded[j] / k;
    auto along = [&](double t) {
      std::vector<double> x(k);
      for (int j = 0; j < k; ++j) x[j] = centroid[j] + t * (simplex[k].coded[j] - centroid[j]);
      return x;
    };
    DesirabilityPoint r = eval(along(-1.0));
    ++used;
    if (Better(r, simplex[0])) {
      DesirabilityPoint e = eval(along(-2.0));
      ++used;
      simplex[k] = Better(e, r) ? e : r;
    } else if (Better(r, simplex[k - 1])) {
      simplex[k] = r;
    } else {
      DesirabilityPoint c = Better(r, simplex[k]) ? eval(along(-0.5)) : eval(along(0.5));
      ++used;
      if (Better(c, simplex[k]) || Better(c, r)) {
        simplex[k] = c;
      } else {
        for (int v = 1; v <= k; ++v) {
          std::vector<double> x(k);
          for (int j = 0; j < k; ++j)
            x[j] = simplex[0].coded[j] + 0.5 * (simplex[v].coded[j] - simplex[0].coded[j]);
          simplex[v] = eval(x);
          ++used;
        }
      }
    }
  }
  std::sort(simplex.begin(), simplex.end(), Better);
  return simplex.front();
}

}  // namespace

bool OptimizeOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (starts < 1) return fail("starts must be ≥ 1");
  if (scan_points < 2) return fail("scan_points must be ≥ 2");
  if (max_evaluations < 10) return fail("max_evaluations must be ≥ 10");
  if (!(tolerance >= 0.0)) return fail("tolerance must be ≥ 0");
  return true;
}

Result<DesirabilityPoint> EvaluateDesirability(const std::vector<const ResponseSurface*>& surfaces,
                                               const std::vector<DesirabilitySpec>& specs,
                                               const std::vector<double>& natural) {
  SOILBIN_RETURN_IF_ERROR(CheckProblem(surfaces, specs));
  const auto& factors = surfaces[0]->factors;
  if (natural.size() != factors.size())
    return InvalidArgumentError(
        fmt::format("a point needs {} factor values, got {}", factors.size(), natural.size()));
  std::vector<double> coded;
  for (std::size_t j = 0; j < natural.size(); ++j) coded.push_back(factors[j].ToCoded(natural[j]));
  return EvaluateCoded(surfaces, specs, coded);
}

Result<OptimizeSummary> MaximizeDesirability(const std::vector<const ResponseSurface*>& surfaces,
                                             const std::vector<DesirabilitySpec>& specs,
                                             const OptimizeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_RETURN_IF_ERROR(CheckProblem(surfaces, specs));
  const int k = static_cast<int>(surfaces[0]->factors.size());
  OptimizeSummary summary;

  // Start scan over a grid (points per factor reduced until the grid holds ≤ 1e6 points).
  int g = options.scan_points;
  while (g > 2 && std::pow(static_cast<double>(g), k) > 1e6) --g;
  long total = 1;
  for (int j = 0; j < k; ++j) total *= g;
  std::vector<DesirabilityPoint> scan;
  scan.reserve(total);
  for (long idx = 0; idx < total; ++idx) {
    std::vector<double> x(k);
    long rem = idx;
    for (int j = 0; j < k; ++j) {
      x[j] = -1.0 + 2.0 * static_cast<double>(rem % g) / (g - 1);
      rem /= g;
    }
    scan.push_back(EvaluateCoded(surfaces, specs, x));
  }
  summary.evaluations += static_cast<int>(total);
  std::sort(scan.begin(), scan.end(), Better);

  std::vector<std::vector<double>> starts;
  const int from_grid = std::max(1, (options.starts + 1) / 2);
  for (const auto& p : scan) {
    if (static_cast<int>(starts.size()) >= from_grid) break;
    bool distinct = true;
    for (const auto& s : starts) {
      double d = 0.0;
      for (int j = 0; j < k; ++j) d = std::max(d, std::abs(s[j] - p.coded[j]));
      if (d < 2.5 * 2.0 / (g - 1)) distinct = false;
    }
    if (distinct) starts.push_back(p.coded);
  }
  std::mt19937_64 rng(options.seed);
  while (static_cast<int>(starts.size()) < options.starts) {
    std::vector<double> x(k);
    for (double& v : x) v = -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    starts.push_back(x);
  }
  summary.starts = static_cast<int>(starts.size());

  std::vector<DesirabilityPoint> found;
  for (const auto& s : starts) {
    DesirabilityPoint p = NelderMead(surfaces, specs, s, options, &summary.evaluations);
    p = NelderMead(surfaces, specs, p.coded, options, &summary.evaluations);
    found.push_back(p);
  }
  std::sort(found.begin(), found.end(), Better);
  for (const auto& p : found) {
    bool distinct = true;
    for (const auto& q : summary.local_optima) {
      double d = 0.0;
      for (int j = 0; j < k; ++j) d = std::max(d, std::abs(q.coded[j] - p.coded[j]));
      if (d < 1e-3) distinct = false;
    }
    if (distinct) summary.local_optima.push_back(p);
  }
  summary.best = summary.local_optima.front();
  return summary;
}

Result<DesirabilityGrid> EvaluateDesirabilityGrid(
    const std::vector<const ResponseSurface*>& surfaces, const std::vector<DesirabilitySpec>& specs,
    int factor_x, int factor_y, int nx, int ny, const std::vector<double>& fixed_natural) {
  SOILBIN_RETURN_IF_ERROR(CheckProblem(surfaces, specs));
  SOILBIN_ASSIGN_OR_RETURN(FactorGrid layout, MakeFactorGrid(surfaces[0]->factors, factor_x,
                                                             factor_y, nx, ny, fixed_natural));
  DesirabilityGrid grid;
  grid.factor_x = factor_x;
  grid.factor_y = factor_y;
  grid.x = std::move(layout.x);
  grid.y = std::move(layout.y);
  for (const std::vector<double>& coded : layout.coded)
    grid.points.push_back(EvaluateCoded(surfaces, specs, coded));
  return grid;
}

}  // namespace soilbin::stats
