#include "harnesses.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

// Groups, so that a fuzzer links only the libraries its parser needs (tests/fuzz/CMakeLists.txt):
// IO (io, profile, session), DEM (dem, dem_scenario), CONFIG (soil_bin, calib, diagnose). Without
// a group macro every harness is compiled (the unit suite's fuzz_regression_test).
#if !defined(SOILBIN_FUZZ_IO) && !defined(SOILBIN_FUZZ_DEM) && !defined(SOILBIN_FUZZ_CONFIG)
#define SOILBIN_FUZZ_IO 1
#define SOILBIN_FUZZ_DEM 1
#define SOILBIN_FUZZ_CONFIG 1
#endif

#if SOILBIN_FUZZ_IO
#include "soilbin/io/csv_table.h"
#include "soilbin/io/dem_traces.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/io/table_schema.h"
#include "soilbin/profile/profile_io.h"
#include "soilbin/session/manifest.h"
#endif
#if SOILBIN_FUZZ_DEM
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem_scenario/scenario_file.h"
#endif
#if SOILBIN_FUZZ_CONFIG
#include "soilbin/calib/calibration_file.h"
#include "soilbin/diagnose/manifest.h"
#include "soilbin/soil_bin/effect_override.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"
#endif
#include "soilbin/core/status.h"

