// soilbin-labtests: runs the article's calibration virtual tests (ASABE cone penetrometer,
// confined compression, angle of repose by a lifted cylinder) on a soil model scenario file and
// writes their curves, one-row results and figures; `table` gathers results into the table
// soilbin-validate reads. The flags of each subcommand; the commands are libs/calibration_tests
// (commands.h). Every flag is documented in docs/soilbin-labtests.md.
#include <boost/program_options.hpp>
#include <functional>
#include <string>

#include "soilbin/calibration_tests/commands.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/optional_value.h"

namespace soilbin {
namespace {

namespace po = boost::program_options;
using calibration_tests::kLabtestsTool;

void AddCommon(po::options_description* d, calibration_tests::CommonFlags* f) {
  // clang-format off
  d->add_options()
      ("scenario", po::value(&f->scenario)->required(),
       "soil model scenario YAML (materials and pairs are used)")
      ("out-dir,o", po::value(&f->out_dir)->required(), "output directory (created)")
      ("size", po::value(&f->size)->default_value("reduced"),
       "reduced (seconds) or full (the article's apparatus and speeds)")
      ("soil", po::value(&f->soil)->default_value("soil"), "particle material name")
      ("tool", po::value(&f->tool)->default_value("steel"), "tool material name")
      ("container", po::value(&f->container), "container material (default: the tool's)")
      ("particle-diameter", po::value(&f->particle_diameter), "mean sphere diameter (m)")
      ("calibrated-diameter", po::value(&f->calibrated_diameter),
       "diameter (m) the model was calibrated at: coarse-grain it to the run's diameter "
       "(docs/resolution.md)")
      ("container-diameter", po::value(&f->container_diameter), "column / tube diameter (m)")
      ("bed-height", po::value(&f->bed_height), "settled bed height aimed at (m)")
      ("fill-friction-scale", po::value(&f->fill_friction_scale),
       "soil-soil friction multiplier during the fill (denser beds below 1)")
      ("speed-up", po::value(&f->speed_up), "tool speed multiplier (cone, compression)")
      ("rayleigh-fraction", po::value(&f->rayleigh_fraction),
       "time step as a fraction of the Rayleigh step (before the EEPA factor)")
      ("seed", po::value(&f->seed), "seed of the bed")
      ("settle-max-time", po::value(&f->settle_max_time), "longest settling of the bed (s)")
      ("settle-min-time", po::value(&f->settle_min_time), "shortest settling of the bed (s)")
      ("threads", po::value(&f->threads)->default_value(0), "OpenMP threads (0: all)")
      ("bed-cache", po::value(&f->bed_cache), "directory caching settled beds (bed_<hash>.ckpt)")
      ("no-figure", po::bool_switch(&f->no_figure), "skip the PNG/SVG figure");
  // clang-format on
}

// Every subcommand's flags, so that a flag of another subcommand is refused by name.
struct Flags {
  calibration_tests::ConeFlags cone;
  calibration_tests::CompressionFlags compression;
  calibration_tests::ReposeFlags repose;
  calibration_tests::TableFlags table;
};

// The scenario of a virtual test may also be given as the first positional argument.
void Describe(const std::string& command, po::options_description* d,
              po::positional_options_description* pos, Flags* all) {
  if (command == "cone") {
    calibration_tests::ConeFlags& f = all->cone;
    AddCommon(d, &f.common);
    d->add_options()("max-depth", po::value(&f.max_depth), "final depth of the cone base (m)")(
        "report-depths", po::value(&f.report_depths),
        "depths (m, comma-separated) to report CI at");
  } else if (command == "compression") {
    calibration_tests::CompressionFlags& f = all->compression;
    AddCommon(d, &f.common);
    d->add_options()("travel", po::value(&f.travel), "plunger displacement into the soil (m)");
  } else if (command == "repose") {
    calibration_tests::ReposeFlags& f = all->repose;
    AddCommon(d, &f.common);
    d->add_options()("lift-speed", po::value(&f.lift_speed), "tube lift speed (m/s)")(
        "max-time", po::value(&f.max_time), "longest wait for the pile to rest after the lift (s)")(
        "floor", po::value(&f.floor), "floor material (default: the soil)")(
        "fit-window",
        cli::ParsedValue(&f.fit_window, calibration_tests::FitWindowFromString)
            ->default_value("radius"),
        "radius (20-80 % of the pile radius) or height (the flank between 20 and 80 % of the "
        "peak: cohesive piles with a plateau)")("bin-width", po::value(&f.bin_width),
                                                "radial bin width of the surface fit (particle "
                                                "diameters, default 1)");
  } else if (command == "table") {
    calibration_tests::TableFlags& f = all->table;
    d->add_options()("results", po::value(&f.results)->required(),
                     "directories holding *_result.csv (comma-separated)")(
        "output,o", po::value(&f.output)->required(), "simulation table to write (CSV)");
    return;
  }
  pos->add("scenario", 1);
}

// `soilbin-labtests COMMAND`: its flags (ParseSubcommand) under its own --help caption.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv,
            const std::function<Status(const Flags&)>& run) {
  Flags f;
  return cli::ParseSubcommand(
      kLabtestsTool, command, argc, argv, {"cone", "compression", "repose", "table"},
      [&](const std::string& c, po::options_description* d,
          po::positional_options_description* pos) { Describe(c, d, pos, &f); },
      [&] { return run(f); }, {.caption = caption, .prefix = ""});
}

int ConeMain(int argc, char** argv) {
  return SubMain("cone", "soilbin-labtests cone --scenario SOIL.yaml --out-dir DIR [options]", argc,
                 argv, [](const Flags& f) { return calibration_tests::RunCone(f.cone); });
}

int CompressionMain(int argc, char** argv) {
  return SubMain(
      "compression", "soilbin-labtests compression --scenario SOIL.yaml --out-dir DIR [options]",
      argc, argv, [](const Flags& f) { return calibration_tests::RunCompression(f.compression); });
}

int ReposeMain(int argc, char** argv) {
  return SubMain("repose", "soilbin-labtests repose --scenario SOIL.yaml --out-dir DIR [options]",
                 argc, argv, [](const Flags& f) { return calibration_tests::RunRepose(f.repose); });
}

int TableMain(int argc, char** argv) {
  return SubMain("table", "soilbin-labtests table --results DIR[,DIR...] --output FILE", argc, argv,
                 [](const Flags& f) { return calibration_tests::RunResultTable(f.table); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::calibration_tests::kLabtestsTool, argc, argv,
      {{"cone", "ASABE cone penetrometer: cone index against depth and its maximum",
        soilbin::ConeMain},
       {"compression", "confined compression: force-displacement, compaction energy, max stress",
        soilbin::CompressionMain},
       {"repose", "angle of repose by a lifted cylinder, with the fit's uncertainty",
        soilbin::ReposeMain},
       {"table", "gather *_result.csv into the table soilbin-validate reads", soilbin::TableMain}});
}
