#include "soilbin/draft/pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::draft {
namespace {

using nlohmann::json;

// 1-based line and column of byte `offset` in `text`.
std::pair<int, int> LineColumn(std::string_view text, std::size_t offset) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

class ConfigReader {
 public:
  ConfigReader(std::string source) : source_(std::move(source)) {}

  Status Keys(const json& object, const std::string& path, const std::set<std::string>& allowed) {
    if (!object.is_object()) return Error(path, "expected an object", object);
    for (const auto& [key, value] : object.items()) {
      (void)value;
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        return ParseError(fmt::format("{}: {}: unknown key '{}', expected one of: {}", source_,
                                      path.empty() ? "(top level)" : path, key, list));
      }
    }
    return Status::Ok();
  }
  Status Number(const json& object, const std::string& key, const std::string& path, double* out) {
    if (!object.contains(key)) return Status::Ok();
    const json& v = object.at(key);
    if (!v.is_number()) return Error(Join(path, key), "expected a number", v);
    *out = v.get<double>();
    return Status::Ok();
  }
  Status String(const json& object, const std::string& key, const std::string& path,
                std::string* out) {
    if (!object.contains(key)) return Status::Ok();
    const json& v = object.at(key);
    if (!v.is_string()) return Error(Join(path, key), "expected a string", v);
    *out = v.get<std::string>();
    return Status::Ok();
  }
  Status Error(const std::string& path, const std::string& expected, const json& found) {
    return ParseError(fmt::format("{}: {}: {}, found {}", source_, path, expected, found.dump()));
  }
  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string source_;
};

std::string RelativeKey(const std::filesystem::path& p) { return p.lexically_normal().string(); }

}  // namespace

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFlagged:
      return "flagged";
    case RunStatus::kError:
      return "error";
  }
  return "error";
}

std::optional<RunStatus> RunStatusFromString(std::string_view s) {
  for (auto v : {RunStatus::kOk, RunStatus::kFlagged, RunStatus::kError})
    if (s == ToString(v)) return v;
  return std::nullopt;
}

bool DraftOptions::IsValid(std::string* error) const {
  if (!channels[0] || channels[0]->name.empty()) {
    *error = "no draft channel: give --draft-channel or a config file with channels.draft.name";
    return false;
  }
  for (int r = 0; r < kRoles; ++r) {
    const auto& c = channels[static_cast<std::size_t>(r)];
    if (c && c->sign != 1.0 && c->sign != -1.0) {
      *error = fmt::format("{} sign {}, expected +1 or -1",
                           io::ToString(static_cast<io::ChannelRole>(r)), c->sign);
      return false;
    }
  }
  std::string e;
  const std::pair<bool, const char*> checks[] = {
      {read.IsValid(&e), "read"},
      {e.empty() && timing.IsValid(&e), "timing"},
      {e.empty() && tare.IsValid(&e), "tare"},
      {e.empty() && steady.IsValid(&e), "steady"},
      {e.empty() && replicates.IsValid(&e), "replicates"}};
  for (const auto& [ok, what] : checks) {
    if (!ok) {
      *error = std::string(what) + ": " + e;
      return false;
    }
  }
  return true;
}

