// One photograph (or video frame) of a furrow cross-section against the profile board, from
// pixels to rupture area: calibrate the board, rectify the region of interest to a millimetre
// grid, segment board from soil, extract the profile, and hand it to
// soilbin::profile::AnalyzeRupture. Plus image I/O, the per-frame overlay and a contact sheet.
#ifndef SOILBIN_IMAGING_FRAME_H_
#define SOILBIN_IMAGING_FRAME_H_

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/imaging/board.h"
#include "soilbin/imaging/segmentation.h"
#include "soilbin/profile/rupture.h"

namespace soilbin::imaging {

struct FrameOptions {
  CalibrationOptions calibration;
  RegionOfInterest roi;
  double px_per_mm = 2.0;  // Rectified grid resolution (2 = 0.5 mm pixels).
  SegmentationOptions segmentation;
  profile::RuptureOptions rupture;
  // A rupture whose boundary leaves the photograph (columns out of frame or without soil) is an
  // error when such columns lie within this margin (mm) of the rupture.
  double off_frame_margin_mm = 5.0;

  bool IsValid(std::string* error) const;
};

// The ROI that fits an ArUco layout: the markers' full width, from just below the bottom
// markers down `depth_mm`.
RegionOfInterest DefaultRegionOfInterest(const ArucoLayout& layout, double depth_mm = 300.0);

struct FrameSummary {
  Status status;  // OK, or what went wrong (the fields below hold what was reached).
  int image_width_px = 0;
  int image_height_px = 0;
  std::optional<BoardCalibration> calibration;
  std::vector<DetectedMarker> markers_seen;  // Also filled when calibration failed.
  std::optional<ProfileExtraction> extraction;
  std::optional<profile::RuptureSummary> rupture;
  double seconds = 0.0;  // Wall time of AnalyzeFrame.
};

// Never fails hard: errors are in `status`, which names what was expected (the caller adds the
// frame name with WithContext).
FrameSummary AnalyzeFrame(const cv::Mat& image, const FrameOptions& options);

// Image I/O. Decode errors name `source`. Encoding is chosen by `ext` (".jpg", ".png").
Result<cv::Mat> DecodeImage(const std::string& bytes, const std::string& source);
Result<cv::Mat> ReadImage(const std::filesystem::path& path);
Result<std::string> EncodeImage(const cv::Mat& image, const std::string& ext,
                                int jpeg_quality = 90);
// Encodes in memory, then WriteFileAtomically.
Status WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image,
                            int jpeg_quality = 90);

// The photograph with the detected markers, the ROI outline, the extracted profile, the fitted
// surface, the rupture shaded and its numbers (or the error) written on it; `label` names the
// frame. Scaled to at most `max_width_px` wide (0: full size).
cv::Mat DrawOverlay(const cv::Mat& image, const FrameSummary& summary, const FrameOptions& options,
                    const std::string& label, int max_width_px = 1600);

// Threads OpenCV may use inside one call (1 when the caller runs frames in parallel itself).
void SetInternalThreads(int threads);

// Tiles the images (scaled to `tile_width_px`) in a grid of `columns`, each with its label.
cv::Mat ContactSheet(const std::vector<cv::Mat>& images, const std::vector<std::string>& labels,
                     int tile_width_px = 480, int columns = 4);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_FRAME_H_
