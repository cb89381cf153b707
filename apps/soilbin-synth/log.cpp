// soilbin-synth log: synthetic DEWESoft load-cell exports of soil-bin runs with a known truth.
#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "soilbin/cli/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/synth/dewesoft_log.h"
#include "subcommand.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace soilbin::synth_cli {
namespace {

Result<std::vector<double>> ParseList(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  for (std::string_view part : Split(text, ',')) {
    const auto v = ParseDouble(part);
    if (!v || !(*v > 0.0))
      return InvalidArgumentError(
          fmt::format("--{} '{}': expected positive numbers separated by ','", flag, text));
    out.push_back(*v);
  }
  return out;
}

std::string Tag(double v) { return FormatDoubleRoundTrip(v); }

// The flags of `soilbin-synth log` (docs/soilbin-synth.md).
struct LogFlags {
  std::string out_dir;
  std::string variants = "csv";
  std::string speeds = "400";
  std::string depths = "150";
  std::string prefix = "run";
  synth::RunProfile base;
  int replicates = 1;
  double replicate_sd = 0.0;
  double outlier_fraction = 0.0;
  double depth_slope = 0.0;
};

Status Log(const LogFlags& f) {
  if (f.out_dir.empty()) return InvalidArgumentError("--out is required");
  if (f.replicates < 1 || f.replicates > 1000)
    return InvalidArgumentError("--replicates must be in 1..1000");
  std::vector<synth::ExportVariant> chosen;
  if (f.variants == "all") {
    chosen = synth::AllExportVariants();
  } else {
    for (std::string_view v : Split(f.variants, ',')) {
      const auto e = synth::ExportVariantFromString(Trim(v));
      if (!e)
        return InvalidArgumentError(fmt::format("--variant '{}': expected 'all' or one of {}",
                                                Trim(v), synth::ExportVariantNames()));
      chosen.push_back(*e);
    }
  }
  auto speed_list = ParseList("speed-mm-s", f.speeds);
  if (!speed_list.ok()) return speed_list.status();
  auto depth_list = ParseList("depth-mm", f.depths);
  if (!depth_list.ok()) return depth_list.status();
  std::string error;
  if (!f.base.IsValid(&error)) return InvalidArgumentError(error);

  const fs::path out(f.out_dir);
  const synth::ChannelNames names;
  nlohmann::ordered_json truths = nlohmann::ordered_json::array();
  std::vector<std::vector<std::string>> manifest;
  std::mt19937_64 replicate_rng(f.base.seed ^ 0xA5A5A5A5ULL);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uint64_t seed = f.base.seed;
  int written = 0;
  for (double speed : *speed_list) {
    for (double depth : *depth_list) {
      for (int rep = 1; rep <= f.replicates; ++rep) {
        synth::RunProfile p = f.base;
        p.speed_mm_s = speed;
        p.seed = seed++;
        const double level =
            1.0 + f.replicate_sd * normal(replicate_rng) + (rep == 1 ? f.outlier_fraction : 0.0);
        const double draft =
            (f.base.mean_n[0] + f.depth_slope * (depth - depth_list->front())) * level;
        const double scale = draft / f.base.mean_n[0];
        p.mean_n = {draft, f.base.mean_n[1] * scale, f.base.mean_n[2] * scale};
        auto run = synth::SynthesizeRun(p);
        if (!run.ok()) return run.status();
        for (auto variant : chosen) {
          const std::string file =
              fmt::format("{}_{}_{}_r{}_{}{}", f.prefix, Tag(speed), Tag(depth), rep,
                          synth::ToString(variant), synth::FileExtension(variant));
          const Status s = synth::WriteExport(*run, variant, out / file, names);
          if (!s.ok()) return s;
          truths.push_back(
              nlohmann::ordered_json::parse(synth::TruthToJson(run->truth, file, variant)));
          truths.back()["depth_mm"] = depth;
          truths.back()["replicate"] = rep;
          manifest.push_back({file, Tag(speed), Tag(depth), std::to_string(rep)});
          ++written;
        }
      }
    }
  }
  // A channel configuration that undoes the recorded signs (vertical is recorded negative).
  nlohmann::ordered_json config = {
      {"description", "Channel roles of soilbin-synth log exports"},
      {"channels",
       {{"draft", {{"name", names.names[0]}, {"sign", f.base.recorded_sign[0]}}},
        {"vertical", {{"name", names.names[1]}, {"sign", f.base.recorded_sign[1]}}},
        {"lateral", {{"name", names.names[2]}, {"sign", f.base.recorded_sign[2]}}}}},
      {"expected_rate_hz", f.base.rate_hz}};
  for (const auto& [path, text] : std::vector<std::pair<fs::path, std::string>>{
           {out / "truth.json", truths.dump(2) + "\n"},
           {out / "manifest.csv",
            io::FormatCsv({"file", "speed_mm_s", "depth_mm", "replicate"}, manifest)},
           {out / "channels.json", config.dump(2) + "\n"}}) {
    const Status s = WriteFileAtomically(path, text);
    if (!s.ok()) return s;
  }
  LogInfo("wrote {} export(s), truth.json, manifest.csv and channels.json to {}", written,
          out.string());
  return Status::Ok();
}

void Describe(po::options_description* d, LogFlags* flags) {
  LogFlags& f = *flags;
  // clang-format off
  d->add_options()
      ("out", po::value(&f.out_dir), "output folder (required)")
      ("variant", po::value(&f.variants), ("export variants, comma-separated, or 'all': " +
                                         synth::ExportVariantNames()).c_str())
      ("speed-mm-s", po::value(&f.speeds), "travel speeds, comma-separated (mm/s)")
      ("depth-mm", po::value(&f.depths), "working depths, comma-separated (mm)")
      ("replicates", po::value(&f.replicates), "runs per condition")
      ("draft-n", po::value(&f.base.mean_n[0]), "steady draft at the first depth (N)")
      ("vertical-n", po::value(&f.base.mean_n[1]), "steady vertical force (N)")
      ("lateral-n", po::value(&f.base.mean_n[2]), "steady lateral force (N)")
      ("draft-per-mm", po::value(&f.depth_slope), "draft increase per mm of depth beyond the first "
                                                "depth (N/mm)")
      ("replicate-sd", po::value(&f.replicate_sd), "replicate-to-replicate SD of the steady means, "
                                                 "fraction")
      ("outlier-fraction", po::value(&f.outlier_fraction), "replicate 1 of each condition is off by "
                                                         "this fraction (a planted outlier)")
      ("white-noise", po::value(&f.base.white_noise_fraction), "white-noise SD / mean")
      ("lf-noise", po::value(&f.base.lf_noise_fraction), "low-frequency (AR(1)) noise SD / mean")
      ("lf-time-constant-s", po::value(&f.base.lf_time_constant_s), "AR(1) time constant (s)")
      ("drift", po::value(&f.base.drift_fraction), "drift over the plateau / mean")
      ("spike-rate-hz", po::value(&f.base.spike_rate_hz), "clod spikes per second of motion")
      ("spike-amplitude", po::value(&f.base.spike_amplitude_fraction), "spike amplitude / mean")
      ("sensor-noise-n", po::value(&f.base.sensor_noise_n), "load-cell noise at rest (N)")
      ("rate-hz", po::value(&f.base.rate_hz), "DAQ rate (Hz)")
      ("stroke-mm", po::value(&f.base.stroke_mm), "hydraulic stroke (mm)")
      ("pre-roll-s", po::value(&f.base.pre_roll_s), "stationary time before the motion (s)")
      ("post-roll-s", po::value(&f.base.post_roll_s), "stationary time after the motion (s)")
      ("seed", po::value(&f.base.seed), "random seed of the first run")
      ("prefix", po::value(&f.prefix), "file-name prefix");
  // clang-format on
}

int RunLog(int argc, char** argv) {
  LogFlags f;
  return ParseSubcommand(
      "log",
      "Usage: soilbin-synth log --out DIR [options]\n"
      "Writes synthetic DEWESoft exports with a known truth, plus truth.json,\n"
      "manifest.csv and channels.json for soilbin-draft (docs/soilbin-synth.md).\n\nOptions",
      argc, argv, [&](po::options_description* d) { Describe(d, &f); }, [&] { return Log(f); });
}

}  // namespace

SOILBIN_SYNTH_SUBCOMMAND(log, "synthetic DEWESoft load-cell exports (every variant) with truth",
                         RunLog, [](po::options_description* d) {
                           static LogFlags unused;
                           Describe(d, &unused);
                         });

}  // namespace soilbin::synth_cli
