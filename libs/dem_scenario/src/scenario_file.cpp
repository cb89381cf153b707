#include "soilbin/dem_scenario/scenario_file.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "schemas/dem_scenario_schema.h"
#include "soilbin/core/check.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem/effect.h"
#include "soilbin/io/config_file.h"

namespace soilbin::dem {
namespace {

using nlohmann::json;

Eigen::Vector3d Vec(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

Result<Scenario> ParseScenarioYaml(std::string_view yaml, const std::filesystem::path& source) {
  const std::string name = source.string();
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/dem_scenario.schema.json";
  validate.code = StatusCode::kInvalidArgument;  // soilbin-dem exits 2 on a schema violation.
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::LoadConfig(yaml, name, ScenarioSchemaText(), validate));
  const json& j = doc.root;
  Scenario s;
  s.source = source;
  s.name = j.value("name", source.stem().string());
  s.seed = j.value("seed", 1ull);
  s.duration = j.value("duration", 0.0);
  s.steps = j.value("steps", 0ll);
  SimulationOptions& o = s.options;
  o.time_step = j.value("time_step", 0.0);
  o.rayleigh_fraction = j.value("rayleigh_fraction", o.rayleigh_fraction);
  o.max_rayleigh_fraction = j.value("max_rayleigh_fraction", o.max_rayleigh_fraction);
  o.dashpot_overlap = j.value("dashpot_overlap", o.dashpot_overlap);
  o.dashpot_speed = j.value("dashpot_speed", o.dashpot_speed);
  if (j.contains("gravity")) o.gravity = Vec(j["gravity"]);
  o.skin = j.value("skin", 0.0);
  o.sort_interval = j.value("sort_interval", o.sort_interval);
  o.damping = j.value("damping", std::string("edem")) == "exact" ? DampingCalibration::kExact
                                                                 : DampingCalibration::kEdem;
  o.num_threads = j.value("threads", 0);
  o.track_energy = j.value("track_energy", true);
  if (j.contains("precision")) {
    SOILBIN_ASSIGN_OR_RETURN(o.precision, PrecisionFromString(j["precision"].get<std::string>()));
  }
  o.max_speed = j.value("max_speed", o.max_speed);
  if (j.contains("domain")) {
    o.domain_min = Vec(j["domain"]["min"]);
    o.domain_max = Vec(j["domain"]["max"]);
  }
  for (const auto& m : j["materials"]) {
    s.materials.push_back({m["name"], m["density"], m["shear_modulus"], m["poisson_ratio"]});
  }
  for (const auto& p : j["pairs"]) {
    Scenario::Pair pair;
    pair.a = p["materials"][0];
    pair.b = p["materials"][1];
    pair.properties.restitution = p["restitution"];
    pair.properties.friction = p["friction"];
    pair.properties.rolling_friction = p.value("rolling_friction", 0.0);
    for (const auto& e : p.value("effects", json::array())) {
      EffectSetting es;
      es.name = e["name"];
      const json params = e.value("parameters", json::object());
      for (auto it = params.begin(); it != params.end(); ++it) {
        es.given.emplace_back(it.key(), it.value().get<double>());
      }
      pair.properties.effects.push_back(std::move(es));
    }
    s.pairs.push_back(std::move(pair));
  }
  int k = 0;
  for (const auto& p : j["particles"]) {
    ParticleSourceSpec src;
    const std::string where = fmt::format("{}: particles[{}]", name, k++);
    if (p.size() != 1) {
      return InvalidArgumentError(where +
                                  ": give exactly one of lattice, liggghts_dump, checkpoint");
    }
    if (p.contains("lattice")) {
      const json& l = p["lattice"];
      src.kind = ParticleSourceSpec::Kind::kLattice;
      src.min = Vec(l["min"]);
      src.max = Vec(l["max"]);
      src.count = l.value("count", 0);
      src.material = l["material"];
      src.jitter = l.value("jitter", src.jitter);
      if (l.contains("velocity")) src.velocity = Vec(l["velocity"]);
      const json& d = l["diameter"];
      SOILBIN_ASSIGN_OR_RETURN(src.diameter.distribution,
                               SizeDistributionFromString(d["distribution"].get<std::string>()));
      src.diameter.value = d.value("value", src.diameter.value);
      src.diameter.min = d.value("min", src.diameter.min);
      src.diameter.max = d.value("max", src.diameter.max);
      src.diameter.mean = d.value("mean", src.diameter.mean);
      src.diameter.sd = d.value("sd", src.diameter.sd);
      if (src.diameter.distribution != SizeDistribution::kFixed &&
          !(src.diameter.max >= src.diameter.min)) {
        return InvalidArgumentError(where + ": diameter max < min");
      }
    } else if (p.contains("liggghts_dump")) {
      src.kind = ParticleSourceSpec::Kind::kLiggghtsDump;
      src.file = p["liggghts_dump"]["file"].get<std::string>();
      src.material = p["liggghts_dump"]["material"];
    } else {
      src.kind = ParticleSourceSpec::Kind::kCheckpoint;
      src.file = p["checkpoint"]["file"].get<std::string>();
    }
    s.particles.push_back(std::move(src));
  }
  k = 0;
  for (const auto& g : j.value("geometry", json::array())) {
    GeometrySpec gs;
    const std::string where = fmt::format("{}: geometry[{}]", name, k++);
    gs.name = g["name"];
    gs.material = g["material"];
    int kinds = 0;
    if (g.contains("plane")) {
      ++kinds;
      gs.kind = GeometrySpec::Kind::kPlane;
      gs.point = Vec(g["plane"]["point"]);
      gs.normal = Vec(g["plane"]["normal"]);
    }
    if (g.contains("box")) {
      ++kinds;
      gs.kind = GeometrySpec::Kind::kBox;
      gs.box_min = Vec(g["box"]["min"]);
      gs.box_max = Vec(g["box"]["max"]);
      gs.open_top = g["box"].value("open_top", true);
    }
    if (g.contains("stl")) {
      ++kinds;
      gs.kind = GeometrySpec::Kind::kStl;
      gs.stl = g["stl"]["file"].get<std::string>();
      gs.scale = g["stl"].value("scale", 1.0);
      if (g["stl"].contains("offset")) gs.offset = Vec(g["stl"]["offset"]);
    }
    if (g.contains("shank")) {
      ++kinds;
      gs.kind = GeometrySpec::Kind::kShank;
      const json& sh = g["shank"];
      gs.shank.rake_angle_deg = sh.value("rake_angle_deg", gs.shank.rake_angle_deg);
      gs.shank.thickness = sh.value("thickness", gs.shank.thickness);
      gs.shank.fore_aft_width = sh.value("fore_aft_width", gs.shank.fore_aft_width);
      gs.shank.length = sh.value("length", gs.shank.length);
      if (sh.contains("tip")) gs.shank.tip = Vec(sh["tip"]);
    }
    if (kinds != 1)
      return InvalidArgumentError(where + ": give exactly one of plane, box, stl, shank");
    if (g.contains("write_stl")) {
      gs.write_stl = g["write_stl"].get<std::string>();  // Relative: to the output directory.
    }
    if (g.contains("motion")) {
      const json& m = g["motion"];
      if (m.contains("velocity")) {
        gs.motion_times = {0.0};
        gs.motion_velocities = {Vec(m["velocity"])};
      }
      if (m.contains("profile")) {
        gs.motion_times.clear();
        gs.motion_velocities.clear();
        for (const auto& kn : m["profile"]) {
          gs.motion_times.push_back(kn[0]);
          gs.motion_velocities.emplace_back(kn[1], kn[2], kn[3]);
        }
      }
    }
    if (g.contains("reference_point")) gs.reference_point = Vec(g["reference_point"]);
    gs.carve_distance = g.value("carve_distance", 0.0);
    s.geometry.push_back(std::move(gs));
  }
  if (j.contains("output")) {
    const json& out = j["output"];
    s.output.directory = out.value("directory", std::string("dem_out"));
    s.output.energy_interval = out.value("energy_interval", 0ll);
    s.output.force_interval = out.value("force_interval", 0ll);
    s.output.vtk_interval = out.value("vtk_interval", 0ll);
    s.output.vtk = out.value("vtk", true);
    if (out.contains("checkpoint")) s.output.checkpoint = out["checkpoint"].get<std::string>();
  }
  if (s.duration <= 0 && s.steps <= 0) {
    return InvalidArgumentError(name + ": give duration (s) or steps");
  }
  return s;
}

Result<Scenario> LoadScenarioFile(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseScenarioYaml(text, path);
}

const std::string& ScenarioSchemaText() {
  // data_schema/dem_scenario.schema.json leaves the effect names out (a string, its description
  // says which); the loader's copy lists this build's catalogue in its order, so a misspelt
  // effect is reported with its line, column and the names it could be, and an effect needs no
  // line outside its own file (docs/dem-adding-an-effect.md).
  static const std::string kText = [] {
    nlohmann::ordered_json schema = nlohmann::ordered_json::parse(schemas::kDemScenarioSchema);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const auto& e : EffectCatalogue::Get().effects()) names.push_back(e->info().name);
    nlohmann::ordered_json& name = schema["properties"]["pairs"]["items"]["properties"]["effects"]
                                         ["items"]["properties"]["name"];
    SOILBIN_CHECK(name.is_object() && name.value("type", "") == "string");
    name["enum"] = std::move(names);
    return schema.dump(2) + "\n";
  }();
  return kText;
}

}  // namespace soilbin::dem
