// Seconds per full-resolution frame (5472 x 3648 px, the article's Canon G7 X) on one core,
// JPEG decode included, against the bare JPEG decode of the same frame measured in the same run.
//
//   build/.../benchmarks/rupture/rupture_benchmark [--benchmark_repetitions=3]
//
// BM_DecodeJpeg is the baseline (cv::imdecode). BM_AnalyzeFrame decodes and analyses (markers,
// homography, rectification, segmentation, profile, area); its counter `ratio_to_decode` is the
// mean analyse+decode time over the mean decode time of the same iterations (target: <= 2).
// The frame is synthetic (soilbin::imaging::RenderSyntheticFrame, 15 degrees yaw, JPEG q 92),
// rendered once at start-up.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/synthetic.h"

namespace {

using soilbin::imaging::FrameOptions;

struct Fixture {
  std::string jpeg;
  double true_area_mm2 = 0.0;
  FrameOptions options;
};

const Fixture& GetFixture() {
  static const Fixture f = [] {
    soilbin::imaging::SyntheticFrameOptions so;
    so.width_px = 5472;
    so.height_px = 3648;
    so.yaw_deg = 15;
    so.pitch_deg = -6;
    so.look_at_z_mm = -25;
    so.rupture_half_width_mm = 75;
    so.rupture_depth_mm = 114;
    so.jpeg_quality = 92;
    auto frame = soilbin::imaging::RenderSyntheticFrame(so);
    SOILBIN_CHECK(frame.ok()) << frame.status().ToString();
    Fixture fx;
    fx.jpeg = frame->encoded;
    fx.true_area_mm2 = frame->true_area_mm2;
    fx.options.roi = soilbin::imaging::DefaultRegionOfInterest(fx.options.calibration.aruco);
    std::fprintf(stderr, "frame: 5472 x 3648 px, JPEG %.1f MB, true area %.1f mm2\n",
                 fx.jpeg.size() / 1e6, fx.true_area_mm2);
    return fx;
  }();
  return f;
}

void BM_DecodeJpeg(benchmark::State& state) {
  const Fixture& f = GetFixture();
  soilbin::imaging::SetInternalThreads(1);
  for (auto _ : state) {
    auto img = soilbin::imaging::DecodeImage(f.jpeg, "bench.jpg");
    benchmark::DoNotOptimize(img);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("frames/s = items_per_second");
}

void BM_AnalyzeFrame(benchmark::State& state) {
  const Fixture& f = GetFixture();
  soilbin::imaging::SetInternalThreads(1);
  double decode_s = 0.0, total_s = 0.0, area = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto img = soilbin::imaging::DecodeImage(f.jpeg, "bench.jpg");
    const auto t1 = std::chrono::steady_clock::now();
    const auto s = soilbin::imaging::AnalyzeFrame(*img, f.options);
    const auto t2 = std::chrono::steady_clock::now();
    SOILBIN_CHECK(s.status.ok()) << s.status.ToString();
    area = s.rupture->area_mm2;
    decode_s += std::chrono::duration<double>(t1 - t0).count();
    total_s += std::chrono::duration<double>(t2 - t0).count();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["ratio_to_decode"] = total_s / decode_s;
  state.counters["decode_ms"] = 1e3 * decode_s / state.iterations();
  state.counters["analyse_ms"] = 1e3 * (total_s - decode_s) / state.iterations();
  state.counters["area_error_pct"] = 100.0 * (area / f.true_area_mm2 - 1.0);
}

BENCHMARK(BM_DecodeJpeg)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AnalyzeFrame)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
