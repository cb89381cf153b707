#include "soilbin/processing/session_processing.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/parallel.h"
#include "soilbin/core/progress.h"
#include "soilbin/draft/output.h"
#include "soilbin/figure/figure.h"
#include "soilbin/imaging/frame_batch.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/processing/session_report.h"

namespace soilbin::processing {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Relative(const fs::path& p, const fs::path& base) {
  const fs::path r = p.lexically_relative(base);
  return r.empty() ? p.string() : r.generic_string();
}

// A file-system-safe form of a run id (ids are letters, digits, '.', '_', '-' by the schema).
std::string Stem(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

bool Inside(const fs::path& child, const fs::path& parent) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(child, ec);
  const fs::path p = fs::weakly_canonical(parent, ec);
  const std::string cs = c.generic_string(), ps = p.generic_string();
  return cs == ps ||
         (cs.size() > ps.size() && cs.compare(0, ps.size(), ps) == 0 && cs[ps.size()] == '/');
}

// The replicate statistics of one response over the values of the ok runs.
archive::ResponseStats Stats(const std::string& response, const std::vector<double>& x) {
  archive::ResponseStats s;
  s.response = response;
  s.n = static_cast<int>(x.size());
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  if (x.size() > 1) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  }
  return s;
}

std::string Num(double v) { return fmt::format("{:.6g}", v); }

