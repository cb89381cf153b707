#include "soilbin/calib/sequential.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "soilbin/stats/design.h"

namespace soilbin::calib {

bool SequentialOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (initial_runs < 0) return fail("initial_runs must be >= 0");
  if (max_runs < 1) return fail("max_runs must be >= 1");
  if (batch_size < 1) return fail("batch_size must be >= 1");
  if (!(regularisation >= 0)) return fail("regularisation must be >= 0");
  if (!(min_distance >= 0)) return fail("min_distance must be >= 0");
  if (starts < 1) return fail("starts must be >= 1");
  return true;
}

namespace {

// r_i = (ŝ_i(x) − T_i)/s_i for the m targets, then √ρ (x − x_0) for the k coordinates.
class SurrogateCost : public ceres::CostFunction {
 public:
  SurrogateCost(const CalibrationProblem& problem, const MultiSurrogate& surrogate,
                const Eigen::VectorXd& anchor, double regularisation)
      : problem_(problem),
        surrogate_(surrogate),
        anchor_(anchor),
        sqrt_rho_(std::sqrt(regularisation)) {
    const int k = static_cast<int>(anchor.size());
    set_num_residuals(surrogate.num_targets() + k);
    mutable_parameter_block_sizes()->push_back(k);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int k = static_cast<int>(anchor_.size());
    const int m = surrogate_.num_targets();
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], k);
    const Eigen::VectorXd xv = x;
    for (int i = 0; i < m; ++i) {
      const double s = problem_.TargetScale(i);
      residuals[i] = (surrogate_.target(i).Predict(xv) - problem_.targets[i].measured) / s;
      if (jacobians && jacobians[0]) {
        const Eigen::VectorXd g = surrogate_.target(i).Gradient(xv) / s;
        for (int j = 0; j < k; ++j) jacobians[0][i * k + j] = g(j);
      }
    }
    for (int j = 0; j < k; ++j) {
      residuals[m + j] = sqrt_rho_ * (xv(j) - anchor_(j));
      if (jacobians && jacobians[0])
        for (int l = 0; l < k; ++l) jacobians[0][(m + j) * k + l] = j == l ? sqrt_rho_ : 0.0;
    }
    return true;
  }

 private:
  const CalibrationProblem& problem_;
  const MultiSurrogate& surrogate_;
  Eigen::VectorXd anchor_;
  double sqrt_rho_;
};

double SurrogateTargetCost(const CalibrationProblem& problem, const MultiSurrogate& s,
                           const Eigen::VectorXd& x) {
  double c = 0.0;
  const std::vector<double> y = s.Predict(x);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double r =
        (y[i] - problem.targets[i].measured) / problem.TargetScale(static_cast<int>(i));
    c += 0.5 * r * r;
  }
  return c;
}

}  // namespace

Result<SurrogateSolution> SolveOnSurrogate(const CalibrationProblem& problem,
                                           const MultiSurrogate& surrogate,
                                           const std::vector<std::vector<double>>& starts,
                                           const std::vector<double>& anchor,
                                           double regularisation) {
  const int k = problem.num_free();
  if (starts.empty()) return InvalidArgumentError("SolveOnSurrogate: no starts");
  Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(anchor.data(), k);
  SurrogateSolution best;
  best.cost = std::numeric_limits<double>::infinity();
  for (const auto& start : starts) {
    std::vector<double> x = start;
    for (double& v : x) v = std::clamp(v, -1.0, 1.0);
    ceres::Problem cp;
    cp.AddResidualBlock(new SurrogateCost(problem, surrogate, a, regularisation), nullptr,
                        x.data());
    for (int j = 0; j < k; ++j) {
      cp.SetParameterLowerBound(x.data(), j, -1.0);
      cp.SetParameterUpperBound(x.data(), j, 1.0);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 100;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), k);
    const double c = SurrogateTargetCost(problem, surrogate, xv);
    if (std::isfinite(c) && c < best.cost - 1e-15) {
      best.cost = c;
      best.coded = x;
    }
  }
  if (best.coded.empty()) return FailedPreconditionError("SolveOnSurrogate: no finite solution");
  best.predicted = surrogate.Predict(Eigen::Map<const Eigen::VectorXd>(best.coded.data(), k));
  return best;
}

