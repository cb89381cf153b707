#include "soilbin/dem_scenario/commands.h"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/dem/effect.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem_scenario/scenario_file.h"

namespace soilbin::dem {

using nlohmann::json;

Status RunScenarioCommand(const RunFlags& f) {
  if (f.scenario.empty()) return InvalidArgumentError("run: missing SCENARIO");
  SOILBIN_ASSIGN_OR_RETURN(const Scenario scenario, LoadScenarioFile(f.scenario));
  RunOptions ro;
  if (f.threads) ro.num_threads = *f.threads;
  if (ro.num_threads < -1) return InvalidArgumentError("--threads must be >= 0");
  if (f.output_dir) ro.output_directory = *f.output_dir;
  if (f.restart) ro.restart = *f.restart;
  if (f.steps) ro.steps_override = *f.steps;
  ro.progress = GetVerbosity() != Verbosity::kQuiet;
  SOILBIN_ASSIGN_OR_RETURN(const RunSummary sum, RunScenario(scenario, ro));
  LogInfo("{}: {}", scenario.name, sum.ToString());
  if (!f.summary_json) return Status::Ok();
  json j = {{"scenario", scenario.name},
            {"scenario_hash", fmt::format("{:016x}", sum.scenario_hash)},
            {"steps", sum.steps},
            {"particles", sum.particles},
            {"time_step_s", sum.time_step},
            {"rayleigh_time_step_s", sum.rayleigh_time_step},
            {"stable_time_step_s", sum.stable_time_step},
            {"loop_seconds", sum.wall_seconds},
            {"particle_steps_per_second", sum.particle_steps_per_second},
            {"bytes_per_particle", sum.bytes_per_particle},
            {"neighbor_rebuilds", sum.stats.neighbor_rebuilds},
            {"resorts", sum.stats.resorts},
            {"neighbor_pairs", sum.stats.neighbor_pairs},
            {"touching_pairs", sum.stats.touching_pairs},
            {"energy_balance_error", sum.energy_balance_error},
            {"version", VersionString()}};
  json outs = json::array();
  for (const auto& p : sum.outputs) outs.push_back(p.string());
  j["outputs"] = outs;
  return WriteFileAtomically(*f.summary_json, j.dump(2) + "\n");
}

Status ValidateScenarioCommand(const std::string& file) {
  if (file.empty()) return InvalidArgumentError("validate: missing SCENARIO");
  SOILBIN_ASSIGN_OR_RETURN(const Scenario scenario, LoadScenarioFile(file));
  SOILBIN_ASSIGN_OR_RETURN(const auto sim, BuildSimulation(scenario));
  LogInfo("{}: valid; {} particles, {} geometries, dt {:.4g} s ({:.0f}% of Rayleigh {:.4g} s)",
          scenario.name, sim->particles().size(), sim->geometries().size(), sim->time_step(),
          100 * sim->time_step() / sim->rayleigh_time_step(), sim->rayleigh_time_step());
  return Status::Ok();
}

Status HashScenarioCommand(const std::string& file) {
  if (file.empty()) return InvalidArgumentError("hash: missing SCENARIO");
  SOILBIN_ASSIGN_OR_RETURN(const Scenario scenario, LoadScenarioFile(file));
  std::cout << fmt::format("{:016x}\n", scenario.Hash());
  return Status::Ok();
}

Status ListEffectsCommand(const EffectsFlags& f) {
  json all = json::array();
  for (const auto& e : EffectCatalogue::Get().effects()) {
    const EffectInfo& info = e->info();
    std::cout << fmt::format("{}  ({}; stage {})\n  {}\n  reference: {}\n  strength: {}\n",
                             info.name, info.title, ToString(info.stage), info.description,
                             info.reference,
                             info.strength_parameter.empty() ? "-" : info.strength_parameter);
    json params = json::array();
    for (const auto& p : info.parameters) {
      std::cout << fmt::format("    {:<32} [{}] {:g} .. {:g}, default {:g}: {}\n", p.name, p.unit,
                               p.min_value, p.max_value, p.default_value, p.description);
      params.push_back({{"name", p.name},
                        {"unit", p.unit},
                        {"min", p.min_value},
                        {"max", p.max_value},
                        {"default", p.default_value},
                        {"description", p.description}});
    }
    json exponents = json::object();
    for (const auto& [name, k] : info.size_exponents) {
      std::cout << fmt::format("    coarse graining: {} x s^{:g}\n", name, k);
      exponents[name] = k;
    }
    all.push_back({{"name", info.name},
                   {"title", info.title},
                   {"stage", ToString(info.stage)},
                   {"description", info.description},
                   {"reference", info.reference},
                   {"strength_parameter", info.strength_parameter},
                   {"state_size", info.state_size},
                   {"size_exponents", exponents},
                   {"parameters", params}});
  }
  if (!f.json) return Status::Ok();
  return WriteFileAtomically(*f.json, all.dump(2) + "\n");
}

Status WriteShankCommand(const ShankFlags& f) {
  if (f.output.empty()) return InvalidArgumentError("shank: --output FILE.stl is required");
  ShankParameters p;
  p.rake_angle_deg = f.rake_deg;
  p.thickness = f.thickness;
  p.fore_aft_width = f.fore_aft_width;
  p.length = f.length;
  const auto parts = Split(f.tip, ',');
  if (parts.size() != 3) return InvalidArgumentError("--tip takes X,Y,Z");
  for (int k = 0; k < 3; ++k) {
    const auto v = ParseDouble(parts[k]);
    if (!v) return InvalidArgumentError("--tip takes three numbers");
    p.tip[k] = *v;
  }
  std::string error;
  if (!p.IsValid(&error)) return InvalidArgumentError("shank: " + error);
  SOILBIN_RETURN_IF_ERROR(WriteStlAscii(f.output, GenerateShank(p), "shank"));
  LogInfo("wrote {} (12 triangles)", f.output);
  return Status::Ok();
}

}  // namespace soilbin::dem
