// soilbin-diagnose: where the model fails, which physical effect is missing, and how far adding
// it cuts the error. Works on tables (docs/diagnose.md):
//   plan     prints the DEM run budget and writes the runs (a script over soilbin-dem sweep);
//            --execute runs them, here or (--scheduler slurm) as Slurm job arrays
//   analyze  residual maps, candidate scores, posterior, leave-one-out, confirmation, report
// The flags of each subcommand; the commands are libs/diagnose (commands.h).
#include <boost/program_options.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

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

void AddExperimentFlags(po::options_description& desc, diagnose::ExperimentFlags* f) {
  // clang-format off
  desc.add_options()
      ("experiment", po::value(&f->experiment),
       "experiment table (CSV: factor columns, R_mean, R_sd, R_n); overrides the manifest's")
      ("experiment-archive", po::value(&f->archive),
       "take the experiment from this soilbin-archive database instead")
      ("archive-session", po::value(&f->archive_sessions),
       "with --experiment-archive: comma-separated session ids (default: all)")
      ("archive-soil", po::value(&f->archive_soil), "with --experiment-archive: soil name")
      ("archive-tool", po::value(&f->archive_tool), "with --experiment-archive: tool id");
  // clang-format on
}

// Both subcommands' flags, so that a flag of the other one is refused by name.
struct Flags {
  diagnose::PlanFlags plan;
  cli::SchedulerFlagValues scheduler;  // plan's --scheduler slurm, --slurm-*, --no-wait, ...
  diagnose::AnalyzeFlags analyze;
};

void Describe(const std::string& command, po::options_description* desc, Flags* all) {
  if (command == "plan") {
    diagnose::PlanFlags& flags = all->plan;
    AddExperimentFlags(*desc, &flags.experiment);
    // clang-format off
    desc->add_options()
        ("manifest", po::value(&flags.manifest)->required(), "diagnosis manifest (JSON)")
        ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
        ("seeds", po::value(&flags.seeds)->default_value(flags.seeds),
         "extra baseline runs with other seeds (the DEM's run-to-run scatter)")
        ("screening", po::bool_switch(&flags.screening),
         "run the fingerprints at the corner and centre conditions first")
        ("command-template", po::value(&flags.command_template),
         "command per run with {table} {conditions} {seed} {override} {name}; overrides the "
         "manifest's")
        ("execute", po::bool_switch(&flags.execute),
         "also run the commands (one at a time, or with --scheduler slurm every soilbin-dem sweep "
         "as a job array; existing tables are kept, so a rerun resumes)");
    // clang-format on
    cli::AddSchedulerFlags(desc, &all->scheduler, /*with_no_wait=*/true);
  } else if (command == "analyze") {
    diagnose::AnalyzeFlags& flags = all->analyze;
    AddExperimentFlags(*desc, &flags.experiment);
    // clang-format off
    desc->add_options()
        ("manifest", po::value(&flags.manifest)->required(), "diagnosis manifest (JSON)")
        ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
        ("candidates", po::value(&flags.candidates),
         "comma-separated candidate names to score (default: every candidate with a table)")
        ("prior", po::value(&flags.prior)->default_value(flags.prior),
         "prior on the strength θ ≥ 0: 'half-normal' (scale τ) or 'uniform' (on [0, scale])")
        ("prior-scale", po::value(&flags.prior_scale)->default_value(flags.prior_scale),
         "τ of the half-normal prior, or the upper end of the uniform one, in reference strengths")
        ("gate-alpha", po::value(&flags.gate_alpha)->default_value(flags.gate_alpha),
         "the baseline 'agrees' (no effect proposed) when P(χ² ≥ observed) > this")
        ("similarity", po::value(&flags.similarity)->default_value(flags.similarity),
         "fingerprints with a cosine similarity above this form one group")
        ("fingerprint-correlation",
         po::value(&flags.fingerprint_correlation)->default_value(flags.fingerprint_correlation),
         "correlation ρ in [0, 1] of a fingerprint run's DEM noise with the baseline's: 1 = exact "
         "fingerprints (the linear fit), 0 = each diverges like another seed (the strength is "
         "corrected for the fingerprints' noise; for fingerprints well above it)")
        ("reference-is-dem", po::bool_switch(&flags.reference_is_dem),
         "the measurements are themselves one DEM realization (a soilbin-synth session, a DEM "
         "reference): add the seed runs' DEM scatter to their uncertainty")
        ("no-shared-offset", po::bool_switch(&flags.no_shared_offset),
         "treat the cells as independent (no shared bed/preparation offset per output)")
        ("preparation-cv", po::value(&flags.preparation_cv)->default_value(flags.preparation_cv),
         "the lab preparation's shared offset CV (fraction); < 0: from the manifest's "
         "lab_preparations, else the bed's with --reference-is-dem, else 0")
        ("detect-power", po::value(&flags.detect_power)->default_value(flags.detect_power),
         "the probability with which the detectable sizes are found at the gate's level")
        ("max-steps", po::value(&flags.max_steps)->default_value(flags.max_steps),
         "explanations added one after the other at most")
        ("no-pool-cv", po::bool_switch(&flags.no_pool_cv),
         "use each condition's own SD instead of the CV pooled over conditions")
        ("no-dem-scatter", po::bool_switch(&flags.no_dem_scatter),
         "ignore the seed runs' scatter in the standard errors")
        ("no-loo", po::bool_switch(&flags.no_loo), "skip the leave-one-condition-out check")
        ("no-report", po::bool_switch(&flags.no_report),
         "skip diagnosis.html and its figures (no gnuplot needed)");
    // clang-format on
  }
}

// `soilbin-diagnose COMMAND`: its flags (ParseSubcommand) under its own --help caption.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv, Flags* f,
            const std::function<Status()>& run) {
  return cli::ParseSubcommand(diagnose::kTool, command, argc, argv, {"plan", "analyze"},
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

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::diagnose::kTool, argc, argv,
      {{"plan", "print the DEM run budget and write the runs of a diagnosis", soilbin::PlanMain},
       {"analyze", "diagnose: residual maps, candidate effects, posterior, report",
        soilbin::AnalyzeMain}});
}