int RunsToReach(const CalibrationProblem& problem, const Eigen::MatrixXd& responses, double pct) {
  for (int r = 0; r < responses.rows(); ++r) {
    std::vector<double> y(responses.cols());
    for (int i = 0; i < responses.cols(); ++i) y[i] = responses(r, i);
    if (problem.MaxAbsRelativeErrorPct(y) <= pct) return r + 1;
  }
  return -1;
}

Result<SequentialSummary> RunSequentialCalibration(const CalibrationProblem& problem,
                                                   ResponseModel* model,
                                                   const SequentialOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SOILBIN_RETURN_IF_ERROR(problem.Validate());
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("sequential calibration: " + error);
  const std::vector<stats::Factor> factors = problem.FreeFactors();
  const int k = static_cast<int>(factors.size());
  const int m = static_cast<int>(problem.targets.size());
  const double tol_pct = 100.0 * problem.tolerance;
  const int n0 =
      std::min(options.max_runs, options.initial_runs > 0 ? options.initial_runs : k + 2);
  if (n0 < k + 1)
    return InvalidArgumentError(fmt::format(
        "sequential calibration: initial_runs {} is below k + 1 = {} (the surrogate's linear tail)",
        n0, k + 1));

  SequentialSummary s;
  std::vector<std::vector<double>> coded;  // Free coded of every run.
  std::vector<std::vector<double>> ys;
  auto run_batch = [&](const std::vector<std::vector<double>>& batch_coded) -> Status {
    std::vector<std::vector<double>> full;
    for (const auto& c : batch_coded) full.push_back(problem.FullFromCoded(c));
    const auto m0 = std::chrono::steady_clock::now();
    SOILBIN_ASSIGN_OR_RETURN(auto out, model->EvaluateBatch(full));
    s.model_wall_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
    if (out.size() != full.size()) return InternalError("model returned the wrong batch size");
    for (std::size_t b = 0; b < full.size(); ++b) {
      if (static_cast<int>(out[b].size()) != m)
        return InternalError("model returned the wrong number of responses");
      coded.push_back(batch_coded[b]);
      s.points.push_back(full[b]);
      ys.push_back(out[b]);
    }
    return Status::Ok();
  };
  auto best_index = [&]() {
    int best = 0;
    for (int r = 1; r < static_cast<int>(ys.size()); ++r)
      if (problem.MaxAbsRelativeErrorPct(ys[r]) < problem.MaxAbsRelativeErrorPct(ys[best]))
        best = r;
    return best;
  };

  // 1. Initial maximin Latin hypercube.
  stats::DesignOptions lhs;
  lhs.kind = stats::DesignKind::kLatinHypercube;
  lhs.factors = factors;
  lhs.runs = n0;
  lhs.lhs_candidates = 50;
  lhs.seed = options.seed;
  SOILBIN_ASSIGN_OR_RETURN(const stats::Design initial, stats::GenerateDesign(lhs));
  std::vector<std::vector<double>> first;
  for (const auto& run : initial.runs) first.push_back(run.coded);
  SOILBIN_RETURN_IF_ERROR(run_batch(first));

  std::mt19937_64 rng(options.seed + 17);
  std::uniform_real_distribution<double> unif(-1.0, 1.0);
  bool converged = problem.MaxAbsRelativeErrorPct(ys[best_index()]) <= tol_pct;
  while (!converged && static_cast<int>(ys.size()) < options.max_runs) {
    const int n = static_cast<int>(ys.size());
    Eigen::MatrixXd x(n, k), y(n, m);
    for (int r = 0; r < n; ++r) {
      for (int j = 0; j < k; ++j) x(r, j) = coded[r][j];
      for (int i = 0; i < m; ++i) y(r, i) = ys[r][i];
    }
    SOILBIN_ASSIGN_OR_RETURN(const MultiSurrogate sur, MultiSurrogate::Fit(x, y));
    // Starts: the best runs so far, the box centre and random points.
    std::vector<int> order(n);
    for (int r = 0; r < n; ++r) order[r] = r;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return problem.MaxAbsRelativeErrorPct(ys[a]) < problem.MaxAbsRelativeErrorPct(ys[b]);
    });
    const std::vector<double> anchor = coded[order[0]];
    const int batch = std::min(options.batch_size, options.max_runs - n);
    std::vector<std::vector<double>> next;
    std::vector<bool> explore;
    auto too_close = [&](const std::vector<double>& c) {
      auto dist = [&](const std::vector<double>& a) {
        double d2 = 0;
        for (int j = 0; j < k; ++j) d2 += (a[j] - c[j]) * (a[j] - c[j]);
        return std::sqrt(d2);
      };
      for (const auto& e : coded)
        if (dist(e) < options.min_distance) return true;
      for (const auto& e : next)
        if (dist(e) < options.min_distance) return true;
      return false;
    };
    for (int b = 0; b < batch; ++b) {
      std::vector<std::vector<double>> starts;
      const int from_runs = std::min<int>(n, std::max(1, options.starts / 2));
      for (int r = 0; r < from_runs; ++r) starts.push_back(coded[order[(r + b) % n]]);
      starts.push_back(std::vector<double>(k, 0.0));
      while (static_cast<int>(starts.size()) < options.starts + 1) {
        std::vector<double> c(k);
        for (double& v : c) v = unif(rng);
        starts.push_back(c);
      }
      SOILBIN_ASSIGN_OR_RETURN(
          const SurrogateSolution sol,
          SolveOnSurrogate(problem, sur, starts, b == 0 ? anchor : starts[b % starts.size()],
                           options.regularisation));
      if (!too_close(sol.coded)) {
        next.push_back(sol.coded);
        explore.push_back(false);
        continue;
      }
      // Space-filling step among the points the surrogate still finds promising.
      std::vector<std::vector<double>> cands;
      std::vector<double> costs;
      for (int c = 0; c < 4000; ++c) {
        std::vector<double> p(k);
        for (double& v : p) v = unif(rng);
        cands.push_back(p);
        costs.push_back(
            SurrogateTargetCost(problem, sur, Eigen::Map<const Eigen::VectorXd>(p.data(), k)));
      }
      const double best_cost = *std::min_element(costs.begin(), costs.end());
      double best_d = -1.0;
      std::vector<double> pick = cands[0];
      for (std::size_t c = 0; c < cands.size(); ++c) {
        if (costs[c] > 4.0 * best_cost + 0.5) continue;
        double dmin = std::numeric_limits<double>::infinity();
        for (const auto& e : coded) {
          double d2 = 0;
          for (int j = 0; j < k; ++j) d2 += (e[j] - cands[c][j]) * (e[j] - cands[c][j]);
          dmin = std::min(dmin, d2);
        }
        if (dmin > best_d) {
          best_d = dmin;
          pick = cands[c];
        }
      }
      next.push_back(pick);
      explore.push_back(true);
    }
    const int before = static_cast<int>(ys.size());
    SOILBIN_RETURN_IF_ERROR(run_batch(next));
    for (int b = 0; b < static_cast<int>(next.size()); ++b) {
      SequentialRound round;
      round.runs_so_far = before + b + 1;
      round.exploration = explore[b];
      round.coded = next[b];
      round.responses = ys[before + b];
      round.max_abs_re_pct = problem.MaxAbsRelativeErrorPct(round.responses);
      if (options.progress)
        std::cerr << fmt::format("sequential: run {} {}: max |RE| {:.2f} %\n", round.runs_so_far,
                                 round.exploration ? "(explore)" : "(optimum)",
                                 round.max_abs_re_pct);
      s.rounds.push_back(round);
    }
    converged = problem.MaxAbsRelativeErrorPct(ys[best_index()]) <= tol_pct;
  }

  s.converged = converged;
  s.termination = converged ? fmt::format("converged: max |RE| <= {:.3g} % at a model run", tol_pct)
                            : fmt::format("max_runs ({}) reached", options.max_runs);
  s.best_run = best_index();
  s.chosen = s.points[s.best_run];
  s.responses_at_chosen = ys[s.best_run];
  s.relative_error_pct = problem.RelativeErrorsPct(s.responses_at_chosen);
  s.model_runs = static_cast<int>(ys.size());
  s.responses.resize(s.model_runs, m);
  for (int r = 0; r < s.model_runs; ++r)
    for (int i = 0; i < m; ++i) s.responses(r, i) = ys[r][i];
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace soilbin::calib
