#include "soilbin/calib/problem.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "soilbin/core/file_util.h"

namespace soilbin::calib {

const char* ToString(MappingKind kind) {
  switch (kind) {
    case MappingKind::kNone:
      return "none";
    case MappingKind::kMaterialShearModulus:
      return "material_shear_modulus";
    case MappingKind::kPairFriction:
      return "pair_friction";
    case MappingKind::kPairRollingFriction:
      return "pair_rolling_friction";
    case MappingKind::kPairEffect:
      return "pair_effect";
  }
  return "none";
}

Result<MappingKind> MappingKindFromString(std::string_view s) {
  for (MappingKind k :
       {MappingKind::kNone, MappingKind::kMaterialShearModulus, MappingKind::kPairFriction,
        MappingKind::kPairRollingFriction, MappingKind::kPairEffect})
    if (s == ToString(k)) return k;
  return InvalidArgumentError(fmt::format(
      "unknown mapping kind '{}' (expected none, material_shear_modulus, pair_friction, "
      "pair_rolling_friction or pair_effect)",
      s));
}

Status CalibrationProblem::Validate() const {
  if (parameters.empty()) return InvalidArgumentError("calibration: no parameters");
  if (targets.empty()) return InvalidArgumentError("calibration: no targets");
  std::set<std::string> names;
  for (const Parameter& p : parameters) {
    if (p.name.empty()) return InvalidArgumentError("calibration: a parameter has no name");
    if (!names.insert(p.name).second)
      return InvalidArgumentError(fmt::format("calibration: parameter '{}' given twice", p.name));
    if (!std::isfinite(p.low) || !std::isfinite(p.high) || !(p.low < p.high))
      return InvalidArgumentError(
          fmt::format("calibration: parameter '{}': range [{}, {}] must be finite with low < high",
                      p.name, p.low, p.high));
    if (p.fixed && !std::isfinite(p.fixed_value))
      return InvalidArgumentError(fmt::format("calibration: parameter '{}': fixed value", p.name));
    if (p.mapping.kind == MappingKind::kMaterialShearModulus && p.mapping.material.empty())
      return InvalidArgumentError(
          fmt::format("calibration: parameter '{}': maps_to needs a material", p.name));
    if ((p.mapping.kind == MappingKind::kPairFriction ||
         p.mapping.kind == MappingKind::kPairRollingFriction ||
         p.mapping.kind == MappingKind::kPairEffect) &&
        (p.mapping.pair_a.empty() || p.mapping.pair_b.empty()))
      return InvalidArgumentError(
          fmt::format("calibration: parameter '{}': maps_to needs a pair", p.name));
    if (p.mapping.kind == MappingKind::kPairEffect &&
        (p.mapping.effect.empty() || p.mapping.effect_name.empty()))
      return InvalidArgumentError(fmt::format(
          "calibration: parameter '{}': maps_to needs an effect and its parameter", p.name));
  }
  names.clear();
  for (const Target& t : targets) {
    if (t.name.empty()) return InvalidArgumentError("calibration: a target has no name");
    if (!names.insert(t.name).second)
      return InvalidArgumentError(fmt::format("calibration: target '{}' given twice", t.name));
    if (!std::isfinite(t.measured) || t.measured == 0.0)
      return InvalidArgumentError(fmt::format(
          "calibration: target '{}': measured value must be finite and non-zero (relative "
          "errors divide by it)",
          t.name));
    if (!(t.sd >= 0.0))
      return InvalidArgumentError(fmt::format("calibration: target '{}': sd < 0", t.name));
  }
  if (!(tolerance > 0.0 && tolerance <= 1.0))
    return InvalidArgumentError("calibration: tolerance must be in (0, 1]");
  if (num_free() == 0) return InvalidArgumentError("calibration: every parameter is fixed");
  return Status::Ok();
}

std::vector<int> CalibrationProblem::FreeIndices() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(parameters.size()); ++i)
    if (!parameters[i].fixed) out.push_back(i);
  return out;
}

