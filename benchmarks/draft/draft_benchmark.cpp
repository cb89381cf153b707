// Throughput of soilbin-draft's core on one core: reading a DEWESoft export and extracting the
// steady state, in MB/s of export text and in runs/s, next to plain baselines measured in the
// same run (reading the file into memory; splitting it into lines and converting every cell with
// strtod). The input is a soilbin-synth run (400 mm/s, 100 Hz, 4.9 s, 3 force channels).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "soilbin/core/file_util.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/signal/tare.h"
#include "soilbin/synth/dewesoft_log.h"

namespace soilbin {
namespace {

struct Fixture {
  std::filesystem::path dir;
  std::filesystem::path csv, txt, mat;
  std::string csv_text, txt_text;
  synth::SynthRun run;

  Fixture() {
    dir = std::filesystem::temp_directory_path() /
          ("soilbin-draft-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    run = *synth::SynthesizeRun(synth::RunProfile{});
    csv = dir / "run.csv";
    txt = dir / "run.txt";
    mat = dir / "run.mat";
    SOILBIN_CHECK(synth::WriteExport(run, synth::ExportVariant::kCsvKn, csv).ok());
    SOILBIN_CHECK(synth::WriteExport(run, synth::ExportVariant::kTxtSemicolonComma, txt).ok());
    SOILBIN_CHECK(synth::WriteExport(run, synth::ExportVariant::kMat5, mat).ok());
    csv_text = *ReadFileToString(csv);
    txt_text = *ReadFileToString(txt);
  }
  ~Fixture() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

Fixture& F() {
  static Fixture f;
  return f;
}

// Baseline 1: the bytes into memory.
void BM_BaselineReadFile(benchmark::State& state) {
  for (auto _ : state) {
    auto text = ReadFileToString(F().csv);
    benchmark::DoNotOptimize(text);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * F().csv_text.size()));
  state.counters["runs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Baseline 2: read, split at newlines and delimiters, strtod every cell (no checks at all).
void BM_BaselineStrtod(benchmark::State& state) {
  for (auto _ : state) {
    const std::string text = *ReadFileToString(F().csv);
    double sum = 0.0;
    const char* p = text.c_str();
    p = std::strchr(p, '\n') + 1;  // Header.
    while (*p) {
      char* end = nullptr;
      sum += std::strtod(p, &end);
      p = end;
      while (*p == ',' || *p == '\n') ++p;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * F().csv_text.size()));
  state.counters["runs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ParseText(benchmark::State& state) {
  const std::string& text = state.range(0) == 0 ? F().csv_text : F().txt_text;
  for (auto _ : state) {
    auto log = io::ParseDewesoftText(text, "run");
    SOILBIN_CHECK(log.ok()) << log.status().ToString();
    benchmark::DoNotOptimize(log);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.SetLabel(state.range(0) == 0 ? "csv ',' '.' kN" : "txt ';' decimal ','");
}

void BM_SteadyStateOnly(benchmark::State& state) {
  const auto& r = F().run;
  for (auto _ : state) {
    auto s = signal::FindSteadyState(r.time_s, r.recorded_n[0], signal::SteadyStateOptions{});
    benchmark::DoNotOptimize(s);
  }
  state.counters["runs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The whole per-run pipeline of soilbin-draft without figures: read the file, timing check, three
// channels to newtons, tare, steady window on the draft, vertical and lateral over the window.
void BM_ReadAndAnalyze(benchmark::State& state) {
  const std::filesystem::path path = state.range(0) == 0   ? F().csv
                                     : state.range(0) == 1 ? F().txt
                                                           : F().mat;
  const std::size_t bytes = std::filesystem::file_size(path);
  const std::array<const char*, 3> names = {"AI 1/Draft Fx", "AI 2/Vertical Fz", "AI 3/Side Fy"};
  for (auto _ : state) {
    auto log = io::ReadDewesoftFile(path);
    SOILBIN_CHECK(log.ok()) << log.status().ToString();
    auto timing = io::CheckTiming(*log, io::TimingOptions{});
    SOILBIN_CHECK(timing.ok());
    std::array<std::vector<double>, 3> f;
    for (int r = 0; r < 3; ++r) {
      f[r] = *io::ForceInNewtons(*log, {names[r], 1.0, ""});
      f[r] = signal::ApplyTare(f[r], *signal::ComputeTare(log->time_s, f[r], {}));
    }
    auto s = signal::FindSteadyState(log->time_s, f[0], signal::SteadyStateOptions{});
    SOILBIN_CHECK(s.ok() && s->found);
    for (int r = 1; r < 3; ++r) {
      auto w = signal::StatsOverWindow(log->time_s, f[r], *s, signal::SteadyStateOptions{});
      benchmark::DoNotOptimize(w);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.counters["runs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) == 0 ? "csv" : state.range(0) == 1 ? "txt decimal comma" : "mat5");
}

BENCHMARK(BM_BaselineReadFile);
BENCHMARK(BM_BaselineStrtod);
BENCHMARK(BM_ParseText)->Arg(0)->Arg(1);
BENCHMARK(BM_SteadyStateOnly);
BENCHMARK(BM_ReadAndAnalyze)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
}  // namespace soilbin

BENCHMARK_MAIN();
