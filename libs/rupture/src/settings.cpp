#include "soilbin/rupture/settings.h"

#include <fmt/format.h>

#include <set>

#include "soilbin/core/file_util.h"

namespace soilbin::rupture {
namespace {

using nlohmann::json;

Status CheckKeys(const json& obj, const std::string& where, const std::set<std::string>& allowed) {
  if (!obj.is_object()) return ParseError(fmt::format("{}: expected an object", where));
  for (const auto& [key, value] : obj.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return ParseError(
          fmt::format("{}: unknown key '{}' (expected one of: {})", where, key, list));
    }
  }
  return Status::Ok();
}

Status GetNumber(const json& obj, const char* key, const std::string& where, double* out) {
  if (!obj.contains(key)) return Status::Ok();
  if (!obj[key].is_number()) {
    return ParseError(
        fmt::format("{}.{}: expected a number, found {}", where, key, obj[key].dump()));
  }
  *out = obj[key].get<double>();
  return Status::Ok();
}

Status GetInt(const json& obj, const char* key, const std::string& where, int* out) {
  if (!obj.contains(key)) return Status::Ok();
  if (!obj[key].is_number_integer()) {
    return ParseError(
        fmt::format("{}.{}: expected an integer, found {}", where, key, obj[key].dump()));
  }
  *out = obj[key].get<int>();
  return Status::Ok();
}

}  // namespace

Result<Settings> ParseSettings(const json& doc, const std::string& source) {
  Settings s;
  SOILBIN_RETURN_IF_ERROR(
      CheckKeys(doc, source,
                {"$schema", "description", "calibration", "aruco", "checkerboard", "scale", "roi",
                 "px_per_mm", "surface", "segmentation", "video", "camera_calibration"}));
  auto& cal = s.frame.calibration;
  if (doc.contains("calibration")) {
    if (!doc["calibration"].is_string()) {
      return ParseError(
          fmt::format("{}: calibration: expected \"aruco\", \"checkerboard\" or "
                      "\"scale\"",
                      source));
    }
    const auto m = imaging::CalibrationMethodFromString(doc["calibration"].get<std::string>());
    if (!m) {
      return ParseError(fmt::format(
          "{}: calibration: expected \"aruco\", \"checkerboard\" or \"scale\", found {}", source,
          doc["calibration"].dump()));
    }
    cal.method = *m;
  }
  if (doc.contains("aruco")) {
    const json& a = doc["aruco"];
    const std::string w = source + ": aruco";
    SOILBIN_RETURN_IF_ERROR(CheckKeys(a, w,
                                      {"dictionary", "marker_side_mm", "marker_dx_mm",
                                       "marker_dy_mm", "min_markers", "detect_max_width_px"}));
    if (a.contains("dictionary") && a["dictionary"] != "DICT_4X4_50") {
      return ParseError(fmt::format("{}.dictionary: only \"DICT_4X4_50\" is supported, found {}", w,
                                    a["dictionary"].dump()));
    }
    SOILBIN_RETURN_IF_ERROR(GetNumber(a, "marker_side_mm", w, &cal.aruco.marker_side_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(a, "marker_dx_mm", w, &cal.aruco.marker_dx_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(a, "marker_dy_mm", w, &cal.aruco.marker_dy_mm));
    SOILBIN_RETURN_IF_ERROR(GetInt(a, "min_markers", w, &cal.aruco.min_markers));
    SOILBIN_RETURN_IF_ERROR(GetInt(a, "detect_max_width_px", w, &cal.aruco.detect_max_width_px));
  }
  if (doc.contains("checkerboard")) {
    const json& c = doc["checkerboard"];
    const std::string w = source + ": checkerboard";
    SOILBIN_RETURN_IF_ERROR(CheckKeys(c, w, {"inner_corners_x", "inner_corners_y", "square_mm"}));
    SOILBIN_RETURN_IF_ERROR(GetInt(c, "inner_corners_x", w, &cal.checkerboard.inner_corners_x));
    SOILBIN_RETURN_IF_ERROR(GetInt(c, "inner_corners_y", w, &cal.checkerboard.inner_corners_y));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "square_mm", w, &cal.checkerboard.square_mm));
  }
  if (doc.contains("scale")) {
    const json& c = doc["scale"];
    const std::string w = source + ": scale";
    SOILBIN_RETURN_IF_ERROR(CheckKeys(c, w, {"mm_per_px", "origin_u_px", "origin_v_px"}));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "mm_per_px", w, &cal.scale.mm_per_px));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "origin_u_px", w, &cal.scale.origin_u_px));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "origin_v_px", w, &cal.scale.origin_v_px));
  }
  s.frame.roi = imaging::DefaultRegionOfInterest(cal.aruco);
  if (doc.contains("roi")) {
    const json& r = doc["roi"];
    const std::string w = source + ": roi";
    SOILBIN_RETURN_IF_ERROR(CheckKeys(r, w, {"x_min_mm", "x_max_mm", "z_top_mm", "z_bottom_mm"}));
    SOILBIN_RETURN_IF_ERROR(GetNumber(r, "x_min_mm", w, &s.frame.roi.x_min_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(r, "x_max_mm", w, &s.frame.roi.x_max_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(r, "z_top_mm", w, &s.frame.roi.z_top_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(r, "z_bottom_mm", w, &s.frame.roi.z_bottom_mm));
    s.roi_given = true;
  }
  SOILBIN_RETURN_IF_ERROR(GetNumber(doc, "px_per_mm", source, &s.frame.px_per_mm));
  if (doc.contains("surface")) {
    const json& c = doc["surface"];
    const std::string w = source + ": surface";
    SOILBIN_RETURN_IF_ERROR(
        CheckKeys(c, w, {"mode", "side_fraction", "min_depth_mm", "refit_margin_mm"}));
    if (c.contains("mode")) {
      const auto m = c["mode"].is_string()
                         ? profile::SurfaceModeFromString(c["mode"].get<std::string>())
                         : std::nullopt;
      if (!m) {
        return ParseError(fmt::format("{}.mode: expected \"fit-sides\" or \"endpoints\", found {}",
                                      w, c["mode"].dump()));
      }
      s.frame.rupture.surface_mode = *m;
    }
    SOILBIN_RETURN_IF_ERROR(
        GetNumber(c, "side_fraction", w, &s.frame.rupture.surface.side_fraction));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "min_depth_mm", w, &s.frame.rupture.min_depth_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "refit_margin_mm", w, &s.frame.rupture.refit_margin_mm));
  }
  if (doc.contains("segmentation")) {
    const json& c = doc["segmentation"];
    const std::string w = source + ": segmentation";
    auto& g = s.frame.segmentation;
    SOILBIN_RETURN_IF_ERROR(CheckKeys(
        c, w,
        {"blur_mm", "texture_window_mm", "chroma_weight", "texture_weight", "morph_mm",
         "min_soil_run_mm", "refine_window_mm", "max_board_texture", "max_board_chroma"}));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "blur_mm", w, &g.blur_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "texture_window_mm", w, &g.texture_window_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "chroma_weight", w, &g.chroma_weight));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "texture_weight", w, &g.texture_weight));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "morph_mm", w, &g.morph_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "min_soil_run_mm", w, &g.min_soil_run_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "refine_window_mm", w, &g.refine_window_mm));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "max_board_texture", w, &g.max_board_texture));
    SOILBIN_RETURN_IF_ERROR(GetNumber(c, "max_board_chroma", w, &g.max_board_chroma));
  }
  if (doc.contains("video")) {
    const json& c = doc["video"];
    const std::string w = source + ": video";
    SOILBIN_RETURN_IF_ERROR(CheckKeys(c, w, {"frames", "min_separation_frames", "stride"}));
    SOILBIN_RETURN_IF_ERROR(GetInt(c, "frames", w, &s.video.num_frames));
    SOILBIN_RETURN_IF_ERROR(GetInt(c, "min_separation_frames", w, &s.video.min_separation_frames));
    SOILBIN_RETURN_IF_ERROR(GetInt(c, "stride", w, &s.video.stride));
  }
  if (doc.contains("camera_calibration")) {
    if (!doc["camera_calibration"].is_string()) {
      return ParseError(fmt::format(
          "{}: camera_calibration: expected the path of a camera calibration file, found {}",
          source, doc["camera_calibration"].dump()));
    }
    std::filesystem::path p = doc["camera_calibration"].get<std::string>();
    if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
    auto camera = imaging::ReadCameraModel(p);
    if (!camera.ok()) return camera.status().WithContext(source + ": camera_calibration");
    cal.camera = *camera;
    s.camera_calibration = p.string();
  }
  std::string error;
  // The scale method needs mm_per_px only when it is the method in use.
  s.scale_given = cal.scale.mm_per_px > 0;
  if (cal.method != imaging::CalibrationMethod::kManualScale && cal.scale.mm_per_px == 0) {
    cal.scale.mm_per_px = 1.0;  // Unused placeholder that keeps IsValid meaningful.
  }
  if (!s.frame.IsValid(&error)) return InvalidArgumentError(fmt::format("{}: {}", source, error));
  if (!s.video.IsValid(&error)) {
    return InvalidArgumentError(fmt::format("{}: video: {}", source, error));
  }
  return s;
}