Status LoadConfigFile(const std::filesystem::path& path, DraftOptions* options) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    const auto [line, col] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string what = e.what();
    if (const auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    return ParseError(
        fmt::format("{}:{}:{}: invalid JSON ({}), expected a channel configuration "
                    "object",
                    path.string(), line, col, what));
  }
  ConfigReader r(path.string());
  SOILBIN_RETURN_IF_ERROR(r.Keys(root, "",
                                 {"$schema", "channels", "expected_rate_hz", "tare", "steady",
                                  "replicates", "read", "description"}));
  if (root.contains("channels")) {
    const json& ch = root["channels"];
    SOILBIN_RETURN_IF_ERROR(r.Keys(ch, "channels", {"draft", "vertical", "lateral"}));
    for (const auto& [key, spec] : ch.items()) {
      const auto role = io::ChannelRoleFromString(key);
      const std::string p = "channels." + key;
      SOILBIN_RETURN_IF_ERROR(r.Keys(spec, p, {"name", "sign", "unit"}));
      io::ChannelSpec c;
      SOILBIN_RETURN_IF_ERROR(r.String(spec, "name", p, &c.name));
      if (c.name.empty()) return r.Error(p + ".name", "expected a channel name", spec);
      SOILBIN_RETURN_IF_ERROR(r.Number(spec, "sign", p, &c.sign));
      if (c.sign != 1.0 && c.sign != -1.0)
        return r.Error(p + ".sign", "expected +1 or -1", spec["sign"]);
      SOILBIN_RETURN_IF_ERROR(r.String(spec, "unit", p, &c.unit));
      if (!c.unit.empty()) {
        const auto u = io::ParseUnit(c.unit);
        if (!u || u->quantity != io::Quantity::kForce)
          return r.Error(p + ".unit", "expected a force unit (" + io::KnownForceUnits() + ")",
                         spec["unit"]);
      }
      options->channels[static_cast<std::size_t>(*role)] = c;
    }
  }
  SOILBIN_RETURN_IF_ERROR(
      r.Number(root, "expected_rate_hz", "", &options->timing.expected_rate_hz));
  if (root.contains("tare")) {
    const json& t = root["tare"];
    SOILBIN_RETURN_IF_ERROR(r.Keys(t, "tare", {"start_s", "duration_s"}));
    SOILBIN_RETURN_IF_ERROR(r.Number(t, "start_s", "tare", &options->tare.start_s));
    SOILBIN_RETURN_IF_ERROR(r.Number(t, "duration_s", "tare", &options->tare.duration_s));
  }
  if (root.contains("steady")) {
    const json& s = root["steady"];
    SOILBIN_RETURN_IF_ERROR(r.Keys(s, "steady",
                                   {"rate_hz", "tolerance", "running_window_s", "min_duration_s",
                                    "engage_fraction", "spike_threshold", "spike_window_s"}));
    auto& o = options->steady;
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "rate_hz", "steady", &o.rate_hz));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "tolerance", "steady", &o.tolerance));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "running_window_s", "steady", &o.running_window_s));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "min_duration_s", "steady", &o.min_duration_s));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "engage_fraction", "steady", &o.engage_fraction));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "spike_threshold", "steady", &o.spike_threshold));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "spike_window_s", "steady", &o.spike_window_s));
  }
  if (root.contains("replicates")) {
    const json& s = root["replicates"];
    SOILBIN_RETURN_IF_ERROR(r.Keys(s, "replicates", {"alpha", "min_relative_sd"}));
    SOILBIN_RETURN_IF_ERROR(r.Number(s, "alpha", "replicates", &options->replicates.alpha));
    SOILBIN_RETURN_IF_ERROR(
        r.Number(s, "min_relative_sd", "replicates", &options->replicates.min_relative_sd));
  }
  if (root.contains("read")) {
    const json& s = root["read"];
    SOILBIN_RETURN_IF_ERROR(r.Keys(s, "read", {"delimiter", "decimal"}));
    std::string delimiter, decimal;
    SOILBIN_RETURN_IF_ERROR(r.String(s, "delimiter", "read", &delimiter));
    SOILBIN_RETURN_IF_ERROR(r.String(s, "decimal", "read", &decimal));
    if (!delimiter.empty()) {
      if (delimiter == "auto")
        options->read.delimiter = '\0';
      else if (delimiter == "comma")
        options->read.delimiter = ',';
      else if (delimiter == "semicolon")
        options->read.delimiter = ';';
      else if (delimiter == "tab")
        options->read.delimiter = '\t';
      else
        return r.Error("read.delimiter", "expected auto, comma, semicolon or tab", s["delimiter"]);
    }
    if (!decimal.empty()) {
      const auto d = io::DecimalSeparatorFromString(decimal);
      if (!d) return r.Error("read.decimal", "expected auto, point or comma", s["decimal"]);
      options->read.decimal = *d;
    }
  }
  return Status::Ok();
}

