// Surrogates of the DEM responses fitted on the runs so far, in coded parameter units.
//
// Radial-basis interpolation with a linear tail (Powell; Forrester, Sobester & Keane 2008):
//   ŝ(x) = Σ_j w_j φ(‖x − x_j‖) + a_0 + Σ_k a_k x_k,     φ(r) = r³ (cubic, conditionally
//   positive definite of order 2, so the linear tail makes the system uniquely solvable),
// with the weights from the saddle-point system
//   [Φ + λI  P] [w]   [y]
//   [Pᵀ      0] [a] = [0],      Φ_ij = φ(‖x_i − x_j‖),  P = [1  X],
// λ ≥ 0 a small smoothing (0 interpolates exactly; DEM responses carry a little noise, so a
// relative λ of 1e-8·max Φ keeps the system well conditioned without visibly smoothing). It
// needs at least k + 1 affinely independent points (k = number of free parameters). The gradient
// ∇ŝ(x) = Σ_j w_j 3 r_j (x − x_j) + a is exact, which the Ceres calibration uses.
#ifndef SOILBIN_CALIB_SURROGATE_H_
#define SOILBIN_CALIB_SURROGATE_H_

#include <Eigen/Core>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::calib {

class RbfSurrogate {
 public:
  // `x`: n × k coded points, `y`: n responses. Fails on too few or affinely dependent points.
  static Result<RbfSurrogate> Fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                  double relative_smoothing = 1e-8);
  double Predict(const Eigen::VectorXd& x) const;
  Eigen::VectorXd Gradient(const Eigen::VectorXd& x) const;
  int num_points() const { return static_cast<int>(centres_.rows()); }
  int dimension() const { return static_cast<int>(centres_.cols()); }

 private:
  Eigen::MatrixXd centres_;
  Eigen::VectorXd weights_;
  Eigen::VectorXd tail_;  // a_0, a_1..a_k.
};

// One surrogate per target over the same points.
class MultiSurrogate {
 public:
  // `y`: n × m responses (m targets).
  static Result<MultiSurrogate> Fit(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                    double relative_smoothing = 1e-8);
  std::vector<double> Predict(const Eigen::VectorXd& x) const;
  const RbfSurrogate& target(int i) const { return surrogates_[i]; }
  int num_targets() const { return static_cast<int>(surrogates_.size()); }

 private:
  std::vector<RbfSurrogate> surrogates_;
};

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_SURROGATE_H_
