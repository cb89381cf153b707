// The session settings file of soilbin-rupture (JSON, schema
// data_schema/rupture_settings.schema.json): how the board is calibrated, the region of interest,
// the grid resolution, the surface fit, and how frames are picked from videos. Unknown keys are
// errors (they are usually typos).
#ifndef SOILBIN_RUPTURE_SETTINGS_H_
#define SOILBIN_RUPTURE_SETTINGS_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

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

// Parses a settings text (JSON) through io's configuration loader (io/config_file.h): syntax,
// then data_schema/rupture_settings.schema.json (keys, types, ranges), then what a schema cannot
// say (the camera calibration file it names, the frame options' IsValid). `source` names the
// file in errors, which carry its line and column: "settings.json:7:20: aruco.min_markers:
// expected an integer ≥ 3, ≤ 4, found 2". Errors: kParseError (not JSON), kInvalidArgument (a
// schema violation, settings that contradict each other), the camera calibration file's own errors.
Result<Settings> ParseSettingsText(std::string_view text, const std::string& source);
// ParseSettingsText of the file at `path`.
Result<Settings> ReadSettings(const std::filesystem::path& path);

// The settings as JSON (written next to the results, for provenance).
nlohmann::json SettingsToJson(const Settings& s);

}  // namespace soilbin::rupture

#endif  // SOILBIN_RUPTURE_SETTINGS_H_
