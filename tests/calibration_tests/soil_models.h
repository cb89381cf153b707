// Soil models for the calibration virtual-test tests, built in code: the article's Table 1 /
// Table 4 soil (Hertz-Mindlin + EEPA + EPSD rolling resistance) with knobs for the properties the
// tests vary.
#ifndef SOILBIN_TESTS_CALIBRATION_TESTS_SOIL_MODELS_H_
#define SOILBIN_TESTS_CALIBRATION_TESTS_SOIL_MODELS_H_

#include <cmath>
#include <cstddef>
#include <vector>

#include "soilbin/dem/scenario.h"

namespace soilbin::testing {

struct SoilKnobs {
  double shear_modulus = 5.63e6;   // Table 4.
  double friction = 0.21;          // Soil-soil sliding, Table 4.
  double rolling_friction = 0.41;  // Soil-soil rolling, Table 4.
  double pull_off_force = -0.005;  // EEPA f0 (Table 1; Table 4 quotes its magnitude).
  double surface_energy = 0.43;
  double plasticity = 0.926;  // EEPA contact_plasticity_ratio (Table 1); lower = larger step.
  bool eepa = true;
  double restitution = 0.01;
};

// Mean of y over the samples with x in [x0, x1) (a curve's level over a window); NaN if none.
inline double MeanOver(const std::vector<double>& x, const std::vector<double>& y, double x0,
                       double x1) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] >= x0 && x[i] < x1) {
      sum += y[i];
      ++n;
    }
  }
  return n ? sum / n : NAN;
}

inline dem::Scenario SoilModel(const SoilKnobs& k = {}) {
  dem::Scenario s;
  s.name = "test_soil";
  s.materials = {{"soil", 2177, k.shear_modulus, 0.32}, {"steel", 7800, 1e6, 0.30}};
  dem::PairProperties ss;
  ss.restitution = k.restitution;
  ss.friction = k.friction;
  ss.rolling_friction = k.rolling_friction;
  if (k.rolling_friction > 0) ss.effects.push_back({"rolling_epsd", {}});
  if (k.eepa) {
    ss.effects.push_back({"eepa",
                          {{"constant_pull_off_force", k.pull_off_force},
                           {"surface_energy", k.surface_energy},
                           {"contact_plasticity_ratio", k.plasticity},
                           {"slope_exponent", 1.5},
                           {"tensile_exponent", 1.5},
                           {"tangential_stiffness_multiplier", 0.66667}}});
  }
  dem::PairProperties st;
  st.restitution = 0.01;
  st.friction = 0.31;
  st.rolling_friction = 0.13;
  st.effects.push_back({"rolling_epsd", {}});
  dem::PairProperties tt;
  tt.restitution = 0.5;
  tt.friction = 0.3;
  s.pairs = {{"soil", "soil", ss}, {"soil", "steel", st}, {"steel", "steel", tt}};
  return s;
}

}  // namespace soilbin::testing

#endif  // SOILBIN_TESTS_CALIBRATION_TESTS_SOIL_MODELS_H_
