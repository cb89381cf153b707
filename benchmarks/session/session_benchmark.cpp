// Session processing speed on full-resolution frames (a timed program, run once):
//
//   session_benchmark [--width 5472] [--height 3648] [--replicates 3] [--jobs 2] [--keep DIR]
//
// 1. writes the sample session's 15 conditions (sample_data/session/article_conditions.csv) as a
//    synthetic session with frames of the article's camera (5472 x 3648, 20 MP) into a temporary
//    folder (not timed);
// 2. baseline: reads every input file (manifest, logs, frames) and decodes every JPEG, one after
//    the other on one core: the sum T_io of these bare times;
// 3. processes the session as `soilbin-session process --jobs N` does (draft, rupture, figures,
//    overlays, report): wall time T.
// Prints T, T_io and T / T_io. With N = 2 on 2 cores, T / T_io < 1 would mean processing is
// cheaper than decoding on one core; the rupture benchmark puts one frame at ~1.7 x its decode.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/processing/session_processing.h"
#include "soilbin/synth/session.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int width = 5472, height = 3648, replicates = 3, jobs = 2;
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--width")
      width = std::atoi(argv[i + 1]);
    else if (a == "--height")
      height = std::atoi(argv[i + 1]);
    else if (a == "--replicates")
      replicates = std::atoi(argv[i + 1]);
    else if (a == "--jobs")
      jobs = std::atoi(argv[i + 1]);
    else if (a == "--keep")
      keep = argv[i + 1];
    else {
      std::cerr << "unknown flag " << a << "\n";
      return 2;
    }
  }
  const fs::path root =
      keep.empty() ? fs::temp_directory_path() / fmt::format("soilbin_session_bench_{}", ::getpid())
                   : fs::path(keep);
  const fs::path session = root / "session";
  auto conditions = soilbin::synth::ReadConditionTruth(
      fs::path(SOILBIN_SOURCE_DIR) / "sample_data/session/article_conditions.csv");
  if (!conditions.ok()) {
    std::cerr << conditions.status().ToString() << "\n";
    return 1;
  }
  soilbin::synth::SessionSynthOptions so;
  so.replicates = replicates;
  so.frame_width_px = width;
  so.frame_height_px = height;
  so.jpeg_quality = 90;
  so.session_id = "benchmark";
  const auto tg = Clock::now();
  auto written = soilbin::synth::WriteSyntheticSession(session, *conditions, so);
  if (!written.ok()) {
    std::cerr << written.status().ToString() << "\n";
    return 1;
  }
  std::cerr << fmt::format("generated {} runs ({:.0f} MB) with {}x{} frames in {:.1f} s\n",
                           written->runs.size(), written->bytes / 1e6, width, height, Since(tg));

  // Baseline: bare read and decode of every input, sequentially.
  double read_s = 0, decode_s = 0;
  std::size_t bytes = 0;
  std::vector<fs::path> inputs = {session / "session.yaml"};
  for (const auto& r : written->runs) {
    inputs.push_back(session / r.log);
    if (!r.frame.empty()) inputs.push_back(session / r.frame);
  }
  soilbin::imaging::SetInternalThreads(1);
  for (const auto& p : inputs) {
    const auto t0 = Clock::now();
    auto text = soilbin::ReadFileToString(p);
    read_s += Since(t0);
    if (!text.ok()) return 1;
    bytes += text->size();
    if (p.extension() == ".jpg") {
      const auto t1 = Clock::now();
      auto image = soilbin::imaging::DecodeImage(*text, p.string());
      decode_s += Since(t1);
      if (!image.ok()) return 1;
    }
  }
  const double baseline = read_s + decode_s;

  soilbin::processing::ProcessOptions po;
  po.jobs = jobs;
  po.progress = false;
  const auto tp = Clock::now();
  auto s = soilbin::processing::ProcessSession(session, root / "out", po);
  const double wall = Since(tp);
  if (!s.ok()) {
    std::cerr << s.status().ToString() << "\n";
    return 1;
  }
  std::cout << fmt::format(
      "session_benchmark: {} runs, {}x{} frames, {} job(s)\n"
      "  bare read {:.2f} s ({:.0f} MB) + JPEG decode {:.2f} s = {:.2f} s (one core, sequential)\n"
      "  soilbin-session process: {:.2f} s wall ({} ok, {} failed)\n"
      "  ratio process / (read + decode) = {:.2f}\n",
      s->runs.size(), width, height, jobs, read_s, bytes / 1e6, decode_s, baseline, wall, s->ok,
      s->failed, wall / baseline);
  if (keep.empty()) fs::remove_all(root);
  return s->failed > 0 ? 1 : 0;
}
