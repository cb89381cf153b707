// The subcommands of soilbin-rupture, as library calls: each takes its typed flags (registered
// with Boost.Program_options by apps/soilbin-rupture through libs/cli) and returns the Status
// that the tool turns into its exit code. Every flag and output is documented in
// docs/soilbin-rupture.md.
#ifndef SOILBIN_RUPTURE_COMMANDS_H_
#define SOILBIN_RUPTURE_COMMANDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::rupture {

inline constexpr char kTool[] = "soilbin-rupture";

// analyze: frames, videos or folders of frames -> frames.csv, runs.csv, results.json,
// boundaries/, overlays/ (contact sheets per run) in output_dir.
struct AnalyzeFlags {
  std::vector<std::string> inputs;
  std::string settings;
  std::string output_dir;
  std::string calibration;  // Overrides the settings' method: aruco, checkerboard or scale.
  double mm_per_px = 0.0;
  double px_per_mm = 0.0;
  int video_frames = 0;
  int jobs = 0;  // 0: all cores.
  std::string run_name = "frames";
  bool no_overlays = false;
  int overlay_width = 1600;
};
Status RunAnalyze(const AnalyzeFlags& flags);

// profile: manually digitised boundaries (CSV x_mm,z_mm or ImageJ XY) -> profiles.csv,
// profiles.json, boundaries/.
struct ProfileFlags {
  std::vector<std::string> inputs;
  std::string output_dir;
  std::string format = "auto";
  double imagej_mm_per_unit = 1.0;
  bool imagej_y_up = false;
  std::string surface = "fit-sides";
  double side_fraction = 0.2;
};
Status RunProfile(const ProfileFlags& flags);

// synth: synthetic frames with known truth (imaging::SyntheticFrameSet) -> frames, truth.csv,
// settings.json, optionally a video and checkerboard frames for calibrate-camera.
struct SynthFlags {
  std::string output_dir;
  int count = 4;
  int width = 1600;
  int height = 1067;
  std::uint32_t seed = 1;
  double max_tilt_deg = 20.0;
  double area_min = 2000.0;
  double area_max = 9000.0;
  int jpeg_quality = 88;
  std::string format = "jpg";
  std::string video;
  std::string prefix = "frame";
  std::string cases = "clean";
  int camera_frames = 0;
  std::string camera_board = "checkerboard";  // Or "charuco" (the default 12 x 8 layout).
};
Status RunSynth(const SynthFlags& flags);

// calibrate-camera: checkerboard or ChArUco frames -> the camera calibration file (JSON).
struct CameraFlags {
  std::vector<std::string> inputs;
  std::string output;
  std::string board = "checkerboard";  // Or "charuco".
  int inner_x = 9;                     // Checkerboard.
  int inner_y = 6;
  int squares_x = 12;  // ChArUco.
  int squares_y = 8;
  double square_mm = 25.0;
  double marker_mm = 0.0;  // ChArUco marker side; 0: 3/4 of the square.
  bool fit_k3 = false;
};
Status RunCalibrateCamera(const CameraFlags& flags);

}  // namespace soilbin::rupture

#endif  // SOILBIN_RUPTURE_COMMANDS_H_
