#include "soilbin/imaging/sharpness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace soilbin::imaging {
namespace {

std::string LowerExt(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

bool IsVideoPath(const std::filesystem::path& path) {
  const std::string e = LowerExt(path);
  return e == ".avi" || e == ".mp4" || e == ".mov" || e == ".mkv" || e == ".m4v";
}

bool IsImagePath(const std::filesystem::path& path) {
  const std::string e = LowerExt(path);
  return e == ".jpg" || e == ".jpeg" || e == ".png";
}

double LaplacianVariance(const cv::Mat& image, int analysis_width_px) {
  SOILBIN_CHECK(!image.empty());
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  if (analysis_width_px > 0 && gray.cols != analysis_width_px) {
    const double f = static_cast<double>(analysis_width_px) / gray.cols;
    cv::resize(gray, gray, cv::Size(), f, f, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  cv::Mat lap;
  cv::Laplacian(gray, lap, CV_32F, 3);
  cv::Scalar mean, sd;
  cv::meanStdDev(lap, mean, sd);
  return sd[0] * sd[0];
}

bool FrameSelectionOptions::IsValid(std::string* error) const {
  if (num_frames < 1 || min_separation_frames < 0 || stride < 1 || analysis_width_px < 0) {
    *error = fmt::format(
        "frame selection needs num_frames >= 1, min_separation_frames >= 0, stride >= 1 (got {}, "
        "{}, {})",
        num_frames, min_separation_frames, stride);
    return false;
  }
  return true;
}

Result<std::vector<SelectedFrame>> SelectSharpestFrames(const std::filesystem::path& video,
                                                        const FrameSelectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  if (!std::filesystem::exists(video)) {
    return NotFoundError(fmt::format("{}: no such video file", video.string()));
  }
  cv::VideoCapture cap(video.string());
  if (!cap.isOpened()) {
    return DataError(
        fmt::format("{}: cannot open the video (unsupported codec or corrupt)", video.string()));
  }
  double fps = cap.get(cv::CAP_PROP_FPS);
  if (!(fps > 0)) fps = 30.0;
  std::vector<std::pair<double, int>> scores;
  cv::Mat frame;
  int index = 0;
  while (cap.read(frame)) {
    if (frame.empty()) break;
    if (index % options.stride == 0) {
      scores.emplace_back(LaplacianVariance(frame, options.analysis_width_px), index);
    }
    ++index;
  }
  if (scores.empty()) {
    return DataError(fmt::format("{}: the video has no readable frames", video.string()));
  }
  std::sort(scores.begin(), scores.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<std::pair<int, double>> picked;
  for (const auto& [s, i] : scores) {
    if (static_cast<int>(picked.size()) >= options.num_frames) break;
    bool far = true;
    for (const auto& p : picked)
      far = far && std::abs(p.first - i) >= options.min_separation_frames;
    if (far) picked.emplace_back(i, s);
  }
  std::sort(picked.begin(), picked.end());

  cv::VideoCapture again(video.string());
  if (!again.isOpened()) {
    return DataError(fmt::format("{}: cannot reopen the video", video.string()));
  }
  std::vector<SelectedFrame> out;
  index = 0;
  std::size_t next = 0;
  while (next < picked.size() && again.read(frame)) {
    if (index == picked[next].first) {
      SelectedFrame f;
      f.index = index;
      f.time_s = index / fps;
      f.sharpness = picked[next].second;
      f.image = frame.clone();
      out.push_back(std::move(f));
      ++next;
    }
    ++index;
  }
  if (out.size() != picked.size()) {
    return DataError(fmt::format("{}: frame {} could not be read back", video.string(),
                                 picked[out.size()].first));
  }
  return out;
}

Status WriteMjpegVideoAtomically(const std::filesystem::path& path,
                                 const std::vector<cv::Mat>& frames, double fps) {
  if (frames.empty()) return InvalidArgumentError("no frames to write");
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp.avi";
  {
    cv::VideoWriter writer(tmp.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                           frames.front().size());
    if (!writer.isOpened()) {
      return IoError(fmt::format("{}: cannot open a Motion-JPEG video writer", path.string()));
    }
    for (const auto& f : frames) {
      if (f.size() != frames.front().size() || f.type() != CV_8UC3) {
        std::filesystem::remove(tmp, ec);
        return InvalidArgumentError("video frames must share one size and be 8-bit BGR");
      }
      writer.write(f);
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return IoError(fmt::format("{}: cannot rename the written video into place", path.string()));
  }
  return Status::Ok();
}

}  // namespace soilbin::imaging
