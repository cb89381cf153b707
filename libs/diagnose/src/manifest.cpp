#include "soilbin/diagnose/manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "schemas/diagnose_manifest_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/io/config_file.h"

namespace soilbin::diagnose {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Str(const json& j, const char* key) { return j.value(key, std::string()); }

std::vector<std::string> Strs(const json& j, const char* key) {
  return j.contains(key) ? j[key].get<std::vector<std::string>>() : std::vector<std::string>();
}

fs::path Resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return {};
  const fs::path path(p);
  return path.is_absolute() ? path : base / path;
}

Result<io::CsvTable> ReadTable(const fs::path& p) { return io::ReadCsvFile(p); }

}  // namespace

Result<Manifest> ParseManifest(std::string_view text, const fs::path& path) {
  // Keys, types and required keys: data_schema/diagnose_manifest.schema.json. The checks below
  // are those a schema does not express.
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/diagnose_manifest.schema.json";
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::LoadConfig(text, path.string(), schemas::kDiagnoseManifestSchema,
                                          validate, io::ConfigSyntaxForPath(path)));
  const json& j = doc.root;
  const fs::path base = path.parent_path();
  Manifest m;
  m.path = path;
  m.factors = Strs(j, "factors");
  m.outputs = Strs(j, "outputs");
  m.experiment = Resolve(base, Str(j, "experiment"));
  m.baseline = Resolve(base, Str(j, "baseline"));
  m.baseline_scenario = Str(j, "baseline_scenario");
  m.command_template = Str(j, "command_template");
  for (const auto& s : Strs(j, "baseline_seeds")) m.baseline_seeds.push_back(Resolve(base, s));
  if (j.contains("candidates")) {
    for (std::size_t i = 0; i < j["candidates"].size(); ++i) {
      const json& c = j["candidates"][i];
      const std::string where = fmt::format("/candidates/{}", i);
      CandidateSpec spec;
      Candidate& cand = spec.candidate;
      cand.name = Str(c, "name");
      cand.effect = Str(c, "effect");
      if (cand.effect.empty()) cand.effect = cand.name;
      cand.pair = Str(c, "pair");
      cand.parameter = Str(c, "parameter");
      cand.unit = Str(c, "unit");
      cand.description = Str(c, "description");
      cand.baseline_value = c.value("baseline_value", 0.0);
      cand.reference_value = c["reference_value"].get<double>();
      if (cand.reference_value == cand.baseline_value)
        return ParseError(
            doc.Message(where + "/reference_value", "must differ from baseline_value"));
      spec.table = Resolve(base, Str(c, "table"));
      if (c.contains("kind")) {
        SOILBIN_ASSIGN_OR_RETURN(cand.kind, CandidateKindFromString(Str(c, "kind")));
      }
      if (c.contains("value_range")) {
        cand.value_min = c["value_range"][0].get<double>();
        cand.value_max = c["value_range"][1].get<double>();
        if (!(cand.value_min <= cand.value_max))
          return ParseError(doc.Message(where + "/value_range", "must be [min, max], min <= max"));
      }
      spec.scenario = Str(c, "scenario");
      for (const auto& t : Strs(c, "seed_tables")) spec.seed_tables.push_back(Resolve(base, t));
      if (spec.seed_tables.size() > m.baseline_seeds.size())
        return ParseError(doc.Message(
            where + "/seed_tables",
            fmt::format("{} fingerprint seed table(s) but {} baseline seed(s) to pair them with",
                        spec.seed_tables.size(), m.baseline_seeds.size())));
      if (!spec.seed_tables.empty() && spec.table.empty())
        return ParseError(doc.Message(where + "/seed_tables", "needs the seed-1 'table' too"));
      if (c.contains("calibration")) {
        for (const json& ct : c["calibration"]) {
          CalibrationTarget target;
          target.name = Str(ct, "name");
          target.target = ct["target"].get<double>();
          target.tolerance = ct["tolerance"].get<double>();
          target.baseline = ct["baseline"].get<double>();
          target.reference = ct["reference"].get<double>();
          cand.calibration.push_back(target);
        }
      }
      for (const auto& other : m.candidates)
        if (other.candidate.name == cand.name)
          return ParseError(
              doc.Message(where + "/name", "candidate '" + cand.name + "' is given twice"));
      m.candidates.push_back(std::move(spec));
    }
  }
  if (j.contains("confirmation")) {
    const json& c = j["confirmation"];
    ConfirmationSpec spec;
    spec.candidate = Str(c, "candidate");
    spec.value = c["value"].get<double>();
    spec.table = Resolve(base, Str(c, "table"));
    m.confirmation = spec;
  }
  if (j.contains("baseline_resolution")) {
    const json& c = j["baseline_resolution"];
    m.baseline_resolution = Resolve(base, Str(c, "table"));
    m.resolution_label = Str(c, "label");
  }
  for (const auto& s : Strs(j, "lab_preparations")) m.lab_preparations.push_back(Resolve(base, s));
  if (j.contains("not_offered"))
    for (const json& e : j["not_offered"])
      m.not_offered.push_back({Str(e, "effect"), Str(e, "pair")});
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
    if (!spec.seed_tables.empty()) {
      // The mean of the paired differences over the seeds (common random numbers on each bed).
      Grid sum(d.num_outputs(), std::vector<double>(d.num_conditions(), 0.0));
      Grid sum2 = sum;
      std::vector<std::vector<int>> count(d.num_outputs(), std::vector<int>(d.num_conditions(), 0));
      auto add = [&](const Grid& fp, const Grid& base) {
        for (int o = 0; o < d.num_outputs(); ++o)
          for (int k = 0; k < d.num_conditions(); ++k)
            if (std::isfinite(fp[o][k]) && std::isfinite(base[o][k])) {
              const double diff = fp[o][k] - base[o][k];
              sum[o][k] += diff;
              sum2[o][k] += diff * diff;
              ++count[o][k];
            }
      };
      add(c.simulated, d.baseline);
      for (std::size_t j = 0; j < spec.seed_tables.size(); ++j) {
        SOILBIN_ASSIGN_OR_RETURN(io::CsvTable ts, ReadTable(spec.seed_tables[j]));
        SOILBIN_ASSIGN_OR_RETURN(Grid g, AlignSimulation(d, experiment, ts, &d.notes));
        add(g, d.baseline_seeds[j]);
        c.seed_sources.push_back(spec.seed_tables[j].string());
      }
      for (int o = 0; o < d.num_outputs(); ++o)
        for (int k = 0; k < d.num_conditions(); ++k)
          c.simulated[o][k] = count[o][k] > 0 && std::isfinite(d.baseline[o][k])
                                  ? d.baseline[o][k] + sum[o][k] / count[o][k]
                                  : std::numeric_limits<double>::quiet_NaN();
      c.fingerprint_seeds = 1 + static_cast<int>(spec.seed_tables.size());
      // The scatter of one paired difference, relative to the baseline, pooled over the cells.
      double ss = 0.0;
      int dof = 0;
      for (int o = 0; o < d.num_outputs(); ++o)
        for (int k = 0; k < d.num_conditions(); ++k) {
          const int n = count[o][k];
          const double y = d.baseline[o][k];
          if (n < 2 || !std::isfinite(y) || y == 0.0) continue;
          const double mean = sum[o][k] / n;
          ss += std::max(0.0, sum2[o][k] - n * mean * mean) / (y * y);
          dof += n - 1;
        }
      if (dof > 0) c.paired_noise_cv = std::sqrt(ss / dof);
    }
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
  d.not_offered = m.not_offered;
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
