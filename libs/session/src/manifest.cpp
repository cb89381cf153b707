#include "soilbin/session/manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "schemas/session_manifest_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/config_file.h"

namespace soilbin::session {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Typed extraction (after validation, so types are known to be right).

std::string Str(const json& o, const char* key, std::string fallback = "") {
  return o.contains(key) && o[key].is_string() ? o[key].get<std::string>() : fallback;
}
double Num(const json& o, const char* key, double fallback = 0.0) {
  return o.contains(key) && o[key].is_number() ? o[key].get<double>() : fallback;
}
std::optional<double> OptNum(const json& o, const char* key) {
  if (o.contains(key) && o[key].is_number()) return o[key].get<double>();
  return std::nullopt;
}
// The schema has checked that the value is integral; YAML "-1.0" arrives as a double.
int Int(const json& o, const char* key, int fallback) {
  if (!o.contains(key) || !o[key].is_number()) return fallback;
  return static_cast<int>(std::llround(o[key].get<double>()));
}

// The schema has checked the enumeration's names.
template <typename E>
E EnumOr(const json& o, const char* key, E fallback, Result<E> (*from)(std::string_view)) {
  if (!o.contains(key)) return fallback;
  auto r = from(o[key].get<std::string>());
  return r.ok() ? *r : fallback;
}
template <typename E>
E EnumOr(const json& o, const char* key, E fallback, std::optional<E> (*from)(std::string_view)) {
  if (!o.contains(key)) return fallback;
  return from(o[key].get<std::string>()).value_or(fallback);
}

}  // namespace

std::string_view SessionManifestSchemaJson() { return schemas::kSessionManifestSchema; }

const char* ToString(MarkerMethod m) {
  switch (m) {
    case MarkerMethod::kAruco:
      return "aruco";
    case MarkerMethod::kCheckerboard:
      return "checkerboard";
    case MarkerMethod::kScale:
      return "scale";
  }
  return "?";
}
Result<MarkerMethod> MarkerMethodFromString(std::string_view s) {
  for (auto m : {MarkerMethod::kAruco, MarkerMethod::kCheckerboard, MarkerMethod::kScale})
    if (s == ToString(m)) return m;
  return InvalidArgumentError(
      fmt::format("unknown marker method '{}', expected aruco, checkerboard or scale", s));
}

const char* ToString(IssueSeverity s) { return s == IssueSeverity::kError ? "error" : "warning"; }

std::string ManifestIssue::ToString() const {
  return fmt::format("{}: {}: {}{}{}", location, session::ToString(severity), key_path,
                     key_path.empty() ? "" : ": ", message);
}

const ChannelSetting* AcquisitionSettings::Channel(io::ChannelRole role) const {
  for (const auto& c : channels)
    if (c.role == role) return &c;
  return nullptr;
}

bool SessionManifest::RunUsable(std::size_t index) const {
  SOILBIN_CHECK_LT(index, runs.size());
  if (runs[index].exclude) return false;
  for (const auto& issue : issues)
    if (issue.run_index == static_cast<int>(index) && issue.severity == IssueSeverity::kError)
      return false;
  return true;
}

bool SessionManifest::HasErrors() const {
  for (const auto& issue : issues)
    if (issue.severity == IssueSeverity::kError) return true;
  return false;
}

std::vector<Condition> SessionManifest::Conditions() const {
  std::vector<Condition> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!RunUsable(i)) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const Condition& c) {
      return c.speed_mm_s == runs[i].speed_mm_s && c.depth_mm == runs[i].depth_mm;
    });
    if (it == out.end()) {
      out.push_back({runs[i].speed_mm_s, runs[i].depth_mm, {}});
      it = out.end() - 1;
    }
    it->runs.push_back(static_cast<int>(i));
  }
  std::sort(out.begin(), out.end(), [](const Condition& a, const Condition& b) {
    return std::tie(a.speed_mm_s, a.depth_mm) < std::tie(b.speed_mm_s, b.depth_mm);
  });
  return out;
}

bool ManifestLoadOptions::IsValid(std::string* error) const {
  if (min_replicates < 1) {
    if (error) *error = fmt::format("min_replicates must be >= 1, got {}", min_replicates);
    return false;
  }
  if (max_schema_errors < 1) {
    if (error) *error = fmt::format("max_schema_errors must be >= 1, got {}", max_schema_errors);
    return false;
  }
  return true;
}

