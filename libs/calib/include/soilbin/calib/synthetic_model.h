// An analytic stand-in for the three virtual tests, with known truth and a known identifiability
// structure, for tests, documentation and `soilbin-calibrate --model synthetic`.
//
// Five parameters in the article's order and ranges (Table 2): shear modulus G, soil–soil static
// friction mu_s, rolling friction mu_r, EEPA pull-off force f0 and surface energy dgamma, in coded
// units x_1..x_5 ∈ [−1, 1]. Three targets:
//   repose (deg)           y_1 = 30 + 8 x_2 + 1.5 x_2² + 0.5 x_1
//   compaction energy (J)  y_2 = 5 exp(0.45 x_1 + 0.05 x_2)
//   max cone index (kPa)   y_3 = 800 (1 + 0.2 x_1)(1 + 0.15 x_3 + 0.1 x_4 + 0.1 x_5 + 0.03 x_3²)
// y_1 and y_2 pin x_1 and x_2; y_3 then pins only the combination 0.15 x_3 + 0.1 x_4 + 0.1 x_5
// (+ the small curvature), so x_3, x_4, x_5 are not identifiable from these three targets, while
// fixing x_4 and x_5 makes x_3 identifiable. The model is smooth but not quadratic (the
// exponential and the product), so a quadratic response surface fits it closely, not exactly.
//
// An optional fourth target (with_fourth_target) adds what a second test could measure:
//   y_4 = 10 (1 + 0.3 x_4 − 0.2 x_5)  (e.g. a pull-off-sensitive tensile test)
#ifndef SOILBIN_CALIB_SYNTHETIC_MODEL_H_
#define SOILBIN_CALIB_SYNTHETIC_MODEL_H_

#include <Eigen/Core>
#include <vector>

#include "soilbin/calib/problem.h"
#include "soilbin/calib/response_model.h"

namespace soilbin::calib {

// y(x) at coded x (5 values); 3 or 4 responses.
std::vector<double> SyntheticResponses(const std::vector<double>& coded, bool with_fourth_target);

// The calibration problem with the article's parameters (mapping: none) and targets equal to
// SyntheticResponses(truth_coded); tolerance 0.02, no sd.
CalibrationProblem SyntheticProblem(const std::vector<double>& truth_coded,
                                    bool with_fourth_target = false);

// The model on full natural parameter vectors (the problem's parameters), as the methods call it.
class SyntheticModel : public ResponseModel {
 public:
  SyntheticModel(CalibrationProblem problem, bool with_fourth_target)
      : problem_(std::move(problem)), fourth_(with_fourth_target) {}
  Result<std::vector<std::vector<double>>> EvaluateBatch(
      const std::vector<std::vector<double>>& points) override;
  std::string Describe() const override { return "synthetic analytic model"; }

 private:
  CalibrationProblem problem_;
  bool fourth_;
};

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_SYNTHETIC_MODEL_H_
