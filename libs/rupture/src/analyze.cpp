#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "output_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/version.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/frame_batch.h"
#include "soilbin/imaging/sharpness.h"
#include "soilbin/profile/profile_io.h"
#include "soilbin/rupture/commands.h"
#include "soilbin/rupture/settings.h"

namespace soilbin::rupture {
namespace {

namespace fs = std::filesystem;
using internal::CsvField;
using internal::Fmt;
using internal::JsonNumber;
using internal::MeanSd;
using internal::RuptureJson;
using internal::SafeName;
using internal::Stats;
using nlohmann::json;

// One frame to analyse: a file, or a frame already decoded from a video.
struct FrameJob {
  std::string run;
  std::string frame;   // Name within the run (file stem or "<video>_f<index>").
  std::string source;  // The input path.
  int video_index = -1;
  double video_time_s = 0.0;
  double sharpness = std::nan("");
  cv::Mat image;  // Set for video frames; files are read by the worker.

  FrameJob(std::string r, std::string f, std::string s)
      : run(std::move(r)), frame(std::move(f)), source(std::move(s)) {}
};

Result<std::vector<FrameJob>> CollectJobs(const AnalyzeFlags& f,
                                          const imaging::FrameSelectionOptions& video) {
  std::vector<FrameJob> jobs;
  std::map<std::string, int> run_names;
  auto unique_run = [&](std::string name) {
    name = SafeName(name);
    const int k = run_names[name]++;
    return k == 0 ? name : fmt::format("{}_{}", name, k + 1);
  };
  std::vector<std::string> loose;
  for (const std::string& in : f.inputs) {
    const fs::path p(in);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        if (e.is_regular_file() && imaging::IsImagePath(e.path())) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      if (files.empty()) {
        return NotFoundError(fmt::format("{}: no .jpg, .jpeg or .png frames in the folder", in));
      }
      const std::string run = unique_run(p.filename().empty() ? p.parent_path().filename().string()
                                                              : p.filename().string());
      for (const auto& file : files) {
        jobs.emplace_back(run, SafeName(file.stem().string()), file.string());
      }
    } else if (imaging::IsVideoPath(p)) {
      // Videos are decoded here (sequentially); the frames are then analysed in parallel.
      auto picked = imaging::SelectSharpestFrames(p, video);
      const std::string run = unique_run(p.stem().string());
      if (!picked.ok()) {
        FrameJob j{run, SafeName(p.stem().string()), in};
        j.video_index = -2;  // Marks a video that could not be read.
        j.frame = "video";
        jobs.push_back(j);
        LogError("{}", picked.status().ToString());
        continue;
      }
      for (auto& sf : *picked) {
        FrameJob j{run, fmt::format("{}_f{:06d}", SafeName(p.stem().string()), sf.index), in};
        j.video_index = sf.index;
        j.video_time_s = sf.time_s;
        j.sharpness = sf.sharpness;
        j.image = std::move(sf.image);
        LogInfo("{}: picked frame {} (t = {:.2f} s, sharpness {:.0f})", in, sf.index, sf.time_s,
                sf.sharpness);
        jobs.push_back(std::move(j));
      }
    } else if (imaging::IsImagePath(p) || fs::exists(p, ec)) {
      loose.push_back(in);
    } else {
      // A missing file still becomes a (failed) frame so the other frames go on.
      loose.push_back(in);
    }
  }
  if (!loose.empty()) {
    const std::string run = unique_run(f.run_name);
    std::map<std::string, int> seen;
    for (const auto& in : loose) {
      std::string name = SafeName(fs::path(in).stem().string());
      if (seen[name]++) name += fmt::format("_{}", seen[name]);
      jobs.emplace_back(run, name, in);
    }
  }
  return jobs;
}

}  // namespace

