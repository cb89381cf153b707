// A calibration problem: DEM parameters with their search ranges and where each one lands in the
// soil model, and the lab targets (measured value, optional standard deviation) the virtual tests
// must reproduce.
//
// Parameters live in natural units (Pa, -, N, J/m2) on a box [low, high]; the solvers work in coded
// units x = (v − c)/h (stats::Factor, design.h), so every parameter has the same scale whatever its
// unit. A parameter can be fixed (it then keeps `fixed_value` and leaves the search).
//
// Target errors. For target i with measured value T_i and model response y_i:
//   relative error     RE_i = (y_i − T_i) / T_i · 100 %      (the article's Eq. 2)
//   scaled residual    r_i  = (y_i − T_i) / s_i,  s_i = sd_i when given, else tolerance·|T_i|
// so the least-squares calibration minimises Σ r_i² and a residual of 1 is "one uncertainty off".
//
// Mapping onto a dem::Scenario (ApplyParameters): dem_value = scale · value into
//   material_shear_modulus   materials[name == material].shear_modulus
//   pair_friction            pairs[{a, b}].properties.friction
//   pair_rolling_friction    pairs[{a, b}].properties.rolling_friction
//   pair_effect              pairs[{a, b}].properties.effects[name == effect].given[parameter]
//   none                     nothing (analytic models, or a parameter a custom model reads)
// The article's EEPA pull-off force is a magnitude (0 … 0.01 N) while the EEPA effect's
// constant_pull_off_force is negative (attractive); scale −1 maps one onto the other.
#ifndef SOILBIN_CALIB_PROBLEM_H_
#define SOILBIN_CALIB_PROBLEM_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/stats/design.h"

namespace soilbin::calib {

enum class MappingKind {
  kNone,
  kMaterialShearModulus,
  kPairFriction,
  kPairRollingFriction,
  kPairEffect,
};
const char* ToString(MappingKind kind);  // "none", "material_shear_modulus", "pair_friction",
                                         // "pair_rolling_friction", "pair_effect"
Result<MappingKind> MappingKindFromString(std::string_view s);

struct ParameterMapping {
  MappingKind kind = MappingKind::kNone;
  std::string material;             // kMaterialShearModulus.
  std::string pair_a, pair_b;       // Pair kinds (order does not matter).
  std::string effect, effect_name;  // kPairEffect: effect ("eepa") and its parameter name.
  double scale = 1.0;               // dem_value = scale · value.
};

struct Parameter {
  std::string name;  // e.g. "shear_modulus".
  std::string unit;
  double low = 0.0, high = 1.0;
  bool fixed = false;
  double fixed_value = 0.0;  // Natural units; used when fixed.
  ParameterMapping mapping;

  stats::Factor AsFactor() const { return stats::Factor{name, unit, low, high}; }
};

struct Target {
  std::string name;  // e.g. "repose_deg".
  std::string unit;
  std::string test;  // Virtual test that produces it: "repose", "compression", "cone", ...
  double measured = 0.0;
  double sd = 0.0;  // Standard deviation of the measurement; 0 = unknown (use the tolerance).
};

struct CalibrationProblem {
  std::vector<Parameter> parameters;
  std::vector<Target> targets;
  // Relative target tolerance: the scale s_i = tolerance·|T_i| of targets without an sd, and the
  // stopping rule of the sequential calibration (every |RE_i| ≤ 100·tolerance %).
  double tolerance = 0.02;

  Status Validate() const;
  std::vector<int> FreeIndices() const;  // Parameters not fixed, in order.
  int num_free() const { return static_cast<int>(FreeIndices().size()); }
  std::vector<stats::Factor> FreeFactors() const;
  // Full natural parameter vector from the free parameters' coded values (fixed ones filled in).
  std::vector<double> FullFromCoded(const std::vector<double>& free_coded) const;
  std::vector<double> FreeCodedFromFull(const std::vector<double>& full) const;
  // s_i of the header equations.
  double TargetScale(int i) const;
  std::vector<double> RelativeErrorsPct(const std::vector<double>& responses) const;
  std::vector<double> ScaledResiduals(const std::vector<double>& responses) const;
  double MaxAbsRelativeErrorPct(const std::vector<double>& responses) const;
  int IndexOfParameter(std::string_view name) const;  // −1 when absent.
};

// Writes `values` (natural units, one per parameter) into the scenario; errors name the parameter
// and the missing material, pair or effect.
Status ApplyParameters(const std::vector<Parameter>& parameters, const std::vector<double>& values,
                       dem::Scenario* scenario);

// Reads a scenario YAML file, sets the mapped values in it (same rules as ApplyParameters) and
// returns the YAML text with `header` as a leading comment: the calibrated soil-model file that
// DEM scenarios load directly. Comments of the input are not kept.
Result<std::string> WriteParametersIntoScenarioYaml(const std::filesystem::path& base_scenario,
                                                    const std::vector<Parameter>& parameters,
                                                    const std::vector<double>& values,
                                                    const std::string& header);

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_PROBLEM_H_