// The replicate scatter: one panel per response, x the condition index, every ok run a point,
// the condition mean a short line; x tick labels are not available, so the caption lists them.
figure::Figure ReplicateFigure(const SessionSummary& s) {
  figure::Figure f;
  f.width_px = 1000;
  f.panel_height_px = 340;
  for (const std::string& response : s.responses) {
    figure::Panel p;
    p.title = fmt::format("{}: replicates (points) and condition means (bars)", response);
    p.x_label = "condition (1 = lowest speed and depth; see the condition table)";
    p.y_label = response;
    p.legend_position = "top left";
    figure::Series points{"run", {}, {}, figure::SeriesStyle::kPoints, "#1f77b4", 1.0, 1.2, false};
    figure::Series means{"condition mean", {},  {},  figure::SeriesStyle::kLine,
                         "#d62728",        2.0, 0.5, false};
    for (std::size_t c = 0; c < s.conditions.size(); ++c) {
      const auto& cond = s.conditions[c];
      const double x = static_cast<double>(c + 1);
      for (const auto& run : s.runs) {
        if (run.status != archive::RunStatus::kOk || run.speed_mm_s != cond.speed_mm_s ||
            run.depth_mm != cond.depth_mm)
          continue;
        std::optional<double> v = response == "draft_N"       ? run.draft_n
                                  : response == "vertical_N"  ? run.vertical_n
                                  : response == "lateral_N"   ? run.lateral_n
                                  : response == "rupture_mm2" ? run.rupture_mm2
                                                              : std::nullopt;
        if (!v) continue;
        points.x.push_back(x);
        points.y.push_back(*v);
      }
      for (const auto& st : cond.result.stats) {
        if (st.response != response) continue;
        means.x.insert(means.x.end(), {x - 0.3, x + 0.3, x + 0.3});
        means.y.insert(means.y.end(), {st.mean, st.mean, std::nan("")});
      }
    }
    if (points.x.empty()) continue;
    p.series = {points};
    if (!means.x.empty()) p.series.push_back(means);
    p.x_range = std::make_pair(0.5, static_cast<double>(s.conditions.size()) + 0.5);
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace

const char* ToString(ProblemSeverity s) {
  return s == ProblemSeverity::kError ? "error" : "warning";
}

std::string Problem::ToString() const {
  std::string out = processing::ToString(severity);
  if (!where.empty()) out += ": " + where;
  if (!run_id.empty()) out += ": " + run_id;
  return out + ": " + message;
}

bool ProcessOptions::IsValid(std::string* error) const {
  if (jobs < 1 || jobs > 256) {
    *error = fmt::format("jobs must be in 1..256, got {}", jobs);
    return false;
  }
  if (overlay_width_px < 64 || thumbnail_width_px < 32) {
    *error = "overlay width must be >= 64 px and thumbnail width >= 32 px";
    return false;
  }
  if (!(px_per_mm > 0.1 && px_per_mm <= 20)) {
    *error = "px_per_mm must be in (0.1, 20]";
    return false;
  }
  std::string e;
  if (!steady.IsValid(&e)) {
    *error = "steady: " + e;
    return false;
  }
  return true;
}

Result<draft::DraftOptions> DraftOptionsFor(const session::SessionManifest& m,
                                            const ProcessOptions& options) {
  draft::DraftOptions d;
  for (const auto& c : m.acquisition.channels) {
    io::ChannelSpec spec;
    spec.name = c.name;
    spec.sign = c.sign;
    spec.unit = c.unit;
    d.channels[static_cast<std::size_t>(c.role)] = spec;
  }
  d.timing.expected_rate_hz = m.acquisition.sample_rate_hz;
  switch (m.acquisition.tare.source) {
    case signal::TareSource::kSegment:
      d.tare.start_s = m.acquisition.tare.start_s;
      d.tare.duration_s = m.acquisition.tare.duration_s;
      break;
    case signal::TareSource::kZeroFile:
      d.zero_file = m.acquisition.tare.zero_file;
      break;
    case signal::TareSource::kNone:
      d.apply_tare = false;
      break;
  }
  d.steady = options.steady;
  std::string error;
  if (!d.IsValid(&error)) return InvalidArgumentError(m.path.string() + ": acquisition: " + error);
  return d;
}

Result<imaging::FrameOptions> FrameOptionsFor(const session::SessionManifest& m,
                                              const ProcessOptions& options) {
  imaging::FrameOptions f;
  const auto& mk = m.acquisition.markers;
  auto& cal = f.calibration;
  switch (mk.method) {
    case session::MarkerMethod::kAruco:
      if (mk.dictionary != "DICT_4X4_50")
        return InvalidArgumentError(
            fmt::format("{}: acquisition.markers.dictionary: only DICT_4X4_50 is supported, "
                        "found '{}'",
                        m.path.string(), mk.dictionary));
      cal.method = imaging::CalibrationMethod::kAruco;
      break;
    case session::MarkerMethod::kCheckerboard:
      cal.method = imaging::CalibrationMethod::kCheckerboard;
      break;
    case session::MarkerMethod::kScale:
      cal.method = imaging::CalibrationMethod::kManualScale;
      break;
  }
  cal.aruco.marker_side_mm = mk.marker_side_mm;
  cal.aruco.marker_dx_mm = mk.marker_dx_mm;
  cal.aruco.marker_dy_mm = mk.marker_dy_mm;
  cal.aruco.min_markers = mk.min_markers;
  cal.checkerboard.inner_corners_x = mk.inner_corners_x;
  cal.checkerboard.inner_corners_y = mk.inner_corners_y;
  cal.checkerboard.square_mm = mk.square_mm;
  cal.scale.mm_per_px = mk.mm_per_px;
  f.roi = imaging::DefaultRegionOfInterest(cal.aruco);
  f.px_per_mm = options.px_per_mm;
  std::error_code ec;
  if (!m.acquisition.camera_calibration.empty() &&
      fs::is_regular_file(m.acquisition.camera_calibration, ec)) {
    // The lens of the camera that took the frames: corners and the rectified grid are mapped
    // through it (the frame undistorted before the homography), see imaging/board.h. A missing
    // file is the manifest's own session-wide error (every run stops with it); a file that is
    // there but does not parse stops the session here.
    auto camera = imaging::ReadCameraModel(m.acquisition.camera_calibration);
    if (!camera.ok())
      return camera.status().WithContext(m.path.string() + ": acquisition.camera_calibration");
    cal.camera = *camera;
  }
  std::string error;
  if (!f.IsValid(&error))
    return InvalidArgumentError(m.path.string() + ": acquisition.markers: " + error);
  return f;
}

Result<session::SessionManifest> LoadSession(const fs::path& session) {
  std::error_code ec;
  const fs::path manifest =
      fs::is_directory(session, ec) ? session / archive::kManifestFile : session;
  if (!fs::is_regular_file(manifest, ec))
    return NotFoundError(
        fmt::format("{}: no session manifest (expected {})", session.string(), manifest.string()));
  session::ManifestLoadOptions lo;
  lo.min_replicates = 1;  // Replicates are counted after processing, over the runs that worked.
  return session::LoadSessionManifest(manifest, lo);
}

std::string SettingsJson(const session::SessionManifest& m, const ProcessOptions& options) {
  const auto d = DraftOptionsFor(m, options);
  const auto f = FrameOptionsFor(m, options);
  ordered_json j;
  ordered_json draft;
  if (d.ok()) {
    ordered_json channels = ordered_json::object();
    const char* roles[] = {"draft", "vertical", "lateral"};
    for (int r = 0; r < draft::kRoles; ++r) {
      const auto& c = d->channels[static_cast<std::size_t>(r)];
      if (c) channels[roles[r]] = {{"name", c->name}, {"sign", c->sign}, {"unit", c->unit}};
    }
    draft["channels"] = channels;
    draft["expected_rate_hz"] = d->timing.expected_rate_hz;
    draft["tare"] = !d->apply_tare         ? ordered_json{{"source", "none"}}
                    : d->zero_file.empty() ? ordered_json{{"source", "segment"},
                                                          {"start_s", d->tare.start_s},
                                                          {"duration_s", d->tare.duration_s}}
                                           : ordered_json{{"source", "zero-file"},
                                                          {"file", Relative(d->zero_file, m.dir)}};
    const auto& s = d->steady;
    draft["steady"] = {{"rate_hz", s.rate_hz},
                       {"tolerance", s.tolerance},
                       {"running_window_s", s.running_window_s},
                       {"min_duration_s", s.min_duration_s},
                       {"engage_fraction", s.engage_fraction},
                       {"spike_threshold", s.spike_threshold},
                       {"spike_window_s", s.spike_window_s},
                       {"docs", "docs/steady-state.md"}};
  }
  j["draft"] = draft;
  ordered_json rupture;
  if (f.ok()) {
    rupture["calibration"] = imaging::ToString(f->calibration.method);
    rupture["marker_side_mm"] = f->calibration.aruco.marker_side_mm;
    rupture["marker_dx_mm"] = f->calibration.aruco.marker_dx_mm;
    rupture["marker_dy_mm"] = f->calibration.aruco.marker_dy_mm;
    rupture["min_markers"] = f->calibration.aruco.min_markers;
    rupture["px_per_mm"] = f->px_per_mm;
    if (!m.acquisition.camera_calibration.empty())
      rupture["camera_calibration"] = Relative(m.acquisition.camera_calibration, m.dir);
    rupture["roi_mm"] = {f->roi.x_min_mm, f->roi.x_max_mm, f->roi.z_top_mm, f->roi.z_bottom_mm};
    rupture["per_run"] = "mean over the run's frames";
  }
  j["rupture"] = rupture;
  j["aggregate"] = {{"sd_denominator", "n-1"}, {"over", "runs with status ok"}};
  return j.dump();
}

Result<SessionSummary> ProcessSession(const fs::path& session, const fs::path& out_dir,
                                      const ProcessOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SessionSummary s;
  SOILBIN_ASSIGN_OR_RETURN(s.manifest, LoadSession(session));
  const session::SessionManifest& m = s.manifest;
  if (out_dir.empty()) return InvalidArgumentError("no output folder");
  if (Inside(out_dir, m.dir))
    return InvalidArgumentError(fmt::format(
        "output folder {} is inside the session folder {}; the session folder is never written",
        out_dir.string(), m.dir.string()));
  s.out_dir = out_dir;
  SOILBIN_ASSIGN_OR_RETURN(const draft::DraftOptions draft_options, DraftOptionsFor(m, options));
  SOILBIN_ASSIGN_OR_RETURN(const imaging::FrameOptions frame_options, FrameOptionsFor(m, options));
  SOILBIN_ASSIGN_OR_RETURN(const std::string manifest_yaml, ReadFileToString(m.path));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return IoError(fmt::format("{}: cannot create: {}", out_dir.string(), ec.message()));

  // Manifest issues, and which runs they stop.
  std::map<int, std::string> run_error;
  for (const auto& issue : m.issues) {
    Problem p;
    p.severity = issue.severity == session::IssueSeverity::kError ? ProblemSeverity::kError
                                                                  : ProblemSeverity::kWarning;
    p.where = issue.location;
    if (issue.run_index >= 0) p.run_id = m.runs[static_cast<std::size_t>(issue.run_index)].id;
    p.message = (issue.key_path.empty() ? "" : issue.key_path + ": ") + issue.message;
    if (issue.severity == session::IssueSeverity::kError && issue.run_index >= 0 &&
        !run_error.count(issue.run_index))
      run_error[issue.run_index] = p.message;
    s.problems.push_back(std::move(p));
  }
  // A session-wide error (the tare zero file) stops every run.
  std::string session_error;
  for (const auto& issue : m.issues)
    if (issue.severity == session::IssueSeverity::kError && issue.run_index < 0)
      session_error = issue.message;

  // One outcome per distinct id, in manifest order; later duplicates are left out of the tables.
  std::set<std::string> seen;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    const auto& entry = m.runs[i];
    if (!seen.insert(entry.id).second) continue;
    RunOutcome r;
    r.manifest_index = static_cast<int>(i);
    r.id = entry.id;
    r.speed_mm_s = entry.speed_mm_s;
    r.depth_mm = entry.depth_mm;
    r.replicate = entry.replicate;
    r.note = entry.notes;
    if (entry.exclude) {
      r.status = archive::RunStatus::kExcluded;
      r.note = entry.exclude_reason;
    } else if (auto it = run_error.find(static_cast<int>(i)); it != run_error.end()) {
      r.status = archive::RunStatus::kFailed;
      r.note = it->second;
    } else if (!session_error.empty()) {
      r.status = archive::RunStatus::kFailed;
      r.note = session_error;
    } else {
      todo.push_back(s.runs.size());
    }
    s.runs.push_back(std::move(r));
  }

  // The frames of every run to process, through the one frame pipeline of soilbin-rupture
  // (imaging/frame_batch.h), in parallel; each frame writes only its own overlay.
  std::vector<imaging::FrameInput> frame_inputs;
  std::vector<FrameOutcome> frame_outcomes;
  std::vector<std::size_t> first_frame(todo.size() + 1, 0);  // Of todo[k]: [first[k], first[k+1]).
  for (std::size_t k = 0; k < todo.size(); ++k) {
    const RunOutcome& r = s.runs[todo[k]];
    const auto& entry = m.runs[static_cast<std::size_t>(r.manifest_index)];
    first_frame[k] = frame_inputs.size();
    for (std::size_t f = 0; f < entry.frames.size(); ++f) {
      FrameOutcome fo;
      fo.path = entry.frames[f];
      fo.file = Relative(fo.path, m.dir);
      if (options.overlays) fo.overlay_file = fmt::format("overlays/{}_{}.jpg", Stem(r.id), f + 1);
      imaging::FrameInput in;
      in.path = fo.path;
      in.where = fo.file;
      in.label = fmt::format("{} ({})", r.id, fo.file);
      frame_inputs.push_back(std::move(in));
      frame_outcomes.push_back(std::move(fo));
    }
  }
  first_frame[todo.size()] = frame_inputs.size();
  imaging::FrameBatchOptions batch;
  batch.jobs = options.jobs;
  if (options.overlays) {
    batch.overlay_width_px = options.overlay_width_px;
    batch.thumbnail_width_px = options.thumbnail_width_px;
  }
  if (options.progress) batch.progress_label = "frames";
  const std::vector<imaging::FrameResult> frame_results = imaging::AnalyzeFrames(
      frame_inputs, frame_options, batch,
      [&](std::size_t i, const cv::Mat& overlay, const imaging::FrameResult& res) {
        FrameOutcome& fo = frame_outcomes[i];
        if (overlay.empty() ||
            !imaging::WriteImageAtomically(out_dir / fo.overlay_file, overlay, 85).ok())
          fo.overlay_file.clear();  // An overlay that is not written is no failure of the run.
        if (!res.thumbnail.empty()) {
          auto jpeg = imaging::EncodeImage(res.thumbnail, ".jpg", 80);
          if (jpeg.ok()) fo.thumbnail_jpeg = std::move(*jpeg);
        }
        return Status::Ok();
      });

  // The logs, and each run's outcome, in parallel; each worker writes only its own outcome and
  // its own files.
  std::optional<ProgressBar> bar;
  if (options.progress) bar.emplace(static_cast<std::int64_t>(todo.size()), "runs");
  std::mutex written_mutex;
  std::vector<std::vector<Problem>> run_problems(s.runs.size());
  ParallelFor(todo.size(), options.jobs, [&](std::size_t k) {
    const auto tr = std::chrono::steady_clock::now();
    RunOutcome& r = s.runs[todo[k]];
    const auto& entry = m.runs[static_cast<std::size_t>(r.manifest_index)];
    std::vector<Problem>& problems = run_problems[todo[k]];
    std::vector<fs::path> files;
    auto fail = [&](const std::string& where, const std::string& why) {
      problems.push_back({ProblemSeverity::kError, where, r.id, why});
      if (r.status != archive::RunStatus::kFailed) {
        r.status = archive::RunStatus::kFailed;
        r.note = why;
      }
    };
    // Draft.
    draft::RunRecord rec = draft::AnalyzeRun(entry.log, draft_options);
    const std::string log_name = Relative(entry.log, m.dir);
    if (rec.status == draft::RunStatus::kError) {
      fail(log_name, rec.reason);
    } else if (rec.status == draft::RunStatus::kFlagged) {
      fail(log_name, "no steady draft window: " + rec.reason);
    } else {
      r.draft_n = rec.channels[0].mean_n;
      if (rec.channels[1].present) r.vertical_n = rec.channels[1].mean_n;
      if (rec.channels[2].present) r.lateral_n = rec.channels[2].mean_n;
    }
    // Reader notes (preamble lines, units assumed) stay in the record; a gap in the time stamps
    // inside the steady window is worth the reader's attention.
    for (const auto& note : rec.notes)
      if (note.find("interpolated") != std::string::npos || note.find("gap") != std::string::npos)
        problems.push_back({ProblemSeverity::kWarning, log_name, r.id, note});
    if (options.figures && !rec.time_s.empty() && !rec.steady.series.values.empty()) {
      figure::RenderOptions ro;
      ro.formats = {figure::ImageFormat::kSvg};
      const std::string rel = "figures/" + Stem(r.id) + "_draft";
      auto rendered = figure::Render(draft::RunFigure(rec, draft_options), out_dir / rel, ro);
      if (rendered.ok()) {
        r.figure_file = rel + ".svg";
        files.push_back(out_dir / r.figure_file);
      } else {
        problems.push_back({ProblemSeverity::kWarning, log_name, r.id,
                            "draft figure not drawn: " + rendered.status().message()});
      }
    }
    // Keep the trace for the report only at a modest size.
    rec.resampled = {};
    r.draft = std::move(rec);
    if (!entry.video.empty())
      problems.push_back({ProblemSeverity::kWarning, Relative(entry.video, m.dir), r.id,
                          "videos are not digitised by soilbin-session: pick the sharp frames "
                          "with soilbin-rupture analyze and list them under frames"});
    // Frames (analysed above).
    double frame_seconds = 0.0;
    std::vector<double> areas;
    for (std::size_t i = first_frame[k]; i < first_frame[k + 1]; ++i) {
      FrameOutcome fo = std::move(frame_outcomes[i]);
      const imaging::FrameResult& res = frame_results[i];
      fo.status = res.status;
      if (fo.status.ok() && res.summary.rupture) {
        fo.area_mm2 = res.summary.rupture->area_mm2;
        fo.width_mm = res.summary.rupture->width_mm;
        fo.depth_mm = res.summary.rupture->depth_mm;
      } else if (fo.status.ok()) {
        fo.status = DataError(fo.file + ": no rupture found");
      }
      if (!fo.overlay_file.empty()) files.push_back(out_dir / fo.overlay_file);
      fo.seconds = res.seconds;
      frame_seconds += res.seconds;
      if (!fo.status.ok()) {
        fail(fo.file, fo.status.message());
      } else {
        areas.push_back(*fo.area_mm2);
      }
      r.frames.push_back(std::move(fo));
    }
    if (!areas.empty() && areas.size() == entry.frames.size()) {
      double sum = 0;
      for (double a : areas) sum += a;
      r.rupture_mm2 = sum / static_cast<double>(areas.size());
    }
    if (r.status == archive::RunStatus::kFailed) {
      r.draft_n.reset();
      r.vertical_n.reset();
      r.lateral_n.reset();
      r.rupture_mm2.reset();
    }
    r.seconds = Seconds(tr) + frame_seconds;
    {
      std::lock_guard<std::mutex> lock(written_mutex);
      s.written.insert(s.written.end(), files.begin(), files.end());
    }
    if (bar) bar->Advance();
  });
  bar.reset();
  for (auto& list : run_problems)
    for (auto& p : list) s.problems.push_back(std::move(p));
  std::sort(s.written.begin(), s.written.end());

  // Responses present in this session, in a fixed order.
  s.responses.push_back("draft_N");
  if (draft_options.channels[1]) s.responses.push_back("vertical_N");
  if (draft_options.channels[2]) s.responses.push_back("lateral_N");
  bool any_frames = false;
  for (const auto& e : m.runs) any_frames = any_frames || !e.frames.empty();
  if (any_frames) s.responses.push_back("rupture_mm2");
  auto value = [](const RunOutcome& r, const std::string& response) -> std::optional<double> {
    if (response == "draft_N") return r.draft_n;
    if (response == "vertical_N") return r.vertical_n;
    if (response == "lateral_N") return r.lateral_n;
    return r.rupture_mm2;
  };

  // Conditions: every (speed, depth) of the kept runs, sorted.
  std::map<std::pair<double, double>, std::vector<const RunOutcome*>> by_condition;
  for (const auto& r : s.runs) {
    by_condition[{r.speed_mm_s, r.depth_mm}].push_back(&r);
    if (r.status == archive::RunStatus::kOk) ++s.ok;
    if (r.status == archive::RunStatus::kFailed) ++s.failed;
    if (r.status == archive::RunStatus::kExcluded) ++s.excluded;
  }
  std::vector<archive::ConditionResult> condition_results;
  for (const auto& [key, runs] : by_condition) {
    ConditionOutcome c;
    c.speed_mm_s = key.first;
    c.depth_mm = key.second;
    c.runs = static_cast<int>(runs.size());
    c.result.speed_mm_s = key.first;
    c.result.depth_mm = key.second;
    int ok = 0;
    for (const RunOutcome* r : runs) ok += r->status == archive::RunStatus::kOk ? 1 : 0;
    for (const auto& response : s.responses) {
      std::vector<double> x;
      for (const RunOutcome* r : runs)
        if (r->status == archive::RunStatus::kOk)
          if (auto v = value(*r, response)) x.push_back(*v);
      if (!x.empty()) c.result.stats.push_back(Stats(response, x));
    }
    const std::string where =
        fmt::format("speed {} mm/s, depth {} mm", Num(key.first), Num(key.second));
    if (ok == 0) {
      s.problems.push_back({ProblemSeverity::kError, where, "",
                            fmt::format("no usable run ({} in the manifest): the condition is "
                                        "left out of conditions.csv",
                                        runs.size())});
    } else if (ok == 1) {
      s.problems.push_back({ProblemSeverity::kWarning, where, "",
                            "a single usable replicate: its SD is undefined (empty R_sd)"});
    }
    if (!c.result.stats.empty()) condition_results.push_back(c.result);
    s.conditions.push_back(std::move(c));
  }

  // Tables and provenance, through the archive's own writer so that `soilbin-archive add` reads
  // exactly what was written.
  std::vector<archive::RunResult> run_results;
  for (const auto& r : s.runs) {
    archive::RunResult rr;
    rr.run_id = r.id;
    rr.speed_mm_s = r.speed_mm_s;
    rr.depth_mm = r.depth_mm;
    rr.replicate = r.replicate;
    rr.status = r.status;
    rr.note = r.note;
    for (const auto& response : s.responses) rr.values.push_back({response, value(r, response)});
    run_results.push_back(std::move(rr));
  }
  SOILBIN_ASSIGN_OR_RETURN(
      s.provenance, archive::MakeProvenance(m, SettingsJson(m, options), options.processed_at));
  SOILBIN_RETURN_IF_ERROR(archive::WriteProcessedSession(
      out_dir, manifest_yaml, s.responses, run_results, condition_results, s.provenance));
  for (const char* f : {archive::kManifestFile, archive::kRunsFile, archive::kConditionsFile,
                        archive::kProvenanceFile})
    s.written.push_back(out_dir / f);
  // The problems as a table too, for scripts.
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : s.problems)
    rows.push_back({ToString(p.severity), p.where, p.run_id, p.message});
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
      out_dir / "problems.csv", io::FormatCsv({"severity", "where", "run_id", "message"}, rows)));
  s.written.push_back(out_dir / "problems.csv");

  if (options.figures) {
    figure::RenderOptions ro;
    ro.formats = {figure::ImageFormat::kSvg};
    const figure::Figure f = ReplicateFigure(s);
    if (!f.panels.empty()) {
      auto rendered = figure::Render(f, out_dir / "figures/replicates", ro);
      if (rendered.ok())
        s.written.push_back(out_dir / "figures/replicates.svg");
      else
        s.problems.push_back({ProblemSeverity::kWarning, "figures/replicates.svg", "",
                              "replicate figure not drawn: " + rendered.status().message()});
    }
  }
  s.seconds = Seconds(t0);
  if (options.report) {
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(out_dir / "report.html", RenderSessionReport(s, options)));
    s.written.push_back(out_dir / "report.html");
  }
  return s;
}

}  // namespace soilbin::processing
