#include "soilbin/diagnose/manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string_view>

#include "soilbin/core/file_util.h"

namespace soilbin::diagnose {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Ctx {
  std::string file;
  Status Error(const std::string& where, const std::string& what) const {
    return ParseError(fmt::format("{}: {}: {}", file, where, what));
  }
};

Result<std::string> String(const Ctx& ctx, const json& j, const std::string& key,
                           const std::string& where, bool required) {
  if (!j.contains(key)) {
    if (required) return ctx.Error(where, "missing required key '" + key + "'");
    return std::string();
  }
  if (!j[key].is_string()) return ctx.Error(where + "/" + key, "expected a string");
  return j[key].get<std::string>();
}

Result<std::vector<std::string>> Strings(const Ctx& ctx, const json& j, const std::string& key,
                                         bool required) {
  std::vector<std::string> out;
  if (!j.contains(key)) {
    if (required) return ctx.Error("/", "missing required key '" + key + "'");
    return out;
  }
  if (!j[key].is_array()) return ctx.Error("/" + key, "expected an array of strings");
  for (std::size_t i = 0; i < j[key].size(); ++i) {
    if (!j[key][i].is_string())
      return ctx.Error(fmt::format("/{}/{}", key, i), "expected a string");
    out.push_back(j[key][i].get<std::string>());
  }
  return out;
}

Result<double> Number(const Ctx& ctx, const json& j, const std::string& key,
                      const std::string& where, std::optional<double> fallback) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    return ctx.Error(where, "missing required key '" + key + "'");
  }
  if (!j[key].is_number()) return ctx.Error(where + "/" + key, "expected a number");
  return j[key].get<double>();
}

fs::path Resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return {};
  const fs::path path(p);
  return path.is_absolute() ? path : base / path;
}

Result<io::CsvTable> ReadTable(const fs::path& p) { return io::ReadCsvFile(p); }

}  // namespace

