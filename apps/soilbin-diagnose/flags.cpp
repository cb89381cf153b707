#include "flags.h"

namespace po = boost::program_options;

namespace soilbin::diagnose_tool {
namespace {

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

}  // namespace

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
        ("fingerprint-seeds", po::value(&flags.fingerprint_seeds)->default_value(flags.fingerprint_seeds),
         "run every fingerprint on the first F seeds (paired with those baseline runs; F ≤ 1 + "
         "--seeds)")
        ("candidates", po::value(&flags.candidates),
         "comma-separated candidate names to plan (default: every candidate of the manifest)")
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
        ("average-seeds", po::bool_switch(&flags.average_seeds),
         "the baseline is the mean of its runs (seed 1 and the extra seeds), the fingerprints "
         "their paired differences: the DEM's scatter and the bed's offset over √m")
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
  } else if (command == "size") {
    diagnose::SizeFlags& flags = all->size;
    AddExperimentFlags(*desc, &flags.experiment);
    // clang-format off
    desc->add_options()
        ("manifest", po::value(&flags.manifest)->required(),
         "diagnosis manifest (JSON): the pilot, what has been run so far")
        ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
        ("target-change-percent", po::value(&flags.target_change_percent),
         "the target: an effect that changes --target-output by this many percent (mean over the "
         "conditions), or a common shift of that size")
        ("target-output", po::value(&flags.target_output),
         "the output of --target-change-percent (default: the manifest's first)")
        ("target-theta", po::value(&flags.target_theta),
         "the target: a candidate strength θ (in reference strengths)")
        ("power", po::value(&flags.power)->default_value(flags.power),
         "the probability with which the target is to be found")
        ("gate-alpha", po::value(&flags.gate_alpha)->default_value(flags.gate_alpha),
         "the gate's level, as analyze's")
        ("seeds", po::value(&flags.seeds)->default_value(flags.seeds),
         "the numbers S of extra baseline seeds to try (comma-separated)")
        ("fingerprint-seeds",
         po::value(&flags.fingerprint_seeds)->default_value(flags.fingerprint_seeds),
         "the numbers F of paired seeds per fingerprint to try (F ≤ 1 + S)")
        ("lab-replicates", po::value(&flags.lab_replicates)->default_value(flags.lab_replicates),
         "replicates per condition of the lab session planned (0: the pilot's)")
        ("seconds-per-condition",
         po::value(&flags.seconds_per_condition)->default_value(flags.seconds_per_condition),
         "CPU seconds of one DEM run of one condition, for the CPU time (0: unknown)")
        ("min-fingerprint-snr",
         po::value(&flags.min_fingerprint_snr)->default_value(flags.min_fingerprint_snr),
         "a plan needs every fingerprint this many times above its own DEM noise (1: the diagnosis's "
         "\"below DEM noise\" rule; 2: well above it)")
        ("candidates", po::value(&flags.candidates),
         "comma-separated candidate names to size (default: every candidate with a table)")
        ("reference-is-dem", po::bool_switch(&flags.reference_is_dem),
         "the measurements are themselves one DEM realization (as analyze's)")
        ("no-shared-offset", po::bool_switch(&flags.no_shared_offset),
         "treat the cells as independent (as analyze's)")
        ("preparation-cv", po::value(&flags.preparation_cv)->default_value(flags.preparation_cv),
         "the lab preparation's shared offset CV (as analyze's)")
        ("no-pool-cv", po::bool_switch(&flags.no_pool_cv), "as analyze's")
        ("write-plan", po::bool_switch(&flags.write_plan),
         "also write the smallest plan's runs (as plan does) into OUT_DIR/plan")
        ("command-template", po::value(&flags.command_template),
         "with --write-plan: the command per run; overrides the manifest's");
    // clang-format on
  }
}

}  // namespace soilbin::diagnose_tool
