#include "soilbin/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "soilbin/core/logging.h"

namespace soilbin {

ProgressBar::ProgressBar(std::int64_t total, std::string label)
    : total_(total < 1 ? 1 : total),
      label_(std::move(label)),
      enabled_(GetVerbosity() != Verbosity::kQuiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (enabled_) Draw(true);
}

void ProgressBar::Advance(std::int64_t units) {
  done_.fetch_add(units);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_.load() < total_) return;
  last_draw_ = now;
  Draw(false);
}

void ProgressBar::Draw(bool final) {
  const std::int64_t done = done_.load() > total_ ? total_ : done_.load();
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  fmt::print(stderr, "\r{} [{}] {}/{} {:.1f}/s, {:.0f} s left{}", label_, bar, done, total_, rate,
             left, final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace soilbin
