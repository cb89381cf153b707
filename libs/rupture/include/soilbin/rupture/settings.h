// The session settings file of soilbin-rupture (JSON, schema data_schema/rupture_settings.json):
// how the board is calibrated, the region of interest, the grid resolution, the surface fit,
// and how frames are picked from videos. Unknown keys are errors (they are usually typos).
#ifndef SOILBIN_RUPTURE_SETTINGS_H_
#define SOILBIN_RUPTURE_SETTINGS_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "soilbin/core/status.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/sharpness.h"

namespace soilbin::rupture {

struct Settings {
  imaging::FrameOptions frame;
  imaging::FrameSelectionOptions video;
  bool roi_given = false;  // Otherwise the ROI follows the ArUco layout.
  // False when the file gave no scale (mm_per_px then holds a placeholder that --calibration
  // scale must not use).
  bool scale_given = false;
  // The camera calibration file named in the settings (resolved against the settings file's
  // folder), empty for none; its model is in frame.calibration.camera.
  std::string camera_calibration;
};

// Parses the settings document; `source` names it in errors ("settings.json: roi.x_min_mm:
// expected a number").
Result<Settings> ParseSettings(const nlohmann::json& doc, const std::string& source);
Result<Settings> ReadSettings(const std::filesystem::path& path);

// The settings as JSON (written next to the results, for provenance).
nlohmann::json SettingsToJson(const Settings& s);

}  // namespace soilbin::rupture

#endif  // SOILBIN_RUPTURE_SETTINGS_H_
