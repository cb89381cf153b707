#include "soilbin/calib/synthetic_model.h"

#include <cmath>

namespace soilbin::calib {

std::vector<double> SyntheticResponses(const std::vector<double>& x, bool with_fourth_target) {
  SOILBIN_CHECK(x.size() == 5) << "the synthetic model has 5 parameters";
  std::vector<double> y = {
      30.0 + 8.0 * x[1] + 1.5 * x[1] * x[1] + 0.5 * x[0],
      5.0 * std::exp(0.45 * x[0] + 0.05 * x[1]),
      800.0 * (1.0 + 0.2 * x[0]) *
          (1.0 + 0.15 * x[2] + 0.1 * x[3] + 0.1 * x[4] + 0.03 * x[2] * x[2]),
  };
  if (with_fourth_target) y.push_back(10.0 * (1.0 + 0.3 * x[3] - 0.2 * x[4]));
  return y;
}

CalibrationProblem SyntheticProblem(const std::vector<double>& truth_coded,
                                    bool with_fourth_target) {
  CalibrationProblem p;
  p.parameters = {
      {"shear_modulus", "Pa", 1e6, 1e7, false, 0.0, {}},
      {"static_friction", "-", 0.10, 0.60, false, 0.0, {}},
      {"rolling_friction", "-", 0.01, 0.60, false, 0.0, {}},
      {"pull_off_force", "N", 0.0, 0.01, false, 0.0, {}},
      {"surface_energy", "J/m2", 0.0, 1.0, false, 0.0, {}},
  };
  const std::vector<double> y = SyntheticResponses(truth_coded, with_fourth_target);
  p.targets = {{"repose_deg", "deg", "repose", y[0], 0.0},
               {"compaction_energy_J", "J", "compression", y[1], 0.0},
               {"max_cone_index_kPa", "kPa", "cone", y[2], 0.0}};
  if (with_fourth_target) p.targets.push_back({"tensile_N", "N", "tensile", y[3], 0.0});
  p.tolerance = 0.02;
  return p;
}

Result<std::vector<std::vector<double>>> SyntheticModel::EvaluateBatch(
    const std::vector<std::vector<double>>& points) {
  std::vector<std::vector<double>> out;
  for (const auto& full : points) {
    if (full.size() != problem_.parameters.size())
      return InvalidArgumentError("synthetic model: wrong number of parameters");
    std::vector<double> coded(full.size());
    for (std::size_t j = 0; j < full.size(); ++j)
      coded[j] = problem_.parameters[j].AsFactor().ToCoded(full[j]);
    out.push_back(SyntheticResponses(coded, fourth_));
  }
  return out;
}

}  // namespace soilbin::calib