std::vector<stats::Factor> CalibrationProblem::FreeFactors() const {
  std::vector<stats::Factor> out;
  for (int i : FreeIndices()) out.push_back(parameters[i].AsFactor());
  return out;
}

std::vector<double> CalibrationProblem::FullFromCoded(const std::vector<double>& free_coded) const {
  const std::vector<int> free = FreeIndices();
  SOILBIN_CHECK(free_coded.size() == free.size());
  std::vector<double> full(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i)
    full[i] = parameters[i].fixed ? parameters[i].fixed_value : parameters[i].AsFactor().centre();
  for (std::size_t j = 0; j < free.size(); ++j)
    full[free[j]] = parameters[free[j]].AsFactor().ToNatural(free_coded[j]);
  return full;
}

std::vector<double> CalibrationProblem::FreeCodedFromFull(const std::vector<double>& full) const {
  SOILBIN_CHECK(full.size() == parameters.size());
  std::vector<double> out;
  for (int i : FreeIndices()) out.push_back(parameters[i].AsFactor().ToCoded(full[i]));
  return out;
}

double CalibrationProblem::TargetScale(int i) const {
  const Target& t = targets[i];
  return t.sd > 0.0 ? t.sd : tolerance * std::abs(t.measured);
}

std::vector<double> CalibrationProblem::RelativeErrorsPct(
    const std::vector<double>& responses) const {
  SOILBIN_CHECK(responses.size() == targets.size());
  std::vector<double> out;
  for (std::size_t i = 0; i < targets.size(); ++i)
    out.push_back((responses[i] - targets[i].measured) / targets[i].measured * 100.0);
  return out;
}

std::vector<double> CalibrationProblem::ScaledResiduals(
    const std::vector<double>& responses) const {
  SOILBIN_CHECK(responses.size() == targets.size());
  std::vector<double> out;
  for (std::size_t i = 0; i < targets.size(); ++i)
    out.push_back((responses[i] - targets[i].measured) / TargetScale(static_cast<int>(i)));
  return out;
}

double CalibrationProblem::MaxAbsRelativeErrorPct(const std::vector<double>& responses) const {
  double m = 0.0;
  for (double re : RelativeErrorsPct(responses)) m = std::max(m, std::abs(re));
  return m;
}

int CalibrationProblem::IndexOfParameter(std::string_view name) const {
  for (int i = 0; i < static_cast<int>(parameters.size()); ++i)
    if (parameters[i].name == name) return i;
  return -1;
}

namespace {

bool SamePair(const std::string& a, const std::string& b, const ParameterMapping& m) {
  return (a == m.pair_a && b == m.pair_b) || (a == m.pair_b && b == m.pair_a);
}

Status ApplyOne(const Parameter& p, double value, dem::Scenario* s) {
  const ParameterMapping& m = p.mapping;
  const double v = m.scale * value;
  switch (m.kind) {
    case MappingKind::kNone:
      return Status::Ok();
    case MappingKind::kMaterialShearModulus:
      for (dem::Material& mat : s->materials)
        if (mat.name == m.material) {
          mat.shear_modulus = v;
          return Status::Ok();
        }
      return NotFoundError(fmt::format("parameter '{}': scenario '{}' has no material '{}'", p.name,
                                       s->name, m.material));
    case MappingKind::kPairFriction:
    case MappingKind::kPairRollingFriction:
    case MappingKind::kPairEffect:
      for (dem::Scenario::Pair& pair : s->pairs) {
        if (!SamePair(pair.a, pair.b, m)) continue;
        if (m.kind == MappingKind::kPairFriction) {
          pair.properties.friction = v;
          return Status::Ok();
        }
        if (m.kind == MappingKind::kPairRollingFriction) {
          pair.properties.rolling_friction = v;
          return Status::Ok();
        }
        for (dem::EffectSetting& e : pair.properties.effects) {
          if (e.name != m.effect) continue;
          for (auto& [key, given] : e.given)
            if (key == m.effect_name) {
              given = v;
              return Status::Ok();
            }
          e.given.emplace_back(m.effect_name, v);
          return Status::Ok();
        }
        return NotFoundError(fmt::format(
            "parameter '{}': pair [{}, {}] of scenario '{}' has no effect '{}' (enable it in the "
            "soil model)",
            p.name, m.pair_a, m.pair_b, s->name, m.effect));
      }
      return NotFoundError(fmt::format("parameter '{}': scenario '{}' has no pair [{}, {}]", p.name,
                                       s->name, m.pair_a, m.pair_b));
  }
  return Status::Ok();
}

}  // namespace

