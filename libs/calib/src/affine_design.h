// The affine design matrix [1 X] of a set of parameter points, shared by the surrogate's linear
// tail and the runs' regression planes. Internal to libs/calib.
#ifndef SOILBIN_CALIB_SRC_AFFINE_DESIGN_H_
#define SOILBIN_CALIB_SRC_AFFINE_DESIGN_H_

#include <Eigen/Dense>
#include <string>

#include "soilbin/core/status.h"

namespace soilbin::calib::internal {

// [1 X] (n x (k + 1)) for the n points in the rows of x; FailedPrecondition (named after `who`)
// when it lacks full column rank, i.e. the points lie in a lower-dimensional plane and a plane
// through them is not determined.
inline Result<Eigen::MatrixXd> AffineDesign(const Eigen::MatrixXd& x, const std::string& who) {
  Eigen::MatrixXd p(x.rows(), x.cols() + 1);
  p.col(0).setOnes();
  p.rightCols(x.cols()) = x;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(p);
  qr.setThreshold(1e-10);
  if (qr.rank() < x.cols() + 1) {
    return FailedPreconditionError(
        who + ": the points lie in a lower-dimensional plane (affinely dependent)");
  }
  return p;
}

}  // namespace soilbin::calib::internal

#endif  // SOILBIN_CALIB_SRC_AFFINE_DESIGN_H_
