#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "output_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/profile/profile_io.h"
#include "soilbin/profile/rupture.h"
#include "soilbin/rupture/commands.h"

namespace soilbin::rupture {

namespace fs = std::filesystem;
using internal::CsvField;
using internal::Fmt;
using internal::JsonNumber;
using internal::MeanSd;
using internal::RuptureJson;
using internal::SafeName;
using internal::Stats;
using nlohmann::json;

Status RunProfile(const ProfileFlags& f) {
  if (f.inputs.empty()) return InvalidArgumentError("no boundary files given");
  if (f.format != "auto" && f.format != "csv" && f.format != "imagej") {
    return InvalidArgumentError(
        fmt::format("--format: expected auto, csv or imagej, got '{}'", f.format));
  }
  profile::RuptureOptions ro;
  const auto mode = profile::SurfaceModeFromString(f.surface);
  if (!mode) {
    return InvalidArgumentError(
        fmt::format("--surface: expected fit-sides or endpoints, got '{}'", f.surface));
  }
  ro.surface_mode = *mode;
  ro.surface.side_fraction = f.side_fraction;
  std::string error;
  if (!ro.IsValid(&error)) return InvalidArgumentError(error);
  profile::ImageJOptions ij;
  ij.mm_per_unit = f.imagej_mm_per_unit;
  ij.y_down = !f.imagej_y_up;
  if (!ij.IsValid(&error)) return InvalidArgumentError("--imagej-mm-per-unit: " + error);

  const fs::path out(f.output_dir);
  std::string csv =
      "file,format,status,error,area_mm2,area_sd_mm2,width_mm,depth_mm,x_left_mm,x_right_mm,"
      "surface_intercept_mm,surface_slope,points\n";
  json files = json::array();
  std::vector<double> areas;
  int failed = 0;
  for (const std::string& in : f.inputs) {
    std::string fmt_used = f.format;
    if (fmt_used == "auto") {
      fmt_used = ToLower(fs::path(in).extension().string()) == ".csv" ? "csv" : "imagej";
    }
    Result<std::vector<profile::ProfilePoint>> pts =
        fmt_used == "csv" ? profile::ReadProfileCsv(in) : profile::ReadImageJCoordinates(in, ij);
    Result<profile::RuptureSummary> r = pts.ok() ? profile::AnalyzeRupture(*pts, ro)
                                                 : Result<profile::RuptureSummary>(pts.status());
    Status st = r.ok() ? Status::Ok() : (pts.ok() ? r.status().WithContext(in) : r.status());
    json fj = {{"file", in}, {"format", fmt_used}, {"status", st.ok() ? "ok" : "error"}};
    if (st.ok()) {
      areas.push_back(r->area_mm2);
      fj["rupture"] = RuptureJson(*r);
      const std::string name = SafeName(fs::path(in).stem().string()) + "_boundary.csv";
      SOILBIN_RETURN_IF_ERROR(
          WriteFileAtomically(out / "boundaries" / name, profile::FormatProfileCsv(r->boundary)));
      fj["boundary_csv"] = (fs::path("boundaries") / name).string();
      LogInfo("{}: {}", in, r->BriefReport());
    } else {
      ++failed;
      fj["error"] = st.ToString();
      LogError("{}", st.ToString());
    }
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(in), fmt_used,
                       st.ok() ? "ok" : "error", st.ok() ? "" : CsvField(st.ToString()),
                       st.ok() ? Fmt(r->area_mm2, 3) : "", st.ok() ? Fmt(r->area_sd_mm2, 3) : "",
                       st.ok() ? Fmt(r->width_mm, 3) : "", st.ok() ? Fmt(r->depth_mm, 3) : "",
                       st.ok() ? Fmt(r->x_left_mm, 3) : "", st.ok() ? Fmt(r->x_right_mm, 3) : "",
                       st.ok() ? Fmt(r->surface.intercept_mm, 3) : "",
                       st.ok() ? Fmt(r->surface.slope, 6) : "",
                       pts.ok() ? std::to_string(pts->size()) : "");
    files.push_back(fj);
  }
  const Stats a = MeanSd(areas);
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "profiles.csv", csv));
  json doc = {
      {"tool", kTool},  {"version", VersionString()},          {"surface_mode", f.surface},
      {"files", files}, {"area_mean_mm2", JsonNumber(a.mean)}, {"area_sd_mm2", JsonNumber(a.sd)},
      {"files_ok", a.n}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "profiles.json", doc.dump(2) + "\n"));
  if (failed > 0) {
    return DataError(fmt::format("{} of {} boundary file(s) failed; the others were analysed",
                                 failed, f.inputs.size()));
  }
  return Status::Ok();
}

}  // namespace soilbin::rupture