namespace soilbin::fuzz {
namespace {

namespace fs = std::filesystem;

// A broken contract: print it and abort (libFuzzer saves the input as a crash).
[[noreturn, maybe_unused]] void Fail(const char* harness, const std::string& what) {
  std::fprintf(stderr, "soilbin fuzz harness %s: contract broken: %s\n", harness, what.c_str());
  std::abort();
}

[[maybe_unused]] std::string_view View(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Every error names the input it is about.
[[maybe_unused]] void ExpectNamed(const char* harness, const Status& s, std::string_view source) {
  if (s.ok()) return;
  if (s.message().find(source) == std::string::npos)
    Fail(harness, "error without its source '" + std::string(source) + "': " + s.message());
}

[[maybe_unused]] bool AllFinite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// The parsers that take a path get the bytes through a file of this process. The process id is
// written with a fixed width: the path goes into the parsers' messages, and a path whose length
// changed with the id would change the code they run (the deterministic smoke run,
// benchmarks/fuzz/run.sh --deterministic, must run the same on every machine).
[[maybe_unused]] fs::path ScratchFile(const char* name) {
  static const fs::path dir = [] {
    char id[32];
    std::snprintf(id, sizeof(id), "soilbin-fuzz.%010ld", static_cast<long>(::getpid()));
    const fs::path d = fs::temp_directory_path() / id;
    fs::create_directories(d);
    return d;
  }();
  return dir / name;
}

[[maybe_unused]] void WriteBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

#if SOILBIN_FUZZ_IO
void DewesoftText(const std::uint8_t* data, std::size_t size) {
  const auto r = io::ParseDewesoftText(View(data, size), "fuzz.csv");
  ExpectNamed("dewesoft_text", r.status(), "fuzz.csv");
  if (!r.ok()) return;
  if (r->time_s.size() != r->sample_lines.size()) Fail("dewesoft_text", "time and lines differ");
  if (!AllFinite(r->time_s)) Fail("dewesoft_text", "non-finite time");
  for (const auto& ch : r->channels) {
    if (ch.values.size() != r->time_s.size()) Fail("dewesoft_text", "channel length differs");
    if (!AllFinite(ch.values)) Fail("dewesoft_text", "non-finite sample in " + ch.name);
  }
  for (std::size_t i = 0; i < r->num_samples(); i += 97) (void)r->Where(i);
  (void)r->FindChannel("AI 1/Draft Fx");
}

void DewesoftMat(const std::uint8_t* data, std::size_t size) {
  const fs::path path = ScratchFile("fuzz.mat");
  WriteBytes(path, View(data, size));
  const auto r = io::ReadDewesoftMat(path);
  ExpectNamed("dewesoft_mat", r.status(), "fuzz.mat");
  if (!r.ok()) return;
  if (!AllFinite(r->time_s)) Fail("dewesoft_mat", "non-finite time");
  for (const auto& ch : r->channels) {
    if (ch.values.size() != r->time_s.size()) Fail("dewesoft_mat", "channel length differs");
    if (!AllFinite(ch.values)) Fail("dewesoft_mat", "non-finite sample in " + ch.name);
  }
}

void CsvTable(const std::uint8_t* data, std::size_t size) {
  const auto r = io::ParseCsv(View(data, size), "fuzz.csv");
  ExpectNamed("csv_table", r.status(), "fuzz.csv");
  if (!r.ok()) return;
  for (std::size_t i = 0; i < r->num_rows(); ++i) {
    for (std::size_t c = 0; c < r->num_columns(); ++c) (void)r->cell(i, c);
    (void)r->Number(i, 0);
    (void)r->Where(i);
  }
}

// Input: a Table Schema (JSON), a NUL byte, then the CSV table it is applied to.
void TableSchema(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = View(data, size);
  const std::size_t nul = all.find('\0');
  const std::string_view schema_text = all.substr(0, nul);
  const auto schema = io::ParseTableSchema(schema_text, "fuzz.schema.json");
  ExpectNamed("table_schema", schema.status(), "fuzz.schema.json");
  if (!schema.ok() || nul == std::string_view::npos) return;
  const auto table = io::ParseCsv(all.substr(nul + 1), "fuzz.csv");
  if (!table.ok()) return;
  ExpectNamed("table_schema", io::ValidateTable(*table, *schema), "fuzz.csv");
}

void SessionManifest(const std::uint8_t* data, std::size_t size) {
  session::ManifestLoadOptions o;
  o.check_files = false;
  const auto r = session::ParseSessionManifest(View(data, size), "/fuzz/session.yaml", o);
  ExpectNamed("session_manifest", r.status(), "session.yaml");
}

#endif  // SOILBIN_FUZZ_IO

#if SOILBIN_FUZZ_DEM
void Scenario(const std::uint8_t* data, std::size_t size) {
  const auto r = dem::ParseScenarioYaml(View(data, size), "/fuzz/scenario.yaml");
  ExpectNamed("scenario", r.status(), "scenario.yaml");
}

#endif  // SOILBIN_FUZZ_DEM

#if SOILBIN_FUZZ_CONFIG
void BinFile(const std::uint8_t* data, std::size_t size) {
  const auto r = soil_bin::ParseBinYaml(View(data, size), "/fuzz/bin.yaml");
  ExpectNamed("bin", r.status(), "bin.yaml");
}

void SweepFile(const std::uint8_t* data, std::size_t size) {
  const auto r = soil_bin::ParseSweepYaml(View(data, size), "/fuzz/sweep.yaml", false);
  ExpectNamed("sweep", r.status(), "sweep.yaml");
}

void EffectOverride(const std::uint8_t* data, std::size_t size) {
  const auto r = soil_bin::ParseEffectOverride(View(data, size), "/fuzz/override.json");
  ExpectNamed("effect_override", r.status(), "override.json");
}

void Calibration(const std::uint8_t* data, std::size_t size) {
  const auto r = calib::ParseCalibrationYaml(std::string(View(data, size)), "/fuzz/calib.yaml");
  ExpectNamed("calibration", r.status(), "calib.yaml");
}

void Diagnosis(const std::uint8_t* data, std::size_t size) {
  const auto r = diagnose::ParseManifest(View(data, size), "/fuzz/manifest.json");
  ExpectNamed("diagnosis", r.status(), "manifest.json");
}

#endif  // SOILBIN_FUZZ_CONFIG

#if SOILBIN_FUZZ_IO
void ProfileCsv(const std::uint8_t* data, std::size_t size) {
  const auto r = profile::ParseProfileCsv(View(data, size), "fuzz_profile.csv");
  ExpectNamed("profile_csv", r.status(), "fuzz_profile.csv");
  if (!r.ok()) return;
  for (const auto& p : *r)
    if (!std::isfinite(p.x_mm) || !std::isfinite(p.z_mm)) Fail("profile_csv", "non-finite point");
}

void ImageJ(const std::uint8_t* data, std::size_t size) {
  profile::ImageJOptions o;
  o.mm_per_unit = 0.25;
  const auto r = profile::ParseImageJCoordinates(View(data, size), "fuzz_imagej.txt", o);
  ExpectNamed("imagej", r.status(), "fuzz_imagej.txt");
  if (!r.ok()) return;
  for (const auto& p : *r)
    if (!std::isfinite(p.x_mm) || !std::isfinite(p.z_mm)) Fail("imagej", "non-finite point");
}

#endif  // SOILBIN_FUZZ_IO

#if SOILBIN_FUZZ_DEM
void Stl(const std::uint8_t* data, std::size_t size) {
  const auto r = dem::ParseStl(View(data, size), "fuzz.stl");
  ExpectNamed("stl", r.status(), "fuzz.stl");
  if (!r.ok()) return;
  if (r->empty()) Fail("stl", "an empty mesh accepted");
  for (const auto& t : *r)
    for (const auto& v : t.v)
      if (!v.allFinite()) Fail("stl", "non-finite vertex accepted");
}

#endif  // SOILBIN_FUZZ_DEM

#if SOILBIN_FUZZ_IO
void DemTrace(const std::uint8_t* data, std::size_t size) {
  io::DemTraceReadOptions o;
  o.timestep_s = 2e-5;  // LIGGGHTS needs one; the others ignore it.
  const auto r = io::ParseDemTrace(View(data, size), "fuzz_trace.csv", o);
  ExpectNamed("dem_trace", r.status(), "fuzz_trace.csv");
  if (!r.ok()) return;
  const std::size_t n = r->time_s.size();
  if (r->fx_n.size() != n || r->fy_n.size() != n || r->fz_n.size() != n)
    Fail("dem_trace", "component lengths differ");
  // A component the file does not have is NaN by contract (dem_traces.h); time and Fx must be
  // finite and nothing infinite.
  if (!AllFinite(r->time_s) || !AllFinite(r->fx_n)) Fail("dem_trace", "non-finite time or Fx");
  for (std::size_t i = 0; i < n; ++i)
    if (std::isinf(r->fy_n[i]) || std::isinf(r->fz_n[i])) Fail("dem_trace", "infinite Fy or Fz");
  for (std::size_t i = 1; i < n; ++i)
    if (!(r->time_s[i] > r->time_s[i - 1])) Fail("dem_trace", "time not increasing");
}

#endif  // SOILBIN_FUZZ_IO

#if SOILBIN_FUZZ_DEM
void Checkpoint(const std::uint8_t* data, std::size_t size) {
  const fs::path path = ScratchFile("fuzz.ckpt");
  WriteBytes(path, View(data, size));
  const auto r = dem::ReadCheckpointParticles(path);
  ExpectNamed("checkpoint", r.status(), "fuzz.ckpt");
  if (!r.ok()) return;
  for (const auto& p : *r)
    if (!(p.radius > 0) || !p.position.allFinite() || p.material < 0)
      Fail("checkpoint", "a particle outside the contract accepted");
}

#endif  // SOILBIN_FUZZ_DEM

}  // namespace

const std::vector<Harness>& AllHarnesses() {
  static const std::vector<Harness> h = {
#if SOILBIN_FUZZ_IO
    {"dewesoft_text",
     "Dewesoft text/CSV export (io::ParseDewesoftText)",
     {"sample_data/draft", "sample_data/session/2026-08-03-bayer-shank/logs", "tests/data/draft",
      "tests/data/bad/logs"},
     DewesoftText},
#endif
#if SOILBIN_FUZZ_IO
    {"dewesoft_mat",
     "Dewesoft MATLAB export (io::ReadDewesoftMat, matio)",
     {"sample_data/draft/run_350_150_r3_mat5.mat", "tests/data/bad/logs/truncated.mat",
      "tests/data/bad/logs/wrong_version.mat", "tests/data/bad/logs/v73_garbage.mat"},
     DewesoftMat},
#endif
#if SOILBIN_FUZZ_IO
    {"csv_table",
     "CSV tables (io::ParseCsv)",
     {"sample_data/article", "sample_data/doe", "sample_data/draft/manifest.csv",
      "tests/data/bad/tables"},
     CsvTable},
#endif
#if SOILBIN_FUZZ_IO
    {"table_schema",
     "Table Schema + table (io::ParseTableSchema, io::ValidateTable)",
     {"tests/fuzz/seeds/table_schema"},
     TableSchema},
#endif
#if SOILBIN_FUZZ_IO
    {"session_manifest",
     "session manifest YAML (session::ParseSessionManifest)",
     {"sample_data/session/2026-08-03-bayer-shank/session.yaml", "tests/data/session/session.yaml",
      "tests/data/bad/session"},
     SessionManifest},
#endif
#if SOILBIN_FUZZ_DEM
    {"scenario",
     "DEM scenario YAML (dem::ParseScenarioYaml)",
     {"sample_data/dem/settle_small.yaml", "sample_data/dem/shank_small.yaml",
      "tests/data/bad/dem"},
     Scenario},
#endif
#if SOILBIN_FUZZ_CONFIG
    {"bin",
     "virtual soil-bin file YAML (soil_bin::ParseBinYaml)",
     {"sample_data/dem/soil_bin_sample.yaml", "sample_data/dem/soil_bin_article.yaml",
      "tests/data/soil_bin/bin_tiny.yaml"},
     BinFile},
#endif
#if SOILBIN_FUZZ_CONFIG
    {"sweep",
     "sweep file YAML (soil_bin::ParseSweepYaml)",
     {"sample_data/dem/sweep_sample_session.yaml"},
     SweepFile},
#endif
#if SOILBIN_FUZZ_CONFIG
    {"effect_override",
     "effect override JSON (soil_bin::ParseEffectOverride)",
     {"sample_data/diagnose_e2e/hidden_truth_override.json"},
     EffectOverride},
#endif
#if SOILBIN_FUZZ_CONFIG
    {"calibration",
     "calibration file YAML (calib::ParseCalibrationYaml)",
     {"sample_data/calibration/calibration_synthetic.yaml",
      "sample_data/calibration/calibration_dem_small.yaml"},
     Calibration},
#endif
#if SOILBIN_FUZZ_CONFIG
    {"diagnosis",
     "diagnosis manifest JSON (diagnose::ParseManifest)",
     {"sample_data/diagnose/manifest.json", "sample_data/diagnose_sample/manifest.json",
      "sample_data/diagnose_e2e/manifest.json"},
     Diagnosis},
#endif
#if SOILBIN_FUZZ_IO
    {"profile_csv",
     "rupture profile CSV (profile::ParseProfileCsv)",
     {"tests/data/rupture/trapezoid_profile.csv", "tests/data/bad/profile/nan_depth.csv",
      "tests/data/bad/profile/wrong_delimiter.csv"},
     ProfileCsv},
#endif
#if SOILBIN_FUZZ_IO
    {"imagej",
     "ImageJ XY coordinates (profile::ParseImageJCoordinates)",
     {"tests/data/rupture/trapezoid_imagej.txt", "tests/data/bad/profile/imagej_text.txt"},
     ImageJ},
#endif
#if SOILBIN_FUZZ_DEM
    {"stl",
     "STL mesh, ASCII and binary (dem::ParseStl)",
     {"tests/data/dem/tool_plate.stl", "tests/data/bad/stl"},
     Stl},
#endif
#if SOILBIN_FUZZ_IO
    {"dem_trace",
     "EDEM, LIGGGHTS and plain tool-force traces (io::ParseDemTrace)",
     {"sample_data/dem_traces", "tests/data/dem_traces", "tests/data/bad/traces"},
     DemTrace},
#endif
#if SOILBIN_FUZZ_DEM
    {"checkpoint",
     "DEM checkpoint, bed particles (dem::ReadCheckpointParticles)",
     {"tests/fuzz/seeds/checkpoint", "tests/data/bad/checkpoint"},
     Checkpoint},
#endif
  };
  return h;
}

const Harness* FindHarness(const std::string& name) {
  for (const auto& h : AllHarnesses())
    if (name == h.name) return &h;
  return nullptr;
}

}  // namespace soilbin::fuzz