Result<Manifest> ParseManifest(std::string_view text, const fs::path& path) {
  Ctx ctx{path.string()};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range: a number overflows.
    return ParseError(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  if (!j.is_object()) return ctx.Error("/", "expected a JSON object");
  static const char* kKeys[] = {
      "factors",           "outputs",        "experiment",          "baseline",
      "baseline_scenario", "baseline_seeds", "candidates",          "confirmation",
      "command_template",  "description",    "baseline_resolution", "lab_preparations"};
  for (const auto& [key, value] : j.items())
    if (std::find(std::begin(kKeys), std::end(kKeys), std::string_view(key)) == std::end(kKeys))
      return ctx.Error("/" + key, "unknown key");
  const fs::path base = path.parent_path();
  Manifest m;
  m.path = path;
  SOILBIN_ASSIGN_OR_RETURN(m.factors, Strings(ctx, j, "factors", true));
  SOILBIN_ASSIGN_OR_RETURN(m.outputs, Strings(ctx, j, "outputs", true));
  if (m.factors.empty()) return ctx.Error("/factors", "needs at least one factor");
  if (m.outputs.empty()) return ctx.Error("/outputs", "needs at least one output");
  SOILBIN_ASSIGN_OR_RETURN(std::string experiment, String(ctx, j, "experiment", "/", false));
  m.experiment = Resolve(base, experiment);
  SOILBIN_ASSIGN_OR_RETURN(std::string baseline, String(ctx, j, "baseline", "/", false));
  m.baseline = Resolve(base, baseline);
  SOILBIN_ASSIGN_OR_RETURN(m.baseline_scenario, String(ctx, j, "baseline_scenario", "/", false));
  SOILBIN_ASSIGN_OR_RETURN(m.command_template, String(ctx, j, "command_template", "/", false));
  SOILBIN_ASSIGN_OR_RETURN(std::vector<std::string> seeds,
                           Strings(ctx, j, "baseline_seeds", false));
  for (const auto& s : seeds) m.baseline_seeds.push_back(Resolve(base, s));
  if (j.contains("candidates")) {
    if (!j["candidates"].is_array()) return ctx.Error("/candidates", "expected an array");
    for (std::size_t i = 0; i < j["candidates"].size(); ++i) {
      const json& c = j["candidates"][i];
      const std::string where = fmt::format("/candidates/{}", i);
      if (!c.is_object()) return ctx.Error(where, "expected an object");
      CandidateSpec spec;
      Candidate& cand = spec.candidate;
      SOILBIN_ASSIGN_OR_RETURN(cand.name, String(ctx, c, "name", where, true));
      SOILBIN_ASSIGN_OR_RETURN(cand.effect, String(ctx, c, "effect", where, false));
      if (cand.effect.empty()) cand.effect = cand.name;
      SOILBIN_ASSIGN_OR_RETURN(cand.pair, String(ctx, c, "pair", where, false));
      SOILBIN_ASSIGN_OR_RETURN(cand.parameter, String(ctx, c, "parameter", where, true));
      SOILBIN_ASSIGN_OR_RETURN(cand.unit, String(ctx, c, "unit", where, false));
      SOILBIN_ASSIGN_OR_RETURN(cand.description, String(ctx, c, "description", where, false));
      SOILBIN_ASSIGN_OR_RETURN(cand.baseline_value, Number(ctx, c, "baseline_value", where, 0.0));
      SOILBIN_ASSIGN_OR_RETURN(cand.reference_value,
                               Number(ctx, c, "reference_value", where, std::nullopt));
      if (cand.reference_value == cand.baseline_value)
        return ctx.Error(where, "reference_value must differ from baseline_value");
      SOILBIN_ASSIGN_OR_RETURN(std::string table, String(ctx, c, "table", where, false));
      spec.table = Resolve(base, table);
      SOILBIN_ASSIGN_OR_RETURN(std::string kind, String(ctx, c, "kind", where, false));
      if (!kind.empty()) {
        auto k = CandidateKindFromString(kind);
        if (!k.ok()) return ctx.Error(where + "/kind", std::string(k.status().message()));
        cand.kind = k.value();
      }
      SOILBIN_ASSIGN_OR_RETURN(spec.scenario, String(ctx, c, "scenario", where, false));
      if (c.contains("calibration")) {
        if (!c["calibration"].is_array())
          return ctx.Error(where + "/calibration", "expected an array of calibration tests");
        for (std::size_t t = 0; t < c["calibration"].size(); ++t) {
          const json& ct = c["calibration"][t];
          const std::string tw = fmt::format("{}/calibration/{}", where, t);
          if (!ct.is_object()) return ctx.Error(tw, "expected an object");
          CalibrationTarget target;
          SOILBIN_ASSIGN_OR_RETURN(target.name, String(ctx, ct, "name", tw, true));
          SOILBIN_ASSIGN_OR_RETURN(target.target, Number(ctx, ct, "target", tw, std::nullopt));
          SOILBIN_ASSIGN_OR_RETURN(target.tolerance,
                                   Number(ctx, ct, "tolerance", tw, std::nullopt));
          SOILBIN_ASSIGN_OR_RETURN(target.baseline, Number(ctx, ct, "baseline", tw, std::nullopt));
          SOILBIN_ASSIGN_OR_RETURN(target.reference,
                                   Number(ctx, ct, "reference", tw, std::nullopt));
          if (!(target.tolerance >= 0.0))
            return ctx.Error(tw + "/tolerance", "expected a tolerance ≥ 0");
          cand.calibration.push_back(target);
        }
      }
      for (const auto& other : m.candidates)
        if (other.candidate.name == cand.name)
          return ctx.Error(where + "/name", "candidate '" + cand.name + "' is given twice");
      m.candidates.push_back(std::move(spec));
    }
  }
  if (j.contains("confirmation")) {
    const json& c = j["confirmation"];
    if (!c.is_object()) return ctx.Error("/confirmation", "expected an object");
    ConfirmationSpec spec;
    SOILBIN_ASSIGN_OR_RETURN(spec.candidate, String(ctx, c, "candidate", "/confirmation", true));
    SOILBIN_ASSIGN_OR_RETURN(spec.value, Number(ctx, c, "value", "/confirmation", std::nullopt));
    SOILBIN_ASSIGN_OR_RETURN(std::string table, String(ctx, c, "table", "/confirmation", true));
    spec.table = Resolve(base, table);
    m.confirmation = spec;
  }
  if (j.contains("baseline_resolution")) {
    const json& c = j["baseline_resolution"];
    if (!c.is_object()) return ctx.Error("/baseline_resolution", "expected an object");
    SOILBIN_ASSIGN_OR_RETURN(std::string table,
                             String(ctx, c, "table", "/baseline_resolution", true));
    m.baseline_resolution = Resolve(base, table);
    SOILBIN_ASSIGN_OR_RETURN(m.resolution_label,
                             String(ctx, c, "label", "/baseline_resolution", false));
  }
  SOILBIN_ASSIGN_OR_RETURN(std::vector<std::string> preps,
                           Strings(ctx, j, "lab_preparations", false));
  for (const auto& s : preps) m.lab_preparations.push_back(Resolve(base, s));
  return m;
}

Result<Manifest> ReadManifest(const fs::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseManifest(text, path);
}

Result<Dataset> LoadDataset(const Manifest& m, const io::CsvTable& experiment,
                            const std::vector<std::string>& only) {
  if (m.baseline.empty())
    return InvalidArgumentError(m.path.string() + ": no baseline table ('baseline')");
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable baseline, ReadTable(m.baseline));
  SOILBIN_ASSIGN_OR_RETURN(Dataset d, LoadBaseline(experiment, baseline, m.factors, m.outputs));
  for (const auto& s : m.baseline_seeds) {
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, ReadTable(s));
    SOILBIN_ASSIGN_OR_RETURN(Grid g, AlignSimulation(d, experiment, t, &d.notes));
    d.baseline_seeds.push_back(std::move(g));
    d.seed_sources.push_back(s.string());
  }
  for (const auto& spec : m.candidates) {
    if (!only.empty() && std::find(only.begin(), only.end(), spec.candidate.name) == only.end())
      continue;
    if (spec.table.empty()) {
      d.notes.push_back("candidate '" + spec.candidate.name + "' has no fingerprint table yet");
      continue;
    }
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, ReadTable(spec.table));
    Candidate c = spec.candidate;
    c.source = spec.table.string();
    SOILBIN_ASSIGN_OR_RETURN(c.simulated, AlignSimulation(d, experiment, t, &d.notes));
    d.candidates.push_back(std::move(c));
  }
  for (const auto& name : only)
    if (d.CandidateIndex(name) < 0)
      return InvalidArgumentError(fmt::format(
          "--candidates names '{}', which {} does not list with a table", name, m.path.string()));
  if (m.confirmation && d.CandidateIndex(m.confirmation->candidate) >= 0) {
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, ReadTable(m.confirmation->table));
    Confirmation c;
    c.candidate = m.confirmation->candidate;
    c.value = m.confirmation->value;
    c.source = m.confirmation->table.string();
    SOILBIN_ASSIGN_OR_RETURN(c.simulated, AlignSimulation(d, experiment, t, &d.notes));
    d.confirmation = std::move(c);
  }
  if (!m.baseline_resolution.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, ReadTable(m.baseline_resolution));
    SOILBIN_ASSIGN_OR_RETURN(Grid g, AlignSimulation(d, experiment, t, &d.notes));
    d.baseline_resolution = std::move(g);
    d.resolution_label = m.resolution_label;
  }
  for (const auto& p : m.lab_preparations) {
    // A repeated preparation: the experiment's layout (R_mean), read as a simulation table.
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, ReadTable(p));
    SOILBIN_ASSIGN_OR_RETURN(Grid g, AlignSimulation(d, experiment, t, &d.notes));
    d.lab_preparations.push_back(std::move(g));
  }
  SOILBIN_RETURN_IF_ERROR(d.Validate());
  return d;
}

}  // namespace soilbin::diagnose
