#include "flags.h"

namespace po = boost::program_options;

namespace soilbin::rupture_tool {

void Describe(const std::string& command, po::options_description* d,
              po::positional_options_description* pos, Flags* all) {
  if (command == "analyze") {
    rupture::AnalyzeFlags& f = all->analyze;
    d->add_options()("input", po::value(&f.inputs)->composing(), "input frame, video or folder")(
        "settings,s", po::value(&f.settings),
        "session settings (JSON: marker layout and sizes, ROI; see docs/soilbin-rupture.md)")(
        "output-dir,o", po::value(&f.output_dir)->required(), "directory for all outputs")(
        "calibration", po::value(&f.calibration),
        "override the settings' method: aruco, checkerboard or scale")(
        "mm-per-px", po::value(&f.mm_per_px), "manual scale (with --calibration scale)")(
        "px-per-mm", po::value(&f.px_per_mm), "rectified grid resolution (default 2 = 0.5 mm px)")(
        "video-frames", po::value(&f.video_frames), "sharpest frames to use per video (default 3)")(
        "jobs,j", po::value(&f.jobs)->default_value(0), "worker threads (0 = all cores)")(
        "run-name", po::value(&f.run_name)->default_value(f.run_name),
        "run name for frames given as files")("no-overlays", po::bool_switch(&f.no_overlays),
                                              "do not write overlay images and contact sheets")(
        "overlay-width", po::value(&f.overlay_width)->default_value(f.overlay_width),
        "overlay image width in pixels");
    pos->add("input", -1);
  } else if (command == "profile") {
    rupture::ProfileFlags& f = all->profile;
    d->add_options()("input", po::value(&f.inputs)->composing(), "boundary file")(
        "output-dir,o", po::value(&f.output_dir)->required(), "directory for the outputs")(
        "format", po::value(&f.format)->default_value(f.format),
        "auto (.csv = csv, else imagej), csv or imagej")(
        "imagej-mm-per-unit", po::value(&f.imagej_mm_per_unit)->default_value(1.0),
        "mm per ImageJ unit: the pixel size in mm for pixel coordinates, 1 for mm")(
        "imagej-y-up", po::bool_switch(&f.imagej_y_up),
        "the ImageJ export has Y up (\"Invert Y coordinates\" was set)")(
        "surface", po::value(&f.surface)->default_value(f.surface),
        "fit-sides (robust line through both undisturbed sides) or endpoints (line through the "
        "first and last points)")("side-fraction",
                                  po::value(&f.side_fraction)->default_value(f.side_fraction),
                                  "fraction of the x extent at each end used for the surface fit");
    pos->add("input", -1);
  } else if (command == "synth") {
    rupture::SynthFlags& f = all->synth;
    d->add_options()("output-dir,o", po::value(&f.output_dir)->required(), "output directory")(
        "count,n", po::value(&f.count)->default_value(f.count), "number of frames")(
        "width", po::value(&f.width)->default_value(f.width), "frame width in pixels")(
        "height", po::value(&f.height)->default_value(f.height), "frame height in pixels")(
        "seed", po::value(&f.seed)->default_value(f.seed), "random seed")(
        "max-tilt-deg", po::value(&f.max_tilt_deg)->default_value(f.max_tilt_deg),
        "largest camera yaw (pitch up to 0.6 of it)")(
        "area-min", po::value(&f.area_min)->default_value(f.area_min), "smallest true area, mm²")(
        "area-max", po::value(&f.area_max)->default_value(f.area_max), "largest true area, mm²")(
        "jpeg-quality", po::value(&f.jpeg_quality)->default_value(f.jpeg_quality),
        "JPEG quality (jpg format)")("format", po::value(&f.format)->default_value(f.format),
                                     "jpg or png")(
        "video", po::value(&f.video),
        "also write a 2 s Motion-JPEG AVI of the first scene with camera shake (frames 17 and 44 "
        "sharp)")("prefix", po::value(&f.prefix)->default_value(f.prefix),
                  "frame file name prefix")(
        "cases", po::value(&f.cases)->default_value(f.cases),
        "hard cases, comma-separated, taken in turn: clean, clipped-marker, hidden-marker, "
        "undercut, barrel, motion-blur, crumbs, side-light, dark-board, or all")(
        "camera-frames", po::value(&f.camera_frames)->default_value(0),
        "also write N calibration board frames through the barrel lens to camera/ (for "
        "calibrate-camera: 11 x 7 inner corners, 40 mm; or a 12 x 8 ChArUco board, 40 mm squares, "
        "30 mm markers)")("camera-board", po::value(&f.camera_board)->default_value(f.camera_board),
                          "checkerboard or charuco");
  } else if (command == "calibrate-camera") {
    rupture::CameraFlags& f = all->camera;
    // clang-format off
    d->add_options()
        ("input", po::value(&f.inputs)->composing(), "calibration board frame or folder")
        ("output,o", po::value(&f.output)->required(), "calibration file to write (JSON)")
        ("board", po::value(&f.board)->default_value(f.board), "checkerboard or charuco")
        ("inner-corners-x", po::value(&f.inner_x)->default_value(f.inner_x), "checkerboard: inner corners per row")
        ("inner-corners-y", po::value(&f.inner_y)->default_value(f.inner_y), "checkerboard: inner corners per column")
        ("squares-x", po::value(&f.squares_x)->default_value(f.squares_x), "charuco: squares per row (DICT_4X4_50)")
        ("squares-y", po::value(&f.squares_y)->default_value(f.squares_y), "charuco: squares per column")
        ("square-mm", po::value(&f.square_mm)->default_value(f.square_mm), "square side, mm")
        ("marker-mm", po::value(&f.marker_mm)->default_value(0.0), "charuco: marker side, mm (0: 3/4 of the square)")
        ("fit-k3", po::bool_switch(&f.fit_k3), "also fit the sixth-order radial term k3");
    // clang-format on
    pos->add("input", -1);
  }
}

}  // namespace soilbin::rupture_tool
