// The article's calibration workflow (Zeng et al. 2026, Section 2.3; Design-Expert):
//  1. a design over the free parameters (default: the face-centred CCD with the half-fraction core
//     E = −ABCD and 2 centre points, 28 runs for 5 parameters; the article's Table 3);
//  2. the model (DEM virtual tests) at every design point, as one batch;
//  3. a response surface per target (quadratic in coded units, stats::FitResponseSurface) with its
//     ANOVA;
//  4. the point whose predicted responses hit the targets: two-sided (target) desirabilities
//       d_i = ((ŷ_i − L_i)/(T_i − L_i))^s for L_i ≤ ŷ_i ≤ T_i,  ((U_i − ŷ_i)/(U_i − T_i))^s above,
//     combined into D = (Π d_i)^{1/m} and maximised (stats::MaximizeDesirability). The limits
//     L_i, U_i default to the smallest and largest response observed in the design (Design-Expert's
//     default), widened to T_i ∓ window·|T_i| when the target lies outside what was observed;
//  5. verification: the model once more at the chosen point, and RE_i = (y_i − T_i)/T_i.
// The two most influential parameters of each target are the two with the largest summed partial
// (type III) sums of squares over the model terms that contain them (the article's Figure 5 axes).
#ifndef SOILBIN_CALIB_DESIGN_CALIBRATION_H_
#define SOILBIN_CALIB_DESIGN_CALIBRATION_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/calib/problem.h"
#include "soilbin/calib/response_model.h"
#include "soilbin/core/status.h"
#include "soilbin/stats/design.h"
#include "soilbin/stats/optimize.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::calib {

struct DesignCalibrationOptions {
  // Design over the free parameters; `factors` is filled from the problem. The default is the
  // article's 28-run CCD when there are 5 free parameters (face-centred, E = −ABCD, 2 centres);
  // other counts get a full-factorial face-centred CCD with 2 centre points.
  std::optional<stats::DesignOptions> design;
  stats::FitOptions fit;  // Quadratic by default.
  stats::OptimizeOptions optimize;
  double desirability_shape = 1.0;  // s of both ramps.
  double window = 0.25;             // Fallback half-width of [L, U] relative to |T|.
  bool verify = true;

  bool IsValid(std::string* error) const;
};

// Default design options for `num_free` parameters (see DesignCalibrationOptions::design).
stats::DesignOptions DefaultCalibrationDesign(const std::vector<stats::Factor>& factors);

struct TargetInfluence {
  std::string target;
  std::vector<double> factor_sum_sq;  // Per free parameter: summed partial SS of its terms.
  int first = 0, second = 1;          // Indices into the free parameters, largest first.
};

struct DesignCalibrationSummary {
  stats::Design design;
  std::vector<std::vector<double>> points;  // Full natural parameter vectors, run order.
  Eigen::MatrixXd responses;                // runs × targets.
  std::vector<stats::ResponseSurface> surfaces;
  std::vector<stats::DesirabilitySpec> desirability;
  std::vector<TargetInfluence> influence;
  stats::OptimizeSummary optimum;
  std::vector<double> chosen;              // Full natural vector at the optimum.
  std::vector<double> predicted;           // ŷ_i there.
  std::vector<double> verified;            // Model responses there (empty without verification).
  std::vector<double> relative_error_pct;  // Of `verified` (or of `predicted` without it).
  int model_runs = 0;                      // Design runs + verification.
  double model_wall_seconds = 0.0;
  double wall_seconds = 0.0;
};

Result<DesignCalibrationSummary> RunDesignCalibration(const CalibrationProblem& problem,
                                                      ResponseModel* model,
                                                      const DesignCalibrationOptions& options);

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_DESIGN_CALIBRATION_H_
