#include "soilbin/calib/calibration_file.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "schemas/calibration_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/io/config_file.h"

namespace soilbin::calib {
using nlohmann::json;

Result<CalibrationFile> LoadCalibrationFile(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseCalibrationYaml(text, path);
}

Result<CalibrationFile> ParseCalibrationYaml(const std::string& yaml,
                                             const std::filesystem::path& source) {
  const std::string file = source.string();
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/calibration.schema.json";
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::LoadConfig(yaml, file, CalibrationSchemaText(), validate));
  const json& j = doc.root;

  CalibrationFile c;
  c.source = source;
  c.name = j.at("name").get<std::string>();
  const std::filesystem::path base = source.parent_path();
  if (j.contains("soil_model")) {
    std::filesystem::path p = j["soil_model"].get<std::string>();
    c.soil_model = p.is_absolute() ? p : base / p;
  }
  if (j.contains("tolerance")) c.problem.tolerance = j["tolerance"].get<double>();
  if (j.contains("max_parallel")) c.max_parallel = j["max_parallel"].get<int>();
  for (std::size_t i = 0; i < j["parameters"].size(); ++i) {
    const json& pj = j["parameters"][i];
    Parameter p;
    p.name = pj.at("name").get<std::string>();
    p.unit = pj.value("unit", "");
    p.low = pj.at("low").get<double>();
    p.high = pj.at("high").get<double>();
    if (pj.contains("fixed")) {
      p.fixed = true;
      p.fixed_value = pj["fixed"].get<double>();
    }
    if (pj.contains("maps_to")) {
      const json& mj = pj["maps_to"];
      auto kind = MappingKindFromString(mj.at("kind").get<std::string>());
      if (!kind.ok())
        return ParseError(
            doc.Message(fmt::format("/parameters/{}/maps_to/kind", i), kind.status().message()));
      p.mapping.kind = *kind;
      p.mapping.material = mj.value("material", "");
      if (mj.contains("pair")) {
        p.mapping.pair_a = mj["pair"][0].get<std::string>();
        p.mapping.pair_b = mj["pair"][1].get<std::string>();
      }
      p.mapping.effect = mj.value("effect", "");
      p.mapping.effect_name = mj.value("parameter", "");
      p.mapping.scale = mj.value("scale", 1.0);
    }
    c.problem.parameters.push_back(p);
  }
  for (const json& tj : j["targets"]) {
    Target t;
    t.name = tj.at("name").get<std::string>();
    t.unit = tj.value("unit", "");
    t.test = tj.value("test", "");
    t.measured = tj.at("measured").get<double>();
    t.sd = tj.value("sd", 0.0);
    c.problem.targets.push_back(t);
  }
  if (j.contains("tests"))
    for (const json& tj : j["tests"]) {
      VirtualTestSpec t;
      t.name = tj.at("name").get<std::string>();
      if (tj.contains("options"))
        for (const auto& [key, value] : tj["options"].items())
          t.options.emplace_back(key, value.get<double>());
      c.tests.push_back(t);
    }
  if (Status st = c.problem.Validate(); !st.ok())
    return InvalidArgumentError(fmt::format("{}: {}", file, st.message()));
  for (const Target& t : c.problem.targets) {
    if (t.test.empty() || c.tests.empty()) continue;
    bool found = false;
    for (const auto& vt : c.tests) found = found || vt.name == t.test;
    if (!found)
      return InvalidArgumentError(fmt::format(
          "{}: target '{}' names test '{}', which 'tests' does not list", file, t.name, t.test));
  }

  const std::vector<stats::Factor> factors = c.problem.FreeFactors();
  stats::DesignOptions d = DefaultCalibrationDesign(factors);
  if (j.contains("design")) {
    const json& dj = j["design"];
    if (dj.contains("kind")) {
      SOILBIN_ASSIGN_OR_RETURN(d.kind, stats::DesignKindFromString(dj["kind"].get<std::string>()));
      if (d.kind != stats::DesignKind::kCentralComposite) d.generators.clear();
      if (d.kind == stats::DesignKind::kFullFactorial) d.levels = 3;
    }
    if (dj.contains("axial")) {
      SOILBIN_ASSIGN_OR_RETURN(d.axial,
                               stats::AxialDistanceFromString(dj["axial"].get<std::string>()));
    }
    if (dj.contains("centre_points")) d.centre_points = dj["centre_points"].get<int>();
    if (dj.contains("runs")) d.runs = dj["runs"].get<int>();
    if (dj.contains("levels")) d.levels = dj["levels"].get<int>();
    if (dj.contains("seed")) d.seed = dj["seed"].get<std::uint64_t>();
    if (dj.contains("generators")) {
      d.generators.clear();
      for (const json& g : dj["generators"]) {
        auto gen = stats::ParseGenerator(g.get<std::string>(), static_cast<int>(factors.size()));
        if (!gen.ok()) return ParseError(doc.Message("/design/generators", gen.status().message()));
        d.generators.push_back(*gen);
      }
    }
    if (dj.contains("model")) {
      SOILBIN_ASSIGN_OR_RETURN(c.design.fit.order,
                               stats::ModelOrderFromString(dj["model"].get<std::string>()));
    }
    if (dj.contains("window")) c.design.window = dj["window"].get<double>();
  }
  // A design given in the file must be valid; the default one is checked only when the design
  // method runs (GenerateDesign), so that e.g. a one-parameter sequential calibration, for which
  // no central composite design exists, is not refused.
  std::string error;
  if (j.contains("design") && !d.IsValid(&error))
    return InvalidArgumentError(fmt::format("{}: design: {}", file, error));
  c.design.design = d;
  if (j.contains("sequential")) {
    const json& sj = j["sequential"];
    SequentialOptions& o = c.sequential;
    o.initial_runs = sj.value("initial_runs", o.initial_runs);
    o.max_runs = sj.value("max_runs", o.max_runs);
    o.batch_size = sj.value("batch_size", o.batch_size);
    o.regularisation = sj.value("regularisation", o.regularisation);
    o.min_distance = sj.value("min_distance", o.min_distance);
    o.starts = sj.value("starts", o.starts);
    o.seed = sj.value("seed", o.seed);
    if (!o.IsValid(&error))
      return InvalidArgumentError(fmt::format("{}: sequential: {}", file, error));
  }
  return c;
}

const std::string& CalibrationSchemaText() {
  static const std::string kText(schemas::kCalibrationSchema);
  return kText;
}

}  // namespace soilbin::calib