Status RunAnalyze(const AnalyzeFlags& f) {
  if (f.inputs.empty()) return InvalidArgumentError("no input frames, videos or folders given");
  Settings settings;
  if (!f.settings.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(settings, ReadSettings(f.settings));
  } else if (f.calibration != "scale") {
    return InvalidArgumentError(
        "--settings is required (marker layout and sizes), unless --calibration scale with "
        "--mm-per-px");
  }
  auto& cal = settings.frame.calibration;
  if (!f.calibration.empty()) {
    const auto m = imaging::CalibrationMethodFromString(f.calibration);
    if (!m) {
      return InvalidArgumentError(fmt::format(
          "--calibration: expected aruco, checkerboard or scale, got '{}'", f.calibration));
    }
    cal.method = *m;
  }
  if (f.mm_per_px != 0.0) {
    cal.scale.mm_per_px = f.mm_per_px;
    settings.scale_given = true;
  }
  if (cal.method == imaging::CalibrationMethod::kManualScale && !settings.scale_given) {
    return InvalidArgumentError(
        "--calibration scale needs a scale: give --mm-per-px or calibration.scale.mm_per_px in "
        "the settings file");
  }
  if (f.px_per_mm != 0.0) settings.frame.px_per_mm = f.px_per_mm;
  if (f.video_frames != 0) settings.video.num_frames = f.video_frames;
  std::string error;
  if (!settings.frame.IsValid(&error)) return InvalidArgumentError(error);
  if (!settings.video.IsValid(&error)) return InvalidArgumentError(error);
  if (f.overlay_width < 100) return InvalidArgumentError("--overlay-width must be >= 100");
  const int jobs_n =
      f.jobs > 0 ? f.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  SOILBIN_ASSIGN_OR_RETURN(std::vector<FrameJob> jobs, CollectJobs(f, settings.video));
  const fs::path out(f.output_dir);
  LogInfo("{} frame(s) in {} run(s), {} worker(s)", jobs.size(),
          std::set<std::string>([&] {
            std::set<std::string> s;
            for (auto& j : jobs) s.insert(j.run);
            return s;
          }())
              .size(),
          jobs_n);

  // Every frame through the one frame pipeline (imaging/frame_batch.h), in parallel; each
  // writes its own boundary, profile and overlay files.
  std::vector<imaging::FrameInput> inputs;
  for (const FrameJob& job : jobs) {
    imaging::FrameInput in;
    in.path = job.source;
    in.image = job.image;
    in.where =
        job.video_index >= 0 ? fmt::format("{} frame {}", job.source, job.video_index) : job.source;
    in.label = fmt::format("{} / {}", job.run, job.frame);
    if (job.video_index == -2) {
      in.error = DataError(fmt::format("{}: cannot read frames from the video", in.where));
    }
    inputs.push_back(std::move(in));
  }
  for (auto& j : jobs) j.image.release();  // The inputs hold the decoded video frames now.
  imaging::FrameBatchOptions batch;
  batch.jobs = jobs_n;
  if (!f.no_overlays) {
    batch.overlay_width_px = f.overlay_width;
    batch.thumbnail_width_px = 480;
  }
  batch.progress_label = "frames";
  const std::vector<imaging::FrameResult> results = imaging::AnalyzeFrames(
      inputs, settings.frame, batch,
      [&](std::size_t i, const cv::Mat& overlay, const imaging::FrameResult& res) -> Status {
        const fs::path stem = fs::path(jobs[i].run) / jobs[i].frame;
        if (res.summary.rupture) {
          SOILBIN_RETURN_IF_ERROR(
              WriteFileAtomically(out / "boundaries" / (stem.string() + "_boundary.csv"),
                                  profile::FormatProfileCsv(res.summary.rupture->boundary)));
          if (res.summary.extraction) {
            SOILBIN_RETURN_IF_ERROR(
                WriteFileAtomically(out / "boundaries" / (stem.string() + "_profile.csv"),
                                    profile::FormatProfileCsv(res.summary.extraction->profile)));
          }
        }
        if (overlay.empty()) return Status::Ok();
        return imaging::WriteImageAtomically(out / "overlays" / (stem.string() + ".jpg"), overlay,
                                             88);
      });
  for (std::size_t i = 0; i < results.size(); ++i) {
    const imaging::FrameResult& res = results[i];
    if (!res.status.ok()) {
      LogError("{}", res.status.ToString());
    } else if (res.summary.rupture) {
      LogDebug("{}: {} ({:.2f} s)", inputs[i].where, res.summary.rupture->BriefReport(),
               res.summary.seconds);
    }
  }

  // Per-frame table, per-run table, JSON, contact sheets.
  std::string frames_csv =
      "run,frame,source,video_frame,video_time_s,sharpness,status,error,area_mm2,area_sd_mm2,"
      "width_mm,depth_mm,x_left_mm,x_right_mm,x_deepest_mm,surface_intercept_mm,surface_slope,"
      "surface_residual_sd_mm,calibration,markers_found,reprojection_rms_px,mm_per_px,"
      "image_width_px,image_height_px,seconds,flags,notes,camera_calibration\n";
  json runs_json = json::object();
  std::vector<std::string> run_order;
  std::map<std::string, std::vector<std::size_t>> by_run;
  int failed = 0, flagged = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!by_run.count(jobs[i].run)) run_order.push_back(jobs[i].run);
    by_run[jobs[i].run].push_back(i);
  }
  std::string runs_csv =
      "run,frames,frames_ok,area_mean_mm2,area_sd_mm2,width_mean_mm,width_sd_mm,depth_mean_mm,"
      "depth_sd_mm\n";
  json runs_array = json::array();
  for (const std::string& run : run_order) {
    std::vector<double> areas, widths, depths;
    json frames = json::array();
    std::vector<cv::Mat> tiles;
    std::vector<std::string> labels;
    for (std::size_t i : by_run[run]) {
      const FrameJob& j = jobs[i];
      const imaging::FrameResult& r = results[i];
      const auto& s = r.summary;
      const bool ok = r.status.ok();
      const bool is_flagged = !ok && s.flagged() && s.rupture &&
                              r.status.message().find("frame flagged:") != std::string::npos;
      if (!ok) ++(is_flagged ? flagged : failed);
      const char* status_text = ok ? "ok" : (is_flagged ? "flagged" : "error");
      std::string flags_text, notes_text;
      for (auto fl : s.flags)
        flags_text += (flags_text.empty() ? "" : " ") + std::string(imaging::ToString(fl));
      for (const auto& n : s.notes) notes_text += (notes_text.empty() ? "" : " | ") + n;
      std::vector<int> ids;
      for (const auto& m : s.calibration ? s.calibration->markers : s.markers_seen) {
        ids.push_back(m.id);
      }
      std::sort(ids.begin(), ids.end());
      std::string markers;
      for (int id : ids) markers += (markers.empty() ? "" : " ") + std::to_string(id);
      // Flagged frames keep their numbers in the tables, but not in the run's mean.
      const profile::RuptureSummary* rr = (ok || is_flagged) && s.rupture ? &*s.rupture : nullptr;
      if (rr && ok) {
        areas.push_back(rr->area_mm2);
        widths.push_back(rr->width_mm);
        depths.push_back(rr->depth_mm);
      }
      frames_csv += fmt::format(
          "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
          CsvField(run), CsvField(j.frame), CsvField(j.source),
          j.video_index >= 0 ? std::to_string(j.video_index) : "",
          j.video_index >= 0 ? Fmt(j.video_time_s, 3) : "", Fmt(j.sharpness, 1), status_text,
          ok ? "" : CsvField(r.status.ToString()), rr ? Fmt(rr->area_mm2, 2) : "",
          rr ? Fmt(rr->area_sd_mm2, 2) : "", rr ? Fmt(rr->width_mm, 3) : "",
          rr ? Fmt(rr->depth_mm, 3) : "", rr ? Fmt(rr->x_left_mm, 3) : "",
          rr ? Fmt(rr->x_right_mm, 3) : "", rr ? Fmt(rr->x_deepest_mm, 3) : "",
          rr ? Fmt(rr->surface.intercept_mm, 3) : "", rr ? Fmt(rr->surface.slope, 6) : "",
          rr ? Fmt(rr->surface.residual_sd_mm, 4) : "",
          s.calibration ? imaging::ToString(s.calibration->method) : "", CsvField(markers),
          s.calibration ? Fmt(s.calibration->reprojection_rms_px, 3) : "",
          s.calibration ? Fmt(s.calibration->mm_per_px, 5) : "",
          s.image_width_px ? std::to_string(s.image_width_px) : "",
          s.image_height_px ? std::to_string(s.image_height_px) : "", Fmt(s.seconds, 3),
          CsvField(flags_text), CsvField(notes_text), CsvField(settings.camera_calibration));
      json fj = {{"frame", j.frame},
                 {"source", j.source},
                 {"status", status_text},
                 {"seconds", s.seconds}};
      if (!s.flags.empty()) {
        json fl = json::array();
        for (auto f2 : s.flags) fl.push_back(imaging::ToString(f2));
        fj["flags"] = fl;
      }
      if (!s.notes.empty()) fj["notes"] = s.notes;
      if (!ok) fj["error"] = r.status.ToString();
      if (j.video_index >= 0) {
        fj["video"] = {
            {"frame", j.video_index}, {"time_s", j.video_time_s}, {"sharpness", j.sharpness}};
      }
      if (s.calibration) {
        std::string used;
        for (int id : s.calibration->marker_ids_used)
          used += (used.empty() ? "" : " ") + std::to_string(id);
        fj["calibration"] = {{"method", imaging::ToString(s.calibration->method)},
                             {"markers", markers},
                             {"markers_used", used},
                             {"poor_fit_limit_px", s.calibration->poor_fit_limit_px},
                             {"lens_corrected", s.calibration->camera.has_value()},
                             {"reprojection_rms_px", s.calibration->reprojection_rms_px},
                             {"mm_per_px", s.calibration->mm_per_px}};
      }
      if (rr) {
        fj["rupture"] = RuptureJson(*rr);
        fj["boundary_csv"] = (fs::path("boundaries") / run / (j.frame + "_boundary.csv")).string();
      }
      if (!f.no_overlays && !r.thumbnail.empty()) {
        fj["overlay"] = (fs::path("overlays") / run / (j.frame + ".jpg")).string();
        tiles.push_back(r.thumbnail);
        labels.push_back(j.frame + (ok ? fmt::format("  {:.0f} mm2", rr->area_mm2)
                                       : (is_flagged ? "  FLAGGED" : "  ERROR")));
      }
      frames.push_back(fj);
    }
    const Stats a = MeanSd(areas), w = MeanSd(widths), d = MeanSd(depths);
    runs_csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", CsvField(run), by_run[run].size(), a.n,
                            Fmt(a.mean, 2), Fmt(a.sd, 2), Fmt(w.mean, 3), Fmt(w.sd, 3),
                            Fmt(d.mean, 3), Fmt(d.sd, 3));
    json rj = {{"run", run},
               {"frames", by_run[run].size()},
               {"frames_ok", a.n},
               {"area_mean_mm2", JsonNumber(a.mean)},
               {"area_sd_mm2", JsonNumber(a.sd)},
               {"width_mean_mm", JsonNumber(w.mean)},
               {"width_sd_mm", JsonNumber(w.sd)},
               {"depth_mean_mm", JsonNumber(d.mean)},
               {"depth_sd_mm", JsonNumber(d.sd)},
               {"frame_results", frames}};
    if (!tiles.empty()) {
      const cv::Mat sheet = imaging::ContactSheet(tiles, labels, 480, 4);
      const fs::path sheet_path = out / "overlays" / (run + "_contact.jpg");
      SOILBIN_RETURN_IF_ERROR(imaging::WriteImageAtomically(sheet_path, sheet, 85));
      rj["contact_sheet"] = (fs::path("overlays") / (run + "_contact.jpg")).string();
    }
    if (a.n > 0) {
      LogInfo(
          "run {}: {} of {} frames, area {:.0f} ± {:.0f} mm² (mean ± SD), width {:.1f} mm, "
          "depth {:.1f} mm",
          run, a.n, by_run[run].size(), a.mean, std::isfinite(a.sd) ? a.sd : 0.0, w.mean, d.mean);
    }
    runs_array.push_back(rj);
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "frames.csv", frames_csv));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "runs.csv", runs_csv));
  json doc = {
      {"tool", kTool},         {"version", VersionString()}, {"settings", SettingsToJson(settings)},
      {"frames", jobs.size()}, {"frames_failed", failed},    {"frames_flagged", flagged},
      {"runs", runs_array}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "results.json", doc.dump(2) + "\n"));
  if (failed + flagged > 0) {
    return DataError(fmt::format(
        "{} of {} frame(s) failed and {} were flagged (see {}); the others were analysed", failed,
        jobs.size(), flagged, (out / "frames.csv").string()));
  }
  LogInfo("{} frame(s) analysed; results in {}", jobs.size(), out.string());
  return Status::Ok();
}

}  // namespace soilbin::rupture