Result<Manifest> Manifest::Read(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(path));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t file_col, t.ColumnIndex("file"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t speed_col, t.ColumnIndex("speed_mm_s"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t depth_col, t.ColumnIndex("depth_mm"));
  const bool has_rep = t.HasColumn("replicate");
  Manifest m;
  m.base_ = path.parent_path();
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    Condition c;
    SOILBIN_ASSIGN_OR_RETURN(c.speed_mm_s, t.Number(r, speed_col));
    SOILBIN_ASSIGN_OR_RETURN(c.depth_mm, t.Number(r, depth_col));
    if (!(c.speed_mm_s > 0.0) || !(c.depth_mm > 0.0))
      return DataError(fmt::format("{}: speed_mm_s and depth_mm must be > 0", t.Where(r)));
    if (has_rep) {
      SOILBIN_ASSIGN_OR_RETURN(const double rep,
                               t.NumberOr(r, t.ColumnIndex("replicate").value(), 0.0));
      c.replicate = static_cast<int>(rep);
    }
    const std::string file(Trim(t.cell(r, file_col)));
    if (file.empty()) return DataError(fmt::format("{}:1: empty file name", t.Where(r)));
    if (!m.entries_.emplace(file, c).second)
      return DataError(fmt::format("{}: file '{}' is listed twice", t.Where(r), file));
  }
  return m;
}

std::optional<Condition> Manifest::Find(const std::filesystem::path& run) const {
  for (const auto& key :
       {run.filename().string(), RelativeKey(run), RelativeKey(run.lexically_relative(base_))}) {
    if (auto it = entries_.find(key); it != entries_.end()) return it->second;
  }
  return std::nullopt;
}

Result<signal::SteadyStateSummary> FindSteadyDraft(std::span<const double> time_s,
                                                   std::span<const double> draft_n,
                                                   const DraftOptions& options) {
  return signal::FindSteadyState(time_s, draft_n, options.steady);
}

RunRecord AnalyzeRun(const std::filesystem::path& path, const DraftOptions& options) {
  RunRecord rec;
  rec.path = path;
  rec.file = path.string();
  auto fail = [&](const Status& s) {
    rec.status = RunStatus::kError;
    rec.reason = s.message();
    return rec;
  };
  auto log = io::ReadDewesoftFile(path, options.read);
  if (!log.ok()) return fail(log.status());
  rec.format = io::ToString(log->format);
  rec.time_base = io::ToString(log->time_base);
  rec.start_time = log->start_time;
  rec.samples = log->num_samples();
  rec.notes = log->notes;
  auto timing = io::CheckTiming(*log, options.timing);
  if (!timing.ok()) return fail(timing.status());
  rec.rate_hz = timing->rate_hz;
  rec.timing_issues = timing->Describe();
  if (timing->duplicates > 0 || timing->backwards > 0)
    return fail(DataError(
        fmt::format("{}: time stamps must increase: {}", log->source, rec.timing_issues)));
  if (timing->gaps > 0) rec.notes.push_back(log->source + ": " + rec.timing_issues);

  // Forces of each role in newtons, signed.
  std::array<std::vector<double>, kRoles> force;
  for (int r = 0; r < kRoles; ++r) {
    const auto& spec = options.channels[static_cast<std::size_t>(r)];
    if (!spec) continue;
    std::string note;
    auto f = io::ForceInNewtons(*log, *spec, &note);
    if (!f.ok())
      return fail(
          Status(f.status().code(),
                 fmt::format("{} channel: {}", io::ToString(static_cast<io::ChannelRole>(r)),
                             f.status().message())));
    if (!note.empty()) rec.notes.push_back(note);
    force[static_cast<std::size_t>(r)] = std::move(*f);
    rec.channels[static_cast<std::size_t>(r)].present = true;
    rec.channels[static_cast<std::size_t>(r)].name = spec->name;
  }
  // Tare.
  if (!options.zero_file.empty()) {
    rec.tare_source = signal::TareSource::kZeroFile;
    auto zero = io::ReadDewesoftFile(options.zero_file, options.read);
    if (!zero.ok()) return fail(zero.status().WithContext("zero file"));
    for (int r = 0; r < kRoles; ++r) {
      if (!rec.channels[static_cast<std::size_t>(r)].present) continue;
      auto zf = io::ForceInNewtons(*zero, *options.channels[static_cast<std::size_t>(r)]);
      if (!zf.ok()) return fail(zf.status().WithContext("zero file"));
      auto tare = signal::ComputeTareFromZeroRecording(*zf);
      if (!tare.ok()) return fail(tare.status().WithContext(options.zero_file.string()));
      rec.channels[static_cast<std::size_t>(r)].tare_n = tare->offset;
      force[static_cast<std::size_t>(r)] =
          signal::ApplyTare(force[static_cast<std::size_t>(r)], *tare);
    }
  } else if (!options.apply_tare) {
    rec.tare_source = signal::TareSource::kNone;
  } else {
    rec.tare_source = signal::TareSource::kSegment;
    for (int r = 0; r < kRoles; ++r) {
      if (!rec.channels[static_cast<std::size_t>(r)].present) continue;
      auto tare =
          signal::ComputeTare(log->time_s, force[static_cast<std::size_t>(r)], options.tare);
      if (!tare.ok()) return fail(tare.status().WithContext(log->source));
      rec.channels[static_cast<std::size_t>(r)].tare_n = tare->offset;
      force[static_cast<std::size_t>(r)] =
          signal::ApplyTare(force[static_cast<std::size_t>(r)], *tare);
    }
  }
  // Steady state of the draft, then the other roles over the same window.
  auto steady = FindSteadyDraft(log->time_s, force[0], options);
  if (!steady.ok()) return fail(steady.status().WithContext(log->source));
  rec.steady = std::move(*steady);
  rec.time_s = log->time_s;
  rec.draft_n = force[0];
  if (!rec.steady.found) {
    rec.status = RunStatus::kFlagged;
    rec.reason = rec.steady.reason;
    return rec;
  }
  rec.channels[0].mean_n = rec.steady.mean;
  rec.channels[0].sd_n = rec.steady.sd;
  rec.resampled[0] = rec.steady.series.values;
  for (int r = 1; r < kRoles; ++r) {
    auto& ch = rec.channels[static_cast<std::size_t>(r)];
    if (!ch.present) continue;
    auto w = signal::StatsOverWindow(log->time_s, force[static_cast<std::size_t>(r)], rec.steady,
                                     options.steady);
    if (!w.ok()) return fail(w.status().WithContext(log->source));
    ch.mean_n = w->mean;
    ch.sd_n = w->sd;
    signal::ResampleOptions ro;
    ro.rate_hz = options.steady.rate_hz;
    ro.method = options.steady.resample;
    auto series = signal::Resample(log->time_s, force[static_cast<std::size_t>(r)], ro);
    if (series.ok()) rec.resampled[static_cast<std::size_t>(r)] = std::move(series->values);
  }
  // A gap inside the window is worth a note: the samples there are interpolated.
  for (const auto& issue : timing->issues) {
    const double t = log->time_s[issue.sample];
    if (issue.kind == io::TimingIssueKind::kGap && t >= rec.steady.start_s &&
        t - issue.step_s <= rec.steady.end_s)
      rec.notes.push_back(fmt::format("{}: gap of {:.3f} s inside the steady window (interpolated)",
                                      issue.where, issue.step_s));
  }
  rec.status = RunStatus::kOk;
  return rec;
}