Result<Settings> ReadSettings(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  return ParseSettings(doc, path.string());
}

json SettingsToJson(const Settings& s) {
  const auto& c = s.frame.calibration;
  json j;
  j["calibration"] = imaging::ToString(c.method);
  j["aruco"] = {{"dictionary", "DICT_4X4_50"},
                {"marker_side_mm", c.aruco.marker_side_mm},
                {"marker_dx_mm", c.aruco.marker_dx_mm},
                {"marker_dy_mm", c.aruco.marker_dy_mm},
                {"min_markers", c.aruco.min_markers}};
  j["checkerboard"] = {{"inner_corners_x", c.checkerboard.inner_corners_x},
                       {"inner_corners_y", c.checkerboard.inner_corners_y},
                       {"square_mm", c.checkerboard.square_mm}};
  if (c.method == imaging::CalibrationMethod::kManualScale) {
    j["scale"] = {{"mm_per_px", c.scale.mm_per_px},
                  {"origin_u_px", c.scale.origin_u_px},
                  {"origin_v_px", c.scale.origin_v_px}};
  }
  const auto& r = s.frame.roi;
  j["roi"] = {{"x_min_mm", r.x_min_mm},
              {"x_max_mm", r.x_max_mm},
              {"z_top_mm", r.z_top_mm},
              {"z_bottom_mm", r.z_bottom_mm}};
  j["px_per_mm"] = s.frame.px_per_mm;
  if (!s.camera_calibration.empty()) j["camera_calibration"] = s.camera_calibration;
  j["surface"] = {{"mode", profile::ToString(s.frame.rupture.surface_mode)},
                  {"side_fraction", s.frame.rupture.surface.side_fraction},
                  {"min_depth_mm", s.frame.rupture.min_depth_mm},
                  {"refit_margin_mm", s.frame.rupture.refit_margin_mm}};
  j["video"] = {{"frames", s.video.num_frames},
                {"min_separation_frames", s.video.min_separation_frames},
                {"stride", s.video.stride}};
  return j;
}

}  // namespace soilbin::rupture
