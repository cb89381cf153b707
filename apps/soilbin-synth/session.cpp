// soilbin-synth session: a complete synthetic lab session (manifest, logs, frames, truth).
#include "soilbin/synth/session.h"

#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>

#include "soilbin/cli/cli.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "subcommand.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace soilbin::synth_cli {
namespace {

// The flags of `soilbin-synth session` (docs/soilbin-synth.md).
struct SessionFlags {
  std::string out_dir;
  std::string conditions_file;
  std::string variants;  // "" = the library's default cycle.
  bool no_frames = false;
  synth::SessionSynthOptions o;
};

Status Session(SessionFlags f) {
  if (f.out_dir.empty()) return InvalidArgumentError("--out is required");
  if (f.conditions_file.empty()) return InvalidArgumentError("--conditions is required");
  f.o.frames = !f.no_frames;
  if (!f.variants.empty()) {
    f.o.variants.clear();
    for (const std::string& v : SplitList(f.variants)) {
      const auto e = synth::ExportVariantFromString(v);
      if (!e)
        return InvalidArgumentError(
            fmt::format("--variant '{}': expected one of {}", v, synth::ExportVariantNames()));
      f.o.variants.push_back(*e);
    }
  }
  std::string error;
  if (!f.o.IsValid(&error)) return InvalidArgumentError(error);
  auto conditions = synth::ReadConditionTruth(f.conditions_file);
  if (!conditions.ok()) return conditions.status();
  auto summary = synth::WriteSyntheticSession(f.out_dir, *conditions, f.o);
  if (!summary.ok()) return summary.status();
  for (const auto& p : summary->problems) LogWarning("{}", p);
  LogInfo("wrote a session of {} run(s) ({} condition(s)), {:.1f} MB, to {}", summary->runs.size(),
          conditions->size(), summary->bytes / 1e6, f.out_dir);
  return Status::Ok();
}

void Describe(po::options_description* d, SessionFlags* flags) {
  SessionFlags& f = *flags;
  // clang-format off
  d->add_options()
      ("out", po::value(&f.out_dir), "output session folder (required)")
      ("conditions", po::value(&f.conditions_file),
       "per-condition truth (CSV: speed_mm_s, depth_mm, draft_N[_mean], rupture_mm2[_mean], "
       "optional draft_N_sd, rupture_mm2_sd), e.g. an experiment or a DEM result table (required)")
      ("replicates", po::value(&f.o.replicates)->default_value(f.o.replicates), "runs per condition")
      ("session-id", po::value(&f.o.session_id)->default_value(f.o.session_id), "session id")
      ("date", po::value(&f.o.date)->default_value(f.o.date), "session date YYYY-MM-DD")
      ("variant", po::value(&f.variants),
       ("export variants cycled over the runs, comma-separated (default csv,txt-tab,mat5,"
        "txt-semicolon-comma,csv-absolute): " + synth::ExportVariantNames()).c_str())
      ("frame-width", po::value(&f.o.frame_width_px)->default_value(f.o.frame_width_px),
       "photograph width (px); 5472 for the article's camera")
      ("frame-height", po::value(&f.o.frame_height_px)->default_value(f.o.frame_height_px),
       "photograph height (px); 3648 for the article's camera")
      ("jpeg-quality", po::value(&f.o.jpeg_quality)->default_value(f.o.jpeg_quality), "JPEG quality")
      ("no-frames", po::bool_switch(&f.no_frames), "logs only")
      ("draft-cv", po::value(&f.o.default_draft_cv)->default_value(f.o.default_draft_cv),
       "replicate CV of the draft where the table has no draft_N_sd")
      ("rupture-cv", po::value(&f.o.default_rupture_cv)->default_value(f.o.default_rupture_cv),
       "replicate CV of the rupture area where the table has no rupture_mm2_sd")
      ("white-noise", po::value(&f.o.profile.white_noise_fraction), "white-noise SD / mean")
      ("spike-rate-hz", po::value(&f.o.profile.spike_rate_hz), "clod spikes per second")
      ("max-tilt-deg", po::value(&f.o.max_tilt_deg)->default_value(f.o.max_tilt_deg),
       "largest camera yaw (pitch up to 0.6 of it)")
      ("seed", po::value(&f.o.seed)->default_value(f.o.seed), "random seed");
  // clang-format on
}

int RunSession(int argc, char** argv) {
  SessionFlags f;
  return ParseSubcommand(
      "session",
      "Usage: soilbin-synth session --out DIR --conditions FILE [options]\n"
      "Writes a synthetic lab session (session.yaml, logs/, frames/) with its truth\n"
      "(truth.csv, truth_conditions.csv) for soilbin-session (docs/soilbin-synth.md).\n\nOptions",
      argc, argv, [&](po::options_description* d) { Describe(d, &f); }, [&] { return Session(f); });
}

}  // namespace

SOILBIN_SYNTH_SUBCOMMAND(session, "a synthetic lab session: manifest, logs, frames and truth",
                         RunSession, [](po::options_description* d) {
                           static SessionFlags unused;
                           Describe(d, &unused);
                         });

}  // namespace soilbin::synth_cli