Status ApplyParameters(const std::vector<Parameter>& parameters, const std::vector<double>& values,
                       dem::Scenario* scenario) {
  if (parameters.size() != values.size())
    return InvalidArgumentError(fmt::format("ApplyParameters: {} parameters but {} values",
                                            parameters.size(), values.size()));
  for (std::size_t i = 0; i < parameters.size(); ++i)
    SOILBIN_RETURN_IF_ERROR(ApplyOne(parameters[i], values[i], scenario));
  return Status::Ok();
}

namespace {

bool YamlPairIs(const YAML::Node& pair, const ParameterMapping& m) {
  const YAML::Node mats = pair["materials"];
  if (!mats || !mats.IsSequence() || mats.size() != 2) return false;
  return SamePair(mats[0].as<std::string>(), mats[1].as<std::string>(), m);
}

Status ApplyYaml(const Parameter& p, double value, YAML::Node root,
                 const std::filesystem::path& file) {
  const ParameterMapping& m = p.mapping;
  const double v = m.scale * value;
  if (m.kind == MappingKind::kNone) return Status::Ok();
  if (m.kind == MappingKind::kMaterialShearModulus) {
    YAML::Node mats = root["materials"];
    if (mats && mats.IsSequence())
      for (YAML::Node mat : mats)
        if (mat["name"] && mat["name"].as<std::string>() == m.material) {
          mat["shear_modulus"] = v;
          return Status::Ok();
        }
    return NotFoundError(
        fmt::format("{}: parameter '{}': no material '{}'", file.string(), p.name, m.material));
  }
  YAML::Node pairs = root["pairs"];
  if (pairs && pairs.IsSequence())
    for (YAML::Node pair : pairs) {
      if (!YamlPairIs(pair, m)) continue;
      if (m.kind == MappingKind::kPairFriction) {
        pair["friction"] = v;
        return Status::Ok();
      }
      if (m.kind == MappingKind::kPairRollingFriction) {
        pair["rolling_friction"] = v;
        return Status::Ok();
      }
      YAML::Node effects = pair["effects"];
      if (effects && effects.IsSequence())
        for (YAML::Node e : effects)
          if (e["name"] && e["name"].as<std::string>() == m.effect) {
            e["parameters"][m.effect_name] = v;
            return Status::Ok();
          }
      return NotFoundError(fmt::format("{}: parameter '{}': pair [{}, {}] has no effect '{}'",
                                       file.string(), p.name, m.pair_a, m.pair_b, m.effect));
    }
  return NotFoundError(fmt::format("{}: parameter '{}': no pair [{}, {}]", file.string(), p.name,
                                   m.pair_a, m.pair_b));
}

}  // namespace

Result<std::string> WriteParametersIntoScenarioYaml(const std::filesystem::path& base_scenario,
                                                    const std::vector<Parameter>& parameters,
                                                    const std::vector<double>& values,
                                                    const std::string& header) {
  if (parameters.size() != values.size())
    return InvalidArgumentError("WriteParametersIntoScenarioYaml: size mismatch");
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(base_scenario));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return ParseError(fmt::format("{}:{}:{}: {}", base_scenario.string(), e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  }
  for (std::size_t i = 0; i < parameters.size(); ++i)
    SOILBIN_RETURN_IF_ERROR(ApplyYaml(parameters[i], values[i], root, base_scenario));
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << root;
  std::ostringstream os;
  std::istringstream hs(header);
  for (std::string line; std::getline(hs, line);) os << "# " << line << "\n";
  os << out.c_str() << "\n";
  return os.str();
}

}  // namespace soilbin::calib