Result<std::vector<ConditionRecord>> AggregateConditions(std::vector<RunRecord>* runs,
                                                         const DraftOptions& options) {
  std::map<std::pair<double, double>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const auto& r = (*runs)[i];
    if (r.condition) groups[{r.condition->speed_mm_s, r.condition->depth_mm}].push_back(i);
  }
  std::vector<ConditionRecord> out;
  for (const auto& [key, members] : groups) {
    ConditionRecord c;
    c.condition.speed_mm_s = key.first;
    c.condition.depth_mm = key.second;
    c.runs = members.size();
    std::vector<std::size_t> ok;
    for (std::size_t i : members)
      if ((*runs)[i].status == RunStatus::kOk) ok.push_back(i);
    c.analysed = ok.size();
    if (ok.empty()) {
      out.push_back(c);
      continue;
    }
    for (int r = 0; r < kRoles; ++r) {
      std::vector<double> values;
      for (std::size_t i : ok)
        if ((*runs)[i].channels[static_cast<std::size_t>(r)].present)
          values.push_back((*runs)[i].channels[static_cast<std::size_t>(r)].mean_n);
      if (values.size() != ok.size() || values.empty()) continue;
      SOILBIN_ASSIGN_OR_RETURN(c.stats[static_cast<std::size_t>(r)],
                               signal::AggregateReplicates(values, options.replicates));
      c.has[static_cast<std::size_t>(r)] = true;
    }
    if (c.has[0]) {
      for (std::size_t k = 0; k < ok.size(); ++k) {
        auto& run = (*runs)[ok[k]];
        run.outlier = c.stats[0].outlier[k];
        run.outlier_score = c.stats[0].score[k];
        if (run.outlier) c.outliers.push_back(run.file);
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace soilbin::draft
