// A progress bar on stderr for batch work (many files, many DEM steps).
//
// Draws only when stderr is a terminal and the verbosity is not quiet; otherwise it prints
// nothing, so logs and CI output stay clean. Thread-safe: workers call Advance() concurrently.
#ifndef SOILBIN_CORE_PROGRESS_H_
#define SOILBIN_CORE_PROGRESS_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace soilbin {

class ProgressBar {
 public:
  // `total` units of work; `label` precedes the bar ("runs", "steps").
  ProgressBar(std::int64_t total, std::string label);
  ~ProgressBar();  // Finishes the line.
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Advance(std::int64_t units = 1);
  std::int64_t done() const { return done_.load(); }
  bool enabled() const { return enabled_; }

 private:
  void Draw(bool final);

  const std::int64_t total_;
  const std::string label_;
  const bool enabled_;
  const std::chrono::steady_clock::time_point start_;
  std::atomic<std::int64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace soilbin

#endif  // SOILBIN_CORE_PROGRESS_H_
