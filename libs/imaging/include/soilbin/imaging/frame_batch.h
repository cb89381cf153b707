// The rupture frame pipeline over a batch of frames, on a worker pool: read (or take the decoded
// video frame), AnalyzeFrame, draw the overlay and the thumbnail, hand the frame's outputs to the
// caller, in parallel. soilbin-rupture analyze and the session processing (libs/processing)
// both run their frames through it, so a frame gives the same numbers in either.
#ifndef SOILBIN_IMAGING_FRAME_BATCH_H_
#define SOILBIN_IMAGING_FRAME_BATCH_H_

#include <cstddef>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/imaging/frame.h"

namespace soilbin::imaging {

// One frame: a file, or a frame already decoded (from a video).
struct FrameInput {
  std::filesystem::path path;  // Read by the worker when `image` is empty.
  cv::Mat image;               // Released by the worker once the frame is done.
  std::string where;           // Names the frame in errors; empty: the path.
  std::string label;           // Overlay caption.
  Status error;                // Not ok: the frame cannot be analysed (a video that did not read).
};

struct FrameBatchOptions {
  int jobs = 1;                // Frames analysed at once (OpenCV then keeps to one thread each).
  int overlay_width_px = 0;    // 0: no overlay drawn.
  int thumbnail_width_px = 0;  // 0: no thumbnail.
  std::string progress_label;  // Non-empty: a progress bar over the frames (core/progress.h).

  bool IsValid(std::string* error) const;
};

struct FrameResult {
  FrameSummary summary;  // Empty (status ok, no rupture) when the image was never analysed.
  // Ok, or why the frame is not usable, with the frame named: the read error, the input's error,
  // AnalyzeFrame's status (a flagged frame: "frame flagged: ...") or the outputs' write error.
  Status status;
  cv::Mat thumbnail;     // With thumbnail_width_px.
  double seconds = 0.0;  // Wall time of the frame: read, analysis, overlay, outputs.
};

// Called on the worker right after frame `index` is analysed, with its overlay (empty without
// overlay_width_px or when the image could not be read): writes the frame's own files. A failure
// becomes the frame's status if that was ok. Must be safe to call concurrently for different
// frames.
using FrameOutputs =
    std::function<Status(std::size_t index, const cv::Mat& overlay, const FrameResult& result)>;

// Results in the order of `inputs`, whatever the number of jobs. Never fails as a whole.
std::vector<FrameResult> AnalyzeFrames(std::vector<FrameInput>& inputs, const FrameOptions& options,
                                       const FrameBatchOptions& batch,
                                       const FrameOutputs& outputs = {});

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_FRAME_BATCH_H_
