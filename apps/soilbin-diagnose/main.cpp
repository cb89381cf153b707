// soilbin-diagnose: where the model fails, which physical effect is missing, and how far adding
// it cuts the error. Works on tables (docs/diagnose.md):
//   plan     prints the DEM run budget and writes the runs (a script over soilbin-dem sweep);
//            --execute runs them, here or (--scheduler slurm) as Slurm job arrays
//   analyze  residual maps, candidate scores, posterior, leave-one-out, confirmation, report
// The subcommands (their flags are declared in flags.cpp); the commands are libs/diagnose
// (commands.h).
#include <boost/program_options.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "flags.h"
#include "soilbin/archive/experiment_table.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/diagnose/commands.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

using diagnose_tool::Describe;
using diagnose_tool::Flags;

// --experiment-archive: the archive's conditions of the selected sessions, with the manifest's
// outputs as responses (libs/diagnose does not depend on the archive).
Result<io::CsvTable> ArchiveExperiment(const diagnose::ExperimentFlags& f,
                                       const std::vector<std::string>& responses) {
  archive::ExportOptions options;
  options.filter.session_ids = SplitList(f.archive_sessions);
  options.filter.soil = f.archive_soil;
  options.filter.tool = f.archive_tool;
  options.responses = responses;
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable table, archive::ExportExperimentTable(
                                                   f.archive, options, f.archive + " (archive)"));
  LogInfo("experiment: {} condition(s) from {}", table.num_rows(), f.archive);
  return table;
}

// `soilbin-diagnose COMMAND`: its flags (ParseSubcommand) under its own --help caption.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv, Flags* f,
            const std::function<Status()>& run) {
  return cli::ParseSubcommand(diagnose::kTool, command, argc, argv, {"plan", "analyze", "size"},
                              [&](const std::string& c, po::options_description* d,
                                  po::positional_options_description*) { Describe(c, d, f); },
                              run, {.caption = caption, .prefix = ""});
}

int PlanMain(int argc, char** argv) {
  Flags f;
  diagnose::PlanFlags& flags = f.plan;
  const cli::SchedulerFlagValues& scheduler = f.scheduler;
  return SubMain(
      "plan",
      "Usage: soilbin-diagnose plan --manifest FILE [options]\n\nPrints the DEM run budget of a "
      "diagnosis and writes the runs: runs.csv, the condition lists, one effect override per "
      "fingerprint run, and run_plan.sh when a command template is given.\n\nOptions",
      argc, argv, &f, [&] {
        if (scheduler.collect || !scheduler.task_file.empty())
          return InvalidArgumentError(
              "--slurm-collect and the task flags belong to soilbin-dem sweep, not plan");
        SOILBIN_ASSIGN_OR_RETURN(const cli::SchedulerFlags resolved,
                                 cli::ResolveSchedulerFlags(scheduler, {}));
        flags.execution.slurm = resolved.scheduler == sweep::Scheduler::kSlurm;
        if (flags.execution.slurm && !flags.execute)
          return InvalidArgumentError("--scheduler slurm needs --execute");
        flags.execution.scheduler_arguments = cli::SchedulerArguments(scheduler);
        flags.execution.wait = resolved.slurm.wait;
        flags.execution.dry_run = resolved.dry_run;
        return diagnose::RunPlan(flags, ArchiveExperiment);
      });
}

int AnalyzeMain(int argc, char** argv) {
  Flags f;
  return SubMain(
      "analyze",
      "Usage: soilbin-diagnose analyze --manifest FILE [options]\n\nWhere the model fails "
      "(residual maps in standard errors, χ² gate), which candidate effect is missing (strength, "
      "Δχ², p-value, AICc, Bayes factor, posterior with 'none', groups of look-alike "
      "fingerprints, leave-one-out), and the error before and after adding it. Writes "
      "residuals.csv, candidates.csv, loo.csv, stages.csv, diagnosis.json, next_runs.csv, "
      "effect_override.json, predicted_simulation.csv, validation_*.md and diagnosis.html.\n\n"
      "Options",
      argc, argv, &f,
      [&] { return diagnose::RunAnalyze(f.analyze, ArchiveExperiment, std::cout); });
}

int SizeMain(int argc, char** argv) {
  Flags f;
  return SubMain(
      "size",
      "Usage: soilbin-diagnose size --manifest FILE (--target-change-percent P | --target-theta θ) "
      "[options]\n\nSizes the DEM work for a target from the pilot the manifest names: per "
      "candidate and plan (S extra baseline seeds, F paired seeds per fingerprint) the predicted "
      "detectable size, the DEM runs and CPU time, the floor no DEM work lowers, and the smallest "
      "plan that makes the target visible. Writes sizing.csv and sizing.md (and the plan's runs "
      "with --write-plan).\n\nOptions",
      argc, argv, &f, [&] { return diagnose::RunSize(f.size, ArchiveExperiment, std::cout); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::diagnose::kTool, argc, argv,
      {{"plan", "print the DEM run budget and write the runs of a diagnosis", soilbin::PlanMain},
       {"analyze", "diagnose: residual maps, candidate effects, posterior, report",
        soilbin::AnalyzeMain},
       {"size", "size the DEM work (seeds, paired fingerprint seeds) that makes a target visible",
        soilbin::SizeMain}});
}