Result<SessionManifest> ParseSessionManifest(std::string_view yaml_text, const fs::path& path,
                                             const ManifestLoadOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  const std::string source = path.string();

  // 1. YAML -> located JSON.
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::ParseConfigText(yaml_text, source, io::ConfigSyntax::kYaml));
  if (!doc.root.is_object())
    return ParseError(
        fmt::format("{}:1:1: expected a mapping with schema_version, session, "
                    "acquisition and runs, found {}",
                    source, io::DescribeConfigValue(doc.root)));

  // 2. Schema validation.
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/session_manifest.schema.json";
  validate.max_errors = options.max_schema_errors;
  SOILBIN_RETURN_IF_ERROR(io::ValidateConfig(doc, SessionManifestSchemaJson(), validate));

  // 3. Typed manifest.
  SessionManifest m;
  m.path = path;
  m.dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const json& root = doc.root;
  m.schema_version = root["schema_version"].get<int>();
  const json& s = root["session"];
  m.session.id = Str(s, "id");
  m.session.date = Str(s, "date");
  m.session.operator_name = Str(s, "operator");
  m.session.location = Str(s, "location");
  m.session.notes = Str(s, "notes");
  const json& soil = s["soil"];
  m.session.soil = {Str(soil, "name"), Str(soil, "texture"), Num(soil, "moisture_pct"),
                    Num(soil, "bulk_density_mg_m3"), OptNum(soil, "cone_index_kpa")};
  const json& tool = s["tool"];
  m.session.tool = {Str(tool, "id"),           Str(tool, "type"),
                    Num(tool, "width_mm"),     OptNum(tool, "thickness_mm"),
                    OptNum(tool, "length_mm"), OptNum(tool, "rake_angle_deg")};
  const json& acq = root["acquisition"];
  m.acquisition.sample_rate_hz = Num(acq, "sample_rate_hz");
  for (const auto& c : acq["channels"]) {
    ChannelSetting ch;
    ch.role = EnumOr(c, "role", io::ChannelRole::kDraft, &io::ChannelRoleFromString);
    ch.name = Str(c, "name");
    ch.sign = Int(c, "sign", 1);
    ch.unit = Str(c, "unit");
    m.acquisition.channels.push_back(std::move(ch));
  }
  if (acq.contains("tare")) {
    const json& t = acq["tare"];
    m.acquisition.tare.source =
        EnumOr(t, "source", signal::TareSource::kSegment, &signal::TareSourceFromString);
    m.acquisition.tare.start_s = Num(t, "start_s", 0.0);
    m.acquisition.tare.duration_s = Num(t, "duration_s", 0.5);
    if (t.contains("zero_file")) m.acquisition.tare.zero_file = m.dir / Str(t, "zero_file");
  }
  if (acq.contains("camera_calibration"))
    m.acquisition.camera_calibration = m.dir / Str(acq, "camera_calibration");
  if (acq.contains("markers")) {
    const json& k = acq["markers"];
    MarkerLayout& l = m.acquisition.markers;
    l.method = EnumOr(k, "method", MarkerMethod::kAruco, &MarkerMethodFromString);
    l.dictionary = Str(k, "dictionary", l.dictionary);
    l.marker_side_mm = Num(k, "marker_side_mm", l.marker_side_mm);
    l.marker_dx_mm = Num(k, "marker_dx_mm", l.marker_dx_mm);
    l.marker_dy_mm = Num(k, "marker_dy_mm", l.marker_dy_mm);
    l.min_markers = Int(k, "min_markers", l.min_markers);
    l.inner_corners_x = Int(k, "inner_corners_x", l.inner_corners_x);
    l.inner_corners_y = Int(k, "inner_corners_y", l.inner_corners_y);
    l.square_mm = Num(k, "square_mm", l.square_mm);
    l.mm_per_px = Num(k, "mm_per_px", l.mm_per_px);
  }
  const auto where = [&](const std::string& pointer, bool key = false) {
    const auto& table = key ? doc.key_at : doc.value_at;
    const auto it = table.find(pointer);
    const io::TextPosition p = it == table.end() ? io::TextPosition{1, 1} : it->second;
    return fmt::format("{}:{}:{}", source, p.line, p.column);
  };
  const json& runs = root["runs"];
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& r = runs[i];
    RunEntry run;
    run.id = Str(r, "id");
    run.speed_mm_s = Num(r, "speed_mm_s");
    run.depth_mm = Num(r, "depth_mm");
    run.replicate = Int(r, "replicate", 1);
    run.log = m.dir / Str(r, "log");
    if (r.contains("frames"))
      for (const auto& f : r["frames"]) run.frames.push_back(m.dir / f.get<std::string>());
    if (r.contains("video")) run.video = m.dir / Str(r, "video");
    run.notes = Str(r, "notes");
    run.exclude = r.contains("exclude") && r["exclude"].get<bool>();
    run.exclude_reason = Str(r, "exclude_reason");
    run.line = doc.At(fmt::format("/runs/{}", i)).line;
    m.runs.push_back(std::move(run));
  }

  // 4. Semantic checks.
  std::map<std::string, std::size_t> first_with_id;
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    const auto [it, inserted] = first_with_id.emplace(m.runs[i].id, i);
    if (!inserted) {
      m.issues.push_back(
          {IssueSeverity::kError, where(fmt::format("/runs/{}/id", i)),
           fmt::format("runs[{}].id", i),
           fmt::format("duplicate run id '{}' (first used by runs[{}] on line {}); this run is "
                       "skipped",
                       m.runs[i].id, it->second, m.runs[it->second].line),
           static_cast<int>(i)});
    }
  }
  if (options.check_files) {
    const auto check = [&](const fs::path& file, const std::string& pointer,
                           const std::string& key_path, int run_index) {
      std::error_code ec;
      if (fs::is_regular_file(file, ec)) return;
      const bool is_dir = fs::is_directory(file, ec);
      const std::string as_written = root.at(json::json_pointer(pointer)).get<std::string>();
      m.issues.push_back(
          {IssueSeverity::kError, where(pointer), key_path,
           fmt::format("{} '{}' {} (paths are relative to the manifest's folder {})",
                       is_dir ? "path" : "file", as_written,
                       is_dir ? "is a folder, expected a file" : "not found", m.dir.string()),
           run_index});
    };
    if (acq.contains("tare") && acq["tare"].contains("zero_file"))
      check(m.acquisition.tare.zero_file, "/acquisition/tare/zero_file",
            "acquisition.tare.zero_file", -1);
    if (acq.contains("camera_calibration"))
      check(m.acquisition.camera_calibration, "/acquisition/camera_calibration",
            "acquisition.camera_calibration", -1);
    for (std::size_t i = 0; i < m.runs.size(); ++i) {
      const int ri = static_cast<int>(i);
      check(m.runs[i].log, fmt::format("/runs/{}/log", i), fmt::format("runs[{}].log", i), ri);
      for (std::size_t f = 0; f < m.runs[i].frames.size(); ++f)
        check(m.runs[i].frames[f], fmt::format("/runs/{}/frames/{}", i, f),
              fmt::format("runs[{}].frames[{}]", i, f), ri);
      if (!m.runs[i].video.empty())
        check(m.runs[i].video, fmt::format("/runs/{}/video", i), fmt::format("runs[{}].video", i),
              ri);
    }
  }
  for (const auto& c : m.Conditions()) {
    if (static_cast<int>(c.runs.size()) >= options.min_replicates) continue;
    const int first = c.runs.front();
    m.issues.push_back(
        {IssueSeverity::kWarning, where(fmt::format("/runs/{}", first)),
         fmt::format("runs[{}]", first),
         fmt::format("condition speed {} mm/s, depth {} mm has {} usable replicate(s), expected at "
                     "least {}: its SD is undefined",
                     FormatDoubleRoundTrip(c.speed_mm_s), FormatDoubleRoundTrip(c.depth_mm),
                     c.runs.size(), options.min_replicates),
         first});
  }
  return m;
}

Result<SessionManifest> LoadSessionManifest(const fs::path& path,
                                            const ManifestLoadOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseSessionManifest(text, path, options);
}

}  // namespace soilbin::session
