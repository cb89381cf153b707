#include "soilbin/rupture/settings.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>

#include "schemas/rupture_settings_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/io/config_file.h"

namespace soilbin::rupture {
namespace {

using nlohmann::json;

constexpr const char* kSchemaName = "data_schema/rupture_settings.schema.json";

// The schema has checked every key, type and range: these only copy what is there.
void GetNumber(const json& obj, const char* key, double* out) {
  if (obj.contains(key)) *out = obj[key].get<double>();
}

// An integer the schema has accepted may still be past the range of an int (the schema gives
// most of them no upper bound).
Status GetInt(const io::ConfigDocument& d, const json& obj, const std::string& pointer,
              const char* key, int* out) {
  if (!obj.contains(key)) return Status::Ok();
  const json& v = obj[key];
  const bool fits = v.is_number_unsigned()
                        ? v.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                        : v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              v.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) {
    return ParseError(
        d.Message(pointer + "/" + key, fmt::format("expected an integer of at most {}, found {}",
                                                   std::numeric_limits<int>::max(), v.dump())));
  }
  *out = v.get<int>();
  return Status::Ok();
}

// The settings from a document the schema has accepted.
Result<Settings> ReadValidated(const io::ConfigDocument& d) {
  const json& doc = d.root;
  const std::string& source = d.source;
  Settings s;
  auto& cal = s.frame.calibration;
  if (doc.contains("calibration")) {
    cal.method = *imaging::CalibrationMethodFromString(doc["calibration"].get<std::string>());
  }
  if (doc.contains("aruco")) {
    const json& a = doc["aruco"];
    GetNumber(a, "marker_side_mm", &cal.aruco.marker_side_mm);
    GetNumber(a, "marker_dx_mm", &cal.aruco.marker_dx_mm);
    GetNumber(a, "marker_dy_mm", &cal.aruco.marker_dy_mm);
    SOILBIN_RETURN_IF_ERROR(GetInt(d, a, "/aruco", "min_markers", &cal.aruco.min_markers));
    SOILBIN_RETURN_IF_ERROR(
        GetInt(d, a, "/aruco", "detect_max_width_px", &cal.aruco.detect_max_width_px));
  }
  if (doc.contains("checkerboard")) {
    const json& c = doc["checkerboard"];
    SOILBIN_RETURN_IF_ERROR(
        GetInt(d, c, "/checkerboard", "inner_corners_x", &cal.checkerboard.inner_corners_x));
    SOILBIN_RETURN_IF_ERROR(
        GetInt(d, c, "/checkerboard", "inner_corners_y", &cal.checkerboard.inner_corners_y));
    GetNumber(c, "square_mm", &cal.checkerboard.square_mm);
  }
  if (doc.contains("scale")) {
    const json& c = doc["scale"];
    GetNumber(c, "mm_per_px", &cal.scale.mm_per_px);
    GetNumber(c, "origin_u_px", &cal.scale.origin_u_px);
    GetNumber(c, "origin_v_px", &cal.scale.origin_v_px);
  }
  s.frame.roi = imaging::DefaultRegionOfInterest(cal.aruco);
  if (doc.contains("roi")) {
    const json& r = doc["roi"];
    GetNumber(r, "x_min_mm", &s.frame.roi.x_min_mm);
    GetNumber(r, "x_max_mm", &s.frame.roi.x_max_mm);
    GetNumber(r, "z_top_mm", &s.frame.roi.z_top_mm);
    GetNumber(r, "z_bottom_mm", &s.frame.roi.z_bottom_mm);
    s.roi_given = true;
  }
  GetNumber(doc, "px_per_mm", &s.frame.px_per_mm);
  if (doc.contains("surface")) {
    const json& c = doc["surface"];
    if (c.contains("mode")) {
      s.frame.rupture.surface_mode = *profile::SurfaceModeFromString(c["mode"].get<std::string>());
    }
    GetNumber(c, "side_fraction", &s.frame.rupture.surface.side_fraction);
    GetNumber(c, "min_depth_mm", &s.frame.rupture.min_depth_mm);
    GetNumber(c, "refit_margin_mm", &s.frame.rupture.refit_margin_mm);
  }
  if (doc.contains("segmentation")) {
    const json& c = doc["segmentation"];
    auto& g = s.frame.segmentation;
    GetNumber(c, "blur_mm", &g.blur_mm);
    GetNumber(c, "texture_window_mm", &g.texture_window_mm);
    GetNumber(c, "chroma_weight", &g.chroma_weight);
    GetNumber(c, "texture_weight", &g.texture_weight);
    GetNumber(c, "morph_mm", &g.morph_mm);
    GetNumber(c, "min_soil_run_mm", &g.min_soil_run_mm);
    GetNumber(c, "refine_window_mm", &g.refine_window_mm);
    GetNumber(c, "max_board_texture", &g.max_board_texture);
    GetNumber(c, "max_board_chroma", &g.max_board_chroma);
  }
  if (doc.contains("video")) {
    const json& c = doc["video"];
    SOILBIN_RETURN_IF_ERROR(GetInt(d, c, "/video", "frames", &s.video.num_frames));
    SOILBIN_RETURN_IF_ERROR(
        GetInt(d, c, "/video", "min_separation_frames", &s.video.min_separation_frames));
    SOILBIN_RETURN_IF_ERROR(GetInt(d, c, "/video", "stride", &s.video.stride));
  }
  if (doc.contains("camera_calibration")) {
    std::filesystem::path p = doc["camera_calibration"].get<std::string>();
    if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
    auto camera = imaging::ReadCameraModel(p);
    if (!camera.ok()) return camera.status().WithContext(d.Where("/camera_calibration"));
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

}  // namespace

Result<Settings> ParseSettingsText(std::string_view text, const std::string& source) {
  io::ValidateOptions validate;
  validate.schema_name = kSchemaName;
  // An invalid settings value is a usage error (exit 2, docs/soilbin-rupture.md), as the frame
  // options' IsValid has always made it; a syntax error stays a parse error (exit 1).
  validate.code = StatusCode::kInvalidArgument;
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::LoadConfig(text, source, schemas::kRuptureSettingsSchema, validate,
                                          io::ConfigSyntax::kJson));
  return ReadValidated(doc);
}

Result<Settings> ReadSettings(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseSettingsText(text, path.string());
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
