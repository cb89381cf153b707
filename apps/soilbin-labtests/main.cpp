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

// The scenario may also be given as the first positional argument.
int RunTest(const char* name, int argc, char** argv, po::options_description& d,
            const std::function<Status()>& run) {
  po::positional_options_description pos;
  pos.add("scenario", 1);
  return cli::ParseAndRun(std::string(kLabtestsTool) + " " + name, argc, argv, d, &pos, run);
}

int ConeMain(int argc, char** argv) {
  calibration_tests::ConeFlags f;
  po::options_description d("soilbin-labtests cone --scenario SOIL.yaml --out-dir DIR [options]");
  AddCommon(&d, &f.common);
  d.add_options()("max-depth", po::value(&f.max_depth), "final depth of the cone base (m)")(
      "report-depths", po::value(&f.report_depths), "depths (m, comma-separated) to report CI at");
  return RunTest("cone", argc, argv, d, [&] { return calibration_tests::RunCone(f); });
}

int CompressionMain(int argc, char** argv) {
  calibration_tests::CompressionFlags f;
  po::options_description d(
      "soilbin-labtests compression --scenario SOIL.yaml --out-dir DIR [options]");
  AddCommon(&d, &f.common);
  d.add_options()("travel", po::value(&f.travel), "plunger displacement into the soil (m)");
  return RunTest("compression", argc, argv, d,
                 [&] { return calibration_tests::RunCompression(f); });
}

int ReposeMain(int argc, char** argv) {
  calibration_tests::ReposeFlags f;
  po::options_description d("soilbin-labtests repose --scenario SOIL.yaml --out-dir DIR [options]");
  AddCommon(&d, &f.common);
  d.add_options()("lift-speed", po::value(&f.lift_speed), "tube lift speed (m/s)")(
      "max-time", po::value(&f.max_time), "longest wait for the pile to rest after the lift (s)")(
      "floor", po::value(&f.floor), "floor material (default: the soil)");
  return RunTest("repose", argc, argv, d, [&] { return calibration_tests::RunRepose(f); });
}

int TableMain(int argc, char** argv) {
  calibration_tests::TableFlags f;
  po::options_description d("soilbin-labtests table --results DIR[,DIR...] --output FILE");
  d.add_options()("results", po::value(&f.results)->required(),
                  "directories holding *_result.csv (comma-separated)")(
      "output,o", po::value(&f.output)->required(), "simulation table to write (CSV)");
  return cli::ParseAndRun(std::string(kLabtestsTool) + " table", argc, argv, d, nullptr,
                          [&] { return calibration_tests::RunResultTable(f); });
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
