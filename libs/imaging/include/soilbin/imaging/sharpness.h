// Sharpest-frame selection from a video of a furrow cross-section (the article's camera records
// 30 fps video; the best frames were chosen by hand).
//
// Sharpness is the variance of the Laplacian of the grey image (Pech-Pacheco et al. 2000):
// S = Var(d2I/du2 + d2I/dv2), computed on a copy scaled to `analysis_width_px` wide so the
// measure does not depend on the frame size and is cheap. Motion blur and defocus lower S.
#ifndef SOILBIN_IMAGING_SHARPNESS_H_
#define SOILBIN_IMAGING_SHARPNESS_H_

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::imaging {

// Variance of the Laplacian (grey levels^2) at `analysis_width_px` wide (0: full size).
double LaplacianVariance(const cv::Mat& image, int analysis_width_px = 960);

struct FrameSelectionOptions {
  int num_frames = 3;              // How many frames to pick.
  int min_separation_frames = 15;  // Picked frames are at least this far apart (0.5 s at 30 fps).
  int stride = 1;                  // Score every stride-th frame.
  int analysis_width_px = 960;
  bool IsValid(std::string* error) const;
};

struct SelectedFrame {
  int index = 0;        // 0-based frame number in the video.
  double time_s = 0.0;  // index / fps.
  double sharpness = 0.0;
  cv::Mat image;
};

// Greedy selection by decreasing sharpness under the separation constraint; the result is in
// frame order. Reads the video twice (score, then fetch), sequentially, so it works with any
// codec OpenCV can read. Errors name the file.
Result<std::vector<SelectedFrame>> SelectSharpestFrames(const std::filesystem::path& video,
                                                        const FrameSelectionOptions& options);

// Writes `frames` (same size, 8-bit BGR) as a Motion-JPEG AVI at `fps`, atomically (a
// temporary file in the same folder, then renamed).
Status WriteMjpegVideoAtomically(const std::filesystem::path& path,
                                 const std::vector<cv::Mat>& frames, double fps = 30.0);

// True for the file extensions treated as videos (.avi .mp4 .mov .mkv .m4v, any case).
bool IsVideoPath(const std::filesystem::path& path);
// True for .jpg .jpeg .png (any case).
bool IsImagePath(const std::filesystem::path& path);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_SHARPNESS_H_
