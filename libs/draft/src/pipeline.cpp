#include "soilbin/draft/pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "schemas/draft_channel_config_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/config_file.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::draft {
namespace {

using nlohmann::json;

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
  // Keys, types, ranges, channel signs and units: data_schema/draft_channel_config.schema.json.
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/draft_channel_config.schema.json";
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::LoadConfigFile(path, schemas::kDraftChannelConfigSchema, validate));
  const json& root = doc.root;
  const auto number = [](const json& object, const char* key, double* out) {
    if (object.contains(key)) *out = object[key].get<double>();
  };
  if (root.contains("channels")) {
    for (const auto& [key, spec] : root["channels"].items()) {
      io::ChannelSpec c;
      c.name = spec["name"].get<std::string>();
      number(spec, "sign", &c.sign);
      c.unit = spec.value("unit", "");
      options->channels[static_cast<std::size_t>(*io::ChannelRoleFromString(key))] = c;
    }
  }
  number(root, "expected_rate_hz", &options->timing.expected_rate_hz);
  if (root.contains("tare")) {
    const json& t = root["tare"];
    number(t, "start_s", &options->tare.start_s);
    number(t, "duration_s", &options->tare.duration_s);
  }
  if (root.contains("steady")) {
    const json& s = root["steady"];
    auto& o = options->steady;
    number(s, "rate_hz", &o.rate_hz);
    number(s, "tolerance", &o.tolerance);
    number(s, "running_window_s", &o.running_window_s);
    number(s, "min_duration_s", &o.min_duration_s);
    number(s, "engage_fraction", &o.engage_fraction);
    number(s, "spike_threshold", &o.spike_threshold);
    number(s, "spike_window_s", &o.spike_window_s);
  }
  if (root.contains("replicates")) {
    number(root["replicates"], "alpha", &options->replicates.alpha);
    number(root["replicates"], "min_relative_sd", &options->replicates.min_relative_sd);
  }
  if (root.contains("read")) {
    const json& s = root["read"];
    const std::string delimiter = s.value("delimiter", "auto");
    if (s.contains("delimiter"))
      options->read.delimiter = delimiter == "comma"       ? ','
                                : delimiter == "semicolon" ? ';'
                                : delimiter == "tab"       ? '\t'
                                                           : '\0';  // auto
    if (s.contains("decimal"))
      options->read.decimal = *io::DecimalSeparatorFromString(s["decimal"].get<std::string>());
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
