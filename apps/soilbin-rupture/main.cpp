// soilbin-rupture: rupture boundary and area of a furrow cross-section from photographs.
//
//   soilbin-rupture analyze --settings S.json --output-dir out FRAME.jpg | VIDEO.mp4 | FOLDER ...
//   soilbin-rupture profile --output-dir out BOUNDARY.csv | IMAGEJ.txt ...
//   soilbin-rupture synth --output-dir frames --count 6
//   soilbin-rupture calibrate-camera --output camera.json CHECKERBOARD_FRAMES...
//
// The subcommands (their flags are declared in flags.cpp); the commands are libs/rupture
// (commands.h). Every flag is documented in docs/soilbin-rupture.md, the lab protocol in
// docs/rupture-protocol.md.
#include <boost/program_options.hpp>
#include <functional>
#include <string>

#include "flags.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/rupture/commands.h"

namespace soilbin {
namespace {

using rupture_tool::Describe;
using rupture_tool::Flags;

namespace po = boost::program_options;
using rupture::kTool;

// `soilbin-rupture COMMAND`: its flags (ParseSubcommand) under its own --help caption; errors
// under the tool's name.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv,
            const std::function<Status(const Flags&)>& run) {
  Flags f;
  return cli::ParseSubcommand(
      kTool, command, argc, argv, {"analyze", "profile", "synth", "calibrate-camera"},
      [&](const std::string& c, po::options_description* d,
          po::positional_options_description* pos) { Describe(c, d, pos, &f); },
      [&] { return run(f); }, {.caption = caption, .prefix = kTool});
}

int AnalyzeMain(int argc, char** argv) {
  return SubMain(
      "analyze",
      "soilbin-rupture analyze [options] INPUT...\n"
      "Rupture area, width and depth from photographs of the furrow cross-section against the\n"
      "profile board. INPUT: a JPEG/PNG frame, a video (.mp4 .avi .mov .mkv .m4v: the sharpest\n"
      "frames are used) or a folder of frames (one run). Loose frames form the run --run-name.\n"
      "Options",
      argc, argv, [](const Flags& f) { return rupture::RunAnalyze(f.analyze); });
}

int ProfileMain(int argc, char** argv) {
  return SubMain(
      "profile",
      "soilbin-rupture profile [options] FILE...\n"
      "Rupture area, width and depth from manually digitised boundaries: CSV with x_mm,z_mm\n"
      "columns, or ImageJ 'Save As > XY Coordinates' exports.\nOptions",
      argc, argv, [](const Flags& f) { return rupture::RunProfile(f.profile); });
}

int SynthMain(int argc, char** argv) {
  return SubMain(
      "synth",
      "soilbin-rupture synth [options]\n"
      "Synthetic photographs of a furrow cross-section with known rupture area (board with\n"
      "DICT_4X4_50 markers, textured soil, clods, shadows, tilt, lighting gradient, noise,\n"
      "JPEG), plus truth.csv and a matching settings.json.\nOptions",
      argc, argv, [](const Flags& f) { return rupture::RunSynth(f.synth); });
}

int CalibrateCameraMain(int argc, char** argv) {
  return SubMain(
      "calibrate-camera",
      "soilbin-rupture calibrate-camera [options] FRAME|FOLDER...\n"
      "Camera matrix and lens distortion (k1, k2, p1, p2[, k3]) from photographs of a flat\n"
      "checkerboard or ChArUco board in several poses, taken with the camera and zoom used for\n"
      "the profiles. Writes the calibration file that the settings name as camera_calibration.\n"
      "Options",
      argc, argv, [](const Flags& f) { return rupture::RunCalibrateCamera(f.camera); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::rupture::kTool, argc, argv,
      {{"analyze", "rupture area, width and depth from photographs, videos or folders of frames",
        soilbin::AnalyzeMain},
       {"profile", "the same from manually digitised boundaries (CSV x_mm,z_mm or ImageJ XY)",
        soilbin::ProfileMain},
       {"synth", "synthetic frames with a known rupture area, for checking the tool",
        soilbin::SynthMain},
       {"calibrate-camera",
        "camera matrix and lens distortion from checkerboard frames (the settings' "
        "camera_calibration)",
        soilbin::CalibrateCameraMain}});
}
