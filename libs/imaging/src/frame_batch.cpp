#include "soilbin/imaging/frame_batch.h"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "soilbin/core/parallel.h"
#include "soilbin/core/progress.h"

namespace soilbin::imaging {

bool FrameBatchOptions::IsValid(std::string* error) const {
  if (jobs < 1 || jobs > 256) {
    *error = fmt::format("jobs must be in 1..256, got {}", jobs);
    return false;
  }
  if (overlay_width_px < 0 || thumbnail_width_px < 0) {
    *error = "overlay and thumbnail widths must be >= 0 (0: none)";
    return false;
  }
  return true;
}

std::vector<FrameResult> AnalyzeFrames(std::vector<FrameInput>& inputs, const FrameOptions& options,
                                       const FrameBatchOptions& batch,
                                       const FrameOutputs& outputs) {
  std::vector<FrameResult> results(inputs.size());
  // Workers in parallel keep OpenCV to one thread each; a single worker lets OpenCV use all.
  SetInternalThreads(batch.jobs > 1 && inputs.size() > 1 ? 1 : 0);
  std::optional<ProgressBar> progress;
  if (!batch.progress_label.empty()) {
    progress.emplace(static_cast<std::int64_t>(inputs.size()), batch.progress_label);
  }
  ParallelFor(inputs.size(), batch.jobs, [&](std::size_t i) {
    const auto t0 = std::chrono::steady_clock::now();
    FrameInput& in = inputs[i];
    FrameResult& res = results[i];
    const std::string where = in.where.empty() ? in.path.string() : in.where;
    cv::Mat image = std::move(in.image);
    in.image.release();
    if (!in.error.ok()) {
      res.status = in.error;
    } else if (image.empty()) {
      auto img = ReadImage(in.path);
      if (img.ok()) {
        image = std::move(*img);
      } else {
        res.status = img.status();
      }
    }
    if (res.status.ok() && !image.empty()) {
      res.summary = AnalyzeFrame(image, options);
      if (!res.summary.status.ok()) res.status = res.summary.status.WithContext(where);
    }
    cv::Mat overlay;
    if (!image.empty()) {
      if (batch.overlay_width_px > 0) {
        overlay = DrawOverlay(image, res.summary, options, in.label, batch.overlay_width_px);
      }
      if (batch.thumbnail_width_px > 0) {
        res.thumbnail =
            DrawOverlay(image, res.summary, options, in.label, batch.thumbnail_width_px);
      }
    }
    if (outputs) {
      const Status w = outputs(i, overlay, res);
      if (!w.ok() && res.status.ok()) res.status = w;
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) progress->Advance();
  });
  return results;
}

}  // namespace soilbin::imaging
