#include "soilbin/calib/surrogate.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "affine_design.h"

namespace soilbin::calib {

Result<RbfSurrogate> RbfSurrogate::Fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                       double relative_smoothing) {
  const int n = static_cast<int>(x.rows());
  const int k = static_cast<int>(x.cols());
  if (y.size() != n) return InvalidArgumentError("RbfSurrogate: x and y sizes differ");
  if (n < k + 1)
    return FailedPreconditionError(fmt::format(
        "RbfSurrogate: {} points cannot support a linear tail in {} parameters (need {})", n, k,
        k + 1));
  if (!y.allFinite()) return DataError("RbfSurrogate: a response is not finite");
  // Affine independence: [1 X] must have full column rank.
  SOILBIN_ASSIGN_OR_RETURN(const Eigen::MatrixXd p, internal::AffineDesign(x, "RbfSurrogate"));
  Eigen::MatrixXd phi(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) phi(i, j) = std::pow((x.row(i) - x.row(j)).norm(), 3);
  const double lambda = relative_smoothing * std::max(phi.maxCoeff(), 1e-300);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + k + 1, n + k + 1);
  a.topLeftCorner(n, n) = phi + lambda * Eigen::MatrixXd::Identity(n, n);
  a.topRightCorner(n, k + 1) = p;
  a.bottomLeftCorner(k + 1, n) = p.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k + 1);
  rhs.head(n) = y;
  const Eigen::VectorXd sol = a.fullPivLu().solve(rhs);
  if (!sol.allFinite()) return FailedPreconditionError("RbfSurrogate: singular system");
  RbfSurrogate s;
  s.centres_ = x;
  s.weights_ = sol.head(n);
  s.tail_ = sol.tail(k + 1);
  return s;
}

double RbfSurrogate::Predict(const Eigen::VectorXd& x) const {
  double v = tail_(0) + tail_.tail(x.size()).dot(x);
  for (int j = 0; j < centres_.rows(); ++j)
    v += weights_(j) * std::pow((x - centres_.row(j).transpose()).norm(), 3);
  return v;
}

Eigen::VectorXd RbfSurrogate::Gradient(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g = tail_.tail(x.size());
  for (int j = 0; j < centres_.rows(); ++j) {
    const Eigen::VectorXd d = x - centres_.row(j).transpose();
    g += weights_(j) * 3.0 * d.norm() * d;
  }
  return g;
}

Result<MultiSurrogate> MultiSurrogate::Fit(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                           double relative_smoothing) {
  if (y.rows() != x.rows()) return InvalidArgumentError("MultiSurrogate: x and y rows differ");
  MultiSurrogate m;
  for (int i = 0; i < y.cols(); ++i) {
    SOILBIN_ASSIGN_OR_RETURN(RbfSurrogate s, RbfSurrogate::Fit(x, y.col(i), relative_smoothing));
    m.surrogates_.push_back(std::move(s));
  }
  return m;
}

std::vector<double> MultiSurrogate::Predict(const Eigen::VectorXd& x) const {
  std::vector<double> out;
  for (const auto& s : surrogates_) out.push_back(s.Predict(x));
  return out;
}

}  // namespace soilbin::calib
