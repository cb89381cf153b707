// soilbin-calibrate: DEM calibration against the lab tests (the article's Tables 2-5 and beyond).
//
//   soilbin-calibrate design     -c FILE [-o DIR] [--identify]  article: CCD -> RSM -> target D
//   soilbin-calibrate sequential -c FILE [-o DIR]          Ceres on a refined surrogate
//   soilbin-calibrate identify   -c FILE [--fix NAME=V]... what the targets pin down
//   soilbin-calibrate compare    -c FILE [-o DIR]          all three, side by side
//   soilbin-calibrate evaluate   -c FILE [--fix NAME=V]... the model at one point (known truth)
// `--model dem` (default) runs the virtual tests through the sweep runner (parallel, resumable:
// rerunning a command reuses every DEM run already in --state-dir); `--model synthetic` uses the
// analytic model of known truth (synthetic_model.h). The flags of each subcommand; the commands
// are libs/calib (calibrate_command.h, dem_model.h). Flags, outputs and the method are documented
// in docs/soilbin-calibrate.md and docs/identifiability.md. Exit codes: 0 ok, 1 failure, 2 usage.
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "soilbin/calib/calibrate_command.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/scheduler_flags.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

using calib::CalibrateCommand;

constexpr char kTool[] = "soilbin-calibrate";

// The flags a subcommand takes: those of every subcommand, then its own.
void AddFlags(CalibrateCommand cmd, po::options_description& d, calib::CalibrateFlags* f,
              cli::SchedulerFlagValues* scheduler) {
  d.add_options()("calibration,c", po::value(&f->calibration)->required(),
                  "calibration file (YAML, data_schema/calibration.schema.json)")(
      "out-dir,o", po::value(&f->out_dir)->default_value(f->out_dir), "output directory")(
      "model", po::value(&f->model)->default_value(f->model),
      "dem (the virtual tests through the sweep runner) or synthetic (analytic, known truth)")(
      "state-dir", po::value(&f->state_dir),
      "sweep state directory: finished DEM runs here are reused (default OUT/dem_runs)")(
      "max-parallel", po::value(&f->max_parallel),
      "DEM runs at once (default: the file's max_parallel, else the cores)")(
      "fix", po::value(&f->fix)->composing(),
      cmd == CalibrateCommand::kEvaluate
          ? "NAME=VALUE: the point's value of a parameter (repeatable; others: the file's fixed "
            "value, else the box centre)"
          : "NAME=VALUE: fix a parameter (repeatable); it leaves the search")(
      "tolerance", po::value(&f->tolerance), "relative target tolerance (overrides the file)")(
      "no-figures", po::bool_switch()->notifier([f](bool b) { f->figures = !b; }),
      "skip the PNG/SVG figures");
  const bool sequential = cmd == CalibrateCommand::kSequential ||
                          cmd == CalibrateCommand::kIdentify || cmd == CalibrateCommand::kCompare;
  if (sequential) {
    d.add_options()("max-runs", po::value(&f->max_runs),
                    "sequential: model runs at most (overrides the file)");
  }
  if (cmd != CalibrateCommand::kSequential && cmd != CalibrateCommand::kEvaluate) {
    d.add_options()("samples", po::value(&f->samples)->default_value(f->samples),
                    "identify: surrogate samples for the set that fits equally well")(
        "sensitivity", po::value(&f->sensitivity)->default_value(f->sensitivity),
        "identify: quadratic (local derivatives of the CCD's quadratic response surfaces at the "
        "CCD's optimum, their residual sd added to the target scales; needs a CCD: compare, "
        "design --identify), regression (planes through the model runs, their scatter added to "
        "the target scales: the noisy DEM without a CCD), surrogate (derivatives of the RBF "
        "interpolant: smooth models), auto (quadratic after a CCD, else regression for the DEM "
        "and surrogate for the synthetic model)");
  }
  if (cmd == CalibrateCommand::kDesign) {
    d.add_options()("identify", po::bool_switch(&f->identify),
                    "then identifiability from the CCD's surfaces (as compare does after both "
                    "methods)");
  }
  cli::AddSchedulerFlags(&d, scheduler, /*with_no_wait=*/false);
}

int SubMain(CalibrateCommand cmd, int argc, char** argv) {
  calib::CalibrateFlags f;
  cli::SchedulerFlagValues scheduler;
  // argv starts at the subcommand's name: a Slurm task runs this program with the same words.
  const std::vector<std::string> command_line = cli::TaskCommandLine(argc, argv);
  return cli::ParseSubcommand(
      kTool, calib::ToString(cmd), argc, argv,
      {"design", "sequential", "identify", "compare", "evaluate"},
      [&](const std::string& c, po::options_description* d, po::positional_options_description*) {
        AddFlags(*calib::CalibrateCommandFromString(c), *d, &f, &scheduler);
      },
      [&] {
        f.scheduler = scheduler.scheduler;
        f.scheduling = [&] { return cli::ResolveScheduling(scheduler, command_line); };
        return calib::RunCalibrateCommand(cmd, f);
      });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  using soilbin::SubMain;
  using soilbin::calib::CalibrateCommand;
  return soilbin::cli::RunSubcommands(
      soilbin::kTool, argc, argv,
      {{"design",
        "the article's workflow: CCD, response surfaces, target desirability, verification",
        [](int ac, char** av) { return SubMain(CalibrateCommand::kDesign, ac, av); }},
       {"sequential", "Ceres bounded least squares on a surrogate refined by new model runs",
        [](int ac, char** av) { return SubMain(CalibrateCommand::kSequential, ac, av); }},
       {"identify", "sensitivities, SVD and the parameter set that fits equally well",
        [](int ac, char** av) { return SubMain(CalibrateCommand::kIdentify, ac, av); }},
       {"compare", "design and sequential side by side (runs, wall time, errors), then identify",
        [](int ac, char** av) { return SubMain(CalibrateCommand::kCompare, ac, av); }},
       {"evaluate",
        "the model once at one point (fixed values and --fix; others at the box centre): e.g. "
        "the targets of a known-truth calibration",
        [](int ac, char** av) { return SubMain(CalibrateCommand::kEvaluate, ac, av); }}});
}
