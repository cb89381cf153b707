// soilbin-dem: the compact DEM core from the command line.
//
//   soilbin-dem run SCENARIO.yaml [--output-dir DIR] [--threads N] [--restart CKPT]
//                                 [--steps N] [--summary-json FILE]
//   soilbin-dem validate SCENARIO.yaml     check a scenario against the schema and build it
//   soilbin-dem effects [--json FILE]      the contact-effect catalogue with parameters
//   soilbin-dem shank --output FILE.stl [--rake-deg 45 --thickness 0.025 --fore-aft-width 0.11
//                     --length 0.533 --tip X,Y,Z]
//   soilbin-dem hash SCENARIO.yaml         the scenario hash that checkpoints carry
//   soilbin-dem bin BIN.yaml --speed MM_S --depth MM [--output-dir DIR] [--bed-cache DIR]
//                            [--threads N] [--seed N] [--effect-override FILE]  one virtual
//                            soil-bin condition (docs/soil-bin.md)
//   soilbin-dem sweep SCENARIO [--conditions FILE] [--seed N] [--effect-override FILE]
//                    [--table FILE] [--output-dir DIR] [--bed-cache DIR] [--max-parallel N]
//                    [--threads N]   SCENARIO: a sweep file or a bin file (then --conditions);
//                            the soil bin over speed x depth (x variants), parallel, resumable
//                    [--scheduler slurm [--slurm-partition P --slurm-account A --slurm-time T
//                     --slurm-mem M --slurm-cpus-per-task N --slurm-max-concurrent K
//                     --slurm-units-per-task N --slurm-sbatch LINE ...] [--no-wait] [--dry-run]
//                     [--slurm-collect]]
//                            the units as one Slurm job array (docs/scale-out.md)
//   soilbin-dem resolution BIN --speed MM_S --depth MM --diameters-mm D1 D2 D3 [--seeds 1 2 3]
//                    [--tolerance-percent 5] [--output-dir DIR] [--bed-cache DIR] [--threads N]
//                    [--no-figure]   the resolution check (docs/resolution.md)
//
// Flags and outputs are documented in docs/soilbin-dem.md; the scenario format in
// docs/dem-scenario.md. Exit codes: 0 ok, 1 failure, 2 usage.
#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/dem/effect.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "soilbin/soil_bin/effect_override.h"
#include "soilbin/soil_bin/liggghts_deck.h"
#include "soilbin/soil_bin/resolution.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"
#include "soilbin/sweep/slurm.h"
#include "soilbin/sweep/sweep.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using nlohmann::json;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-dem";

constexpr char kUsage[] =
    "usage: soilbin-dem COMMAND [options]\n"
    "commands:\n"
    "  run SCENARIO       run a scenario (outputs: energy.csv, geometry_forces.csv, VTK, "
    "checkpoint)\n"
    "  validate SCENARIO  check a scenario file against the schema and build it\n"
    "  effects            list the contact-effect catalogue\n"
    "  shank              write the article's injector shank as STL\n"
    "  hash SCENARIO      print the scenario hash carried by checkpoints\n"
    "  bin BIN            one virtual soil-bin condition (--speed, --depth): forces, steady "
    "draft,\n"
    "                     rupture, figures\n"
    "  sweep SCENARIO     the soil bin over a speed x depth grid (and model variants), parallel\n"
    "                     and resumable; writes the simulation table soilbin-validate reads.\n"
    "                     SCENARIO: a sweep file, or a bin file with --conditions FILE;\n"
    "                     --seed N, --effect-override FILE, --table FILE (docs/soilbin-dem.md);\n"
    "                     --scheduler slurm runs the units as a Slurm job array "
    "(docs/scale-out.md)\n"
    "  export liggghts BIN  one condition (--speed, --depth) as a LIGGGHTS 3.8 deck from the same\n"
    "                     bed; --ranks N also runs it (mpirun) and reads the draft back\n"
    "  resolution BIN     one condition at a ladder of particle sizes and seeds: draft and\n"
    "                     rupture with their scatter, Richardson extrapolation, a verdict\n"
    "                     (soilbin-dem resolution --help; docs/resolution.md)\n"
    "common options: -h/--help, -q/--quiet, -v/--verbose, --version\n";

Status Usage(const std::string& m) { return InvalidArgumentError(m + "\n" + kUsage); }

// This command as a scheduler task reruns it: the program's absolute path and the arguments.
std::vector<std::string> g_command_line;
cli::SchedulerFlagValues g_scheduler_values;  // Bound to the parser.

// Per-variant simulation table (speed_mm_s, depth_mm, outputs) for soilbin-validate.
sweep::SweepSummary VariantTable(const sweep::SweepSummary& all, std::size_t variant) {
  sweep::SweepSummary t;
  for (const auto& r : all.results) {
    if (sweep::Get(r.values, "variant_index") != static_cast<double>(variant)) continue;
    sweep::UnitResult row = r;
    std::erase_if(row.values, [](const auto& v) { return v.first == "variant_index"; });
    std::erase_if(row.outputs, [](const auto& v) { return v.first == "wall_seconds"; });
    t.results.push_back(row);
  }
  return t;
}

// --seed N: a non-negative integer (the bed's packing: fill positions and sizes).
Result<std::uint64_t> ParseSeed(const std::string& text) {
  if (text.empty() || text.size() > 19 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    return InvalidArgumentError("--seed: expected a non-negative integer, found '" + text + "'");
  }
  return std::stoull(text);
}

// The bin settings with --seed, and the variant(s) with --effect-override applied.
struct ModelFlags {
  std::optional<std::uint64_t> seed;
  std::optional<soil_bin::EffectOverride> effect_override;
};

Result<ModelFlags> ReadModelFlags(const po::variables_map& vm) {
  ModelFlags m;
  if (vm.count("seed")) {
    SOILBIN_ASSIGN_OR_RETURN(m.seed, ParseSeed(vm["seed"].as<std::string>()));
  }
  if (vm.count("effect-override")) {
    SOILBIN_ASSIGN_OR_RETURN(m.effect_override,
                             soil_bin::LoadEffectOverride(vm["effect-override"].as<std::string>()));
  }
  return m;
}

Status ApplyModelFlags(const ModelFlags& m, soil_bin::BinSettings* s,
                       std::vector<soil_bin::Variant>* variants) {
  if (m.seed) s->physics.seed = *m.seed;
  for (auto& v : *variants) {
    if (m.effect_override) {
      SOILBIN_RETURN_IF_ERROR(soil_bin::ApplyEffectOverride(*m.effect_override, *s, &v));
    }
    SOILBIN_RETURN_IF_ERROR(soil_bin::CheckVariantBuilds(*s, v));
  }
  return Status::Ok();
}

json OverrideJson(const soil_bin::EffectOverride& o) {
  json effects = json::array();
  for (const auto& e : o.effects) {
    effects.push_back(
        {{"effect", e.effect}, {"pair", e.pair}, {"parameter", e.parameter}, {"value", e.value}});
  }
  return {{"file", o.source.string()},
          {"sha256", o.sha256},
          {"status", o.status},
          {"effects", effects}};
}

// One condition's model: the bin file with --seed and --effect-override applied to its single
// variant (bin, export liggghts).
struct OneConditionModel {
  soil_bin::BinSettings settings;
  soil_bin::Variant variant;
};

Result<OneConditionModel> LoadOneConditionModel(const po::variables_map& vm, const fs::path& file) {
  SOILBIN_ASSIGN_OR_RETURN(const ModelFlags flags, ReadModelFlags(vm));
  OneConditionModel m;
  SOILBIN_ASSIGN_OR_RETURN(m.settings, soil_bin::LoadBinFile(file));
  std::vector<soil_bin::Variant> variant(1);
  SOILBIN_RETURN_IF_ERROR(ApplyModelFlags(flags, &m.settings, &variant));
  m.variant = variant[0];
  return m;
}

int RunBinCommand(const po::variables_map& vm) {
  if (!vm.count("scenario")) return ReportAndExit(kTool, Usage("bin: missing BIN"));
  const fs::path file = vm["scenario"].as<std::string>();
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  if (!vm.count("speed") || !vm.count("depth")) {
    return ReportAndExit(kTool, Usage("bin: --speed MM_S and --depth MM are required"));
  }
  auto model = LoadOneConditionModel(vm, file);
  if (!model.ok()) return ReportAndExit(kTool, model.status());
  soil_bin::BinSettings* s = &model->settings;
  const fs::path out = vm.count("output-dir") ? fs::path(vm["output-dir"].as<std::string>())
                                              : fs::path(s->name + "_out");
  const fs::path cache =
      vm.count("bed-cache") ? fs::path(vm["bed-cache"].as<std::string>()) : out / "beds";
  if (vm.count("threads")) s->num_threads = vm["threads"].as<int>();
  auto bed = soil_bin::PrepareBed(*s, cache, progress);
  if (!bed.ok()) return ReportAndExit(kTool, bed.status());
  soil_bin::RunBinOptions o;
  o.progress = progress;
  auto r = soil_bin::RunBin(*s, *bed, {vm["speed"].as<double>(), vm["depth"].as<double>()}, out, o,
                            model->variant);
  if (!r.ok()) return ReportAndExit(kTool, r.status());
  LogInfo("{}", r->ToString());
  for (const auto& w : r->warnings) LogWarning("{}", w);
  return kExitOk;
}

// soilbin-dem export liggghts BIN --speed MM_S --depth MM [--seed N] [--effect-override FILE]
//   [--bed-cache DIR] [--output-dir DIR] [--ranks N]: the condition as a LIGGGHTS 3.8 deck from
// the same prepared bed; with --ranks, run it over MPI and analyse the tool force as RunBin does.
int RunExportLiggghtsCommand(const po::variables_map& vm) {
  if (!vm.count("scenario")) return ReportAndExit(kTool, Usage("export liggghts: missing BIN"));
  if (!vm.count("speed") || !vm.count("depth")) {
    return ReportAndExit(kTool, Usage("export liggghts: --speed MM_S and --depth MM are required"));
  }
  const int ranks = vm.count("ranks") ? vm["ranks"].as<int>() : 0;
  if (ranks < 0) return ReportAndExit(kTool, Usage("--ranks must be >= 1"));
  const fs::path file = vm["scenario"].as<std::string>();
  auto model = LoadOneConditionModel(vm, file);
  if (!model.ok()) return ReportAndExit(kTool, model.status());
  const soil_bin::BinSettings* s = &model->settings;
  const soil_bin::Condition c{vm["speed"].as<double>(), vm["depth"].as<double>()};
  const fs::path out =
      vm.count("output-dir")
          ? fs::path(vm["output-dir"].as<std::string>())
          : fs::path(fmt::format("{}_liggghts_v{:g}_d{:g}", s->name, c.speed_mm_s, c.depth_mm));
  const fs::path cache =
      vm.count("bed-cache") ? fs::path(vm["bed-cache"].as<std::string>()) : out / "beds";
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  auto bed = soil_bin::PrepareBed(*s, cache, progress);
  if (!bed.ok()) return ReportAndExit(kTool, bed.status());
  auto deck = soil_bin::WriteLiggghtsDeck(*s, *bed, c, model->variant, out);
  if (!deck.ok()) return ReportAndExit(kTool, deck.status());
  LogInfo("wrote {} ({} particles, dt {:.4g} s, {} steps{})", deck->input.string(), deck->particles,
          deck->time_step, deck->steps, deck->rolling ? ", epsd3 rolling" : "");
  if (ranks == 0) return kExitOk;
  soil_bin::LiggghtsRunOptions lo;
  lo.ranks = ranks;
  auto run = soil_bin::RunLiggghtsDeck(*deck, *s, lo);
  if (!run.ok()) return ReportAndExit(kTool, run.status());
  LogInfo("{}", run->ToString());
  return run->steady_found ? kExitOk : kExitFailure;
}

// soilbin-dem sweep SCENARIO [--conditions FILE] [--seed N] [--effect-override FILE]
//                            [--table FILE] [--output-dir DIR] [--bed-cache DIR] ...
// Every input is read and checked before the bed is prepared, so that a bad flag or file costs
// no DEM time.
int RunSweepCommand(const po::variables_map& vm) {
  if (!vm.count("scenario")) return ReportAndExit(kTool, Usage("sweep: missing SCENARIO"));
  auto sched = cli::ResolveSchedulerFlags(g_scheduler_values, g_command_line);
  if (!sched.ok()) return ReportAndExit(kTool, Usage(sched.status().message()));
  const bool task_mode = sched->task_mode();
  // --engine liggghts --ranks N: each unit a LIGGGHTS deck run over MPI (docs/scale-out.md).
  soil_bin::Engine engine = soil_bin::Engine::kSoilbin;
  if (vm.count("engine")) {
    auto e = soil_bin::EngineFromString(vm["engine"].as<std::string>());
    if (!e.ok()) return ReportAndExit(kTool, Usage(e.status().message()));
    engine = *e;
  }
  const bool on_liggghts = engine == soil_bin::Engine::kLiggghts;
  soil_bin::LiggghtsRunOptions liggghts;
  if (vm.count("ranks")) {
    if (!on_liggghts) return ReportAndExit(kTool, Usage("--ranks needs --engine liggghts"));
    liggghts.ranks = vm["ranks"].as<int>();
    if (liggghts.ranks < 1) return ReportAndExit(kTool, Usage("--ranks must be >= 1"));
  }
  // A LIGGGHTS unit's mpirun needs its ranks as Slurm tasks (slots) of the array task.
  if (on_liggghts) sched->slurm.ntasks = liggghts.ranks;
  const fs::path file = vm["scenario"].as<std::string>();
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  const bool has_conditions = vm.count("conditions") > 0;
  auto f = soil_bin::LoadSweepScenario(file, !has_conditions);
  if (!f.ok()) return ReportAndExit(kTool, f.status());
  if (has_conditions) {
    auto c = soil_bin::LoadConditionsCsv(vm["conditions"].as<std::string>());
    if (!c.ok()) return ReportAndExit(kTool, c.status());
    f->conditions = std::move(*c);
  }
  auto flags = ReadModelFlags(vm);
  if (!flags.ok()) return ReportAndExit(kTool, flags.status());
  const std::optional<fs::path> table_file =
      vm.count("table") ? std::optional<fs::path>(vm["table"].as<std::string>()) : std::nullopt;
  if (table_file && f->variants.size() != 1) {
    return ReportAndExit(
        kTool, Usage(fmt::format("--table writes one simulation table, but {} has {} variants "
                                 "(use the per-variant tables in the output folder)",
                                 file.string(), f->variants.size())));
  }
  auto s = soil_bin::LoadBinFile(f->bin_file);
  if (!s.ok()) return ReportAndExit(kTool, s.status());
  if (const Status st = ApplyModelFlags(*flags, &*s, &f->variants); !st.ok()) {
    return ReportAndExit(kTool, st);
  }
  // Each planned run (one --table) keeps its own resumable state next to its table.
  fs::path out = fs::path(f->name + "_out");
  if (vm.count("output-dir")) {
    out = vm["output-dir"].as<std::string>();
  } else if (table_file) {
    out = fs::path(*table_file).replace_extension().string() + "_sweep";
  }
  const fs::path cache =
      vm.count("bed-cache") ? fs::path(vm["bed-cache"].as<std::string>()) : out / "beds";
  auto bed = soil_bin::PrepareBed(*s, cache, progress);
  if (!bed.ok()) return ReportAndExit(kTool, bed.status());
  LogInfo("{}", bed->ToString());
  const auto units = soil_bin::SweepUnits(*f);
  sweep::SweepOptions so;
  so.max_parallel = vm.count("max-parallel") ? vm["max-parallel"].as<int>() : f->max_parallel;
  if (so.max_parallel < 0) return ReportAndExit(kTool, Usage("--max-parallel must be >= 0"));
  so.progress = progress;
  if (task_mode) {
    // A Slurm task runs its share on the CPUs Slurm gave it, not on the node's cores.
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    const auto n = cpus ? ParseDouble(cpus) : std::nullopt;
    so.max_parallel = n && *n >= 1 ? static_cast<int>(*n) : 1;
    so.progress = false;
  }
  int threads = vm.count("threads") ? vm["threads"].as<int>() : f->threads_per_run;
  if (threads <= 0) {
    threads = sweep::RecommendedThreadsPerUnit(
        sweep::EffectiveParallelism(so, static_cast<int>(units.size())));
  }
  // One state folder per variant: each variant has its own fingerprint (with the override's
  // effects in the variant, so a resumed sweep never mixes runs of different overrides).
  sweep::SweepSummary all;
  json summary = {
      {"sweep", f->name},
      {"scenario", file.string()},
      {"scenario_kind", soil_bin::ToString(f->kind)},
      {"bin", s->name},
      {"seed", s->physics.seed},
      {"conditions", has_conditions ? json(vm["conditions"].as<std::string>()) : json(nullptr)},
      {"effect_override",
       flags->effect_override ? OverrideJson(*flags->effect_override) : json(nullptr)},
      {"bed",
       {{"hash", fmt::format("{:016x}", bed->bed_hash)},
        {"checkpoint", bed->checkpoint.string()},
        {"reused", bed->reused},
        {"particles", bed->particles},
        {"bulk_density_kg_m3", bed->bulk_density},
        {"core_bulk_density_kg_m3", bed->core_bulk_density},
        {"porosity", bed->porosity},
        {"prepare_seconds", bed->wall_seconds}}},
      {"threads_per_run", threads},
      {"version", VersionString()}};
  json variants = json::array();
  // One sweep per variant: its units, state folder and fingerprint.
  std::vector<sweep::SlurmSweep> sweeps(f->variants.size());
  for (std::size_t k = 0; k < f->variants.size(); ++k) {
    for (const auto& u : units) {
      if (sweep::Get(u.values, "variant_index") == static_cast<double>(k)) {
        sweeps[k].units.push_back(u);
      }
    }
    sweeps[k].options = so;
    sweeps[k].options.state_directory = out / "state" / f->variants[k].name;
    sweeps[k].options.fingerprint = soil_bin::SweepFingerprint(*s, *bed, f->variants[k]);
    if (on_liggghts) {
      sweeps[k].options.fingerprint =
          soil_bin::LiggghtsFingerprint(sweeps[k].options.fingerprint, liggghts);
    }
  }
  if (task_mode) {
    // A Slurm array task: exactly the units tasks.json gives it, results stored as a local run
    // stores them; the submitting command assembles the tables.
    std::vector<sweep::SweepOptions> options;
    for (const auto& sw : sweeps) options.push_back(sw.options);
    auto mine = sweep::ReadSlurmTask(*sched->task_file, sched->task, options);
    if (!mine.ok()) return ReportAndExit(kTool, mine.status());
    if (!vm.count("threads") && f->threads_per_run <= 0) {
      const int parallel = std::min<int>(so.max_parallel, static_cast<int>(mine->size()));
      threads = std::max(1, so.max_parallel / std::max(1, parallel));
    }
    const auto fn = on_liggghts
                        ? soil_bin::MakeLiggghtsUnitFunction(*s, *bed, f->variants, liggghts)
                        : soil_bin::MakeBinUnitFunction(*s, *bed, f->variants, threads);
    int task_failed = 0;
    for (auto& sw : sweeps) {
      sw.options.only_ids = sweep::TaskIdsFor(*mine, sw.options.state_directory);
      if (sw.options.only_ids.empty()) continue;
      auto sum = sweep::RunSweep(sw.units, fn, sw.options);
      if (!sum.ok()) return ReportAndExit(kTool, sum.status());
      LogInfo("task {}: {}", sched->task, sum->ToString());
      for (const auto& [id, m] : sum->failures) LogError("{}: {}", id, m);
      task_failed += sum->failed;
    }
    return task_failed > 0 ? kExitFailure : kExitOk;
  }
  if (sched->collect) {
    // --slurm-collect: the job of an earlier --no-wait submission, waited for and assembled.
    auto job = sweep::WaitForSubmittedJob(out / "slurm", sched->slurm);
    if (!job.ok()) return ReportAndExit(kTool, job.status());
    if (!job->empty()) LogInfo("slurm: job {} has left the queue", *job);
    for (auto& sw : sweeps) sw.options.run_missing = false;
  } else if (sched->scheduler == sweep::Scheduler::kSlurm) {
    auto sub = sweep::SubmitToSlurm(sweeps, sched->command_line, out / "slurm", sched->slurm,
                                    sched->dry_run);
    if (!sub.ok()) return ReportAndExit(kTool, sub.status());
    if (sched->dry_run) {
      std::cout << (sub->pending_units == 0 ? "# nothing to submit: every unit has a result\n"
                                            : sub->script_text);
      return kExitOk;
    }
    LogInfo("slurm: {}", sub->ToString());
    if (!sched->slurm.wait && sub->pending_units > 0) {
      LogInfo("rerun the same command without --no-wait to wait for job {} and write the tables",
              sub->job_id);
      return kExitOk;
    }
    // The tasks' stored results, assembled as a local run assembles them; a unit without one is
    // a failure (rerunning the command resubmits only those).
    for (auto& sw : sweeps) sw.options.run_missing = false;
  }
  const auto fn = on_liggghts ? soil_bin::MakeLiggghtsUnitFunction(*s, *bed, f->variants, liggghts)
                              : soil_bin::MakeBinUnitFunction(*s, *bed, f->variants, threads);
  int failed = 0;
  for (std::size_t k = 0; k < f->variants.size(); ++k) {
    const std::vector<sweep::Unit>& vu = sweeps[k].units;
    so = sweeps[k].options;
    LogInfo("variant {}: {} conditions, {} DEM thread(s) each", f->variants[k].name, vu.size(),
            threads);
    auto sum = sweep::RunSweep(vu, fn, so);
    if (!sum.ok()) return ReportAndExit(kTool, sum.status());
    LogInfo("variant {}: {}", f->variants[k].name, sum->ToString());
    for (const auto& [id, m] : sum->failures) LogError("{}: {}", id, m);
    failed += sum->failed;
    double wall = 0;
    for (const auto& r : sum->results) wall += r.wall_seconds;
    const fs::path table = out / (f->variants[k].name + ".csv");
    const Status st = sweep::WriteSweepTable(VariantTable(*sum, k), table);
    if (!st.ok()) return ReportAndExit(kTool, st);
    variants.push_back(
        {{"name", f->variants[k].name},
         {"table", table.string()},
         {"fingerprint", so.fingerprint},
         {"units", sum->units},
         {"ran", sum->ran},
         {"reused", sum->reused},
         {"failed", sum->failed},
         {"mean_seconds_per_condition", sum->results.empty() ? 0.0 : wall / sum->results.size()},
         {"wall_seconds", sum->wall_seconds}});
    all.results.insert(all.results.end(), sum->results.begin(), sum->results.end());
  }
  summary["variants"] = variants;
  Status st = sweep::WriteSweepTable(all, out / "all_units.csv");
  if (st.ok() && table_file) {
    // Only a complete table: the diagnosis takes an existing table as a finished run.
    if (failed == 0) {
      st = sweep::WriteSweepTable(VariantTable(all, 0), *table_file);
      summary["table"] = table_file->string();
    } else {
      LogError("{} not written: {} condition(s) failed (rerun the command to retry them)",
               table_file->string(), failed);
      summary["table"] = nullptr;
    }
  }
  if (st.ok()) st = WriteFileAtomically(out / "sweep_summary.json", summary.dump(2) + "\n");
  if (!st.ok()) return ReportAndExit(kTool, st);
  LogInfo("wrote {} (per variant: <variant>.csv){}", (out / "all_units.csv").string(),
          table_file && failed == 0 ? " and " + table_file->string() : "");
  return failed > 0 ? kExitFailure : kExitOk;
}

// The flags of `soilbin-dem resolution`.
struct ResolutionFlags {
  std::string bin;
  double speed_mm_s = 0, depth_mm = 0;
  std::vector<double> diameters_mm;
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  double tolerance_percent = 5;
  double target_draft_cv_percent = 2, target_rupture_cv_percent = 5;
  std::string output_dir, bed_cache;
  int threads = 1;
  bool no_figure = false;
};

Status RunResolution(const ResolutionFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(soil_bin::BinSettings s, soil_bin::LoadBinFile(f.bin));
  soil_bin::ResolutionOptions o;
  for (double mm : f.diameters_mm) o.diameters.push_back(1e-3 * mm);
  o.seeds = f.seeds;
  o.condition = {f.speed_mm_s, f.depth_mm};
  o.tolerance = 1e-2 * f.tolerance_percent;
  o.target_draft_cv = 1e-2 * f.target_draft_cv_percent;
  o.target_rupture_cv = 1e-2 * f.target_rupture_cv_percent;
  o.num_threads = f.threads;
  o.figure = !f.no_figure;
  o.progress = GetVerbosity() == Verbosity::kVerbose;
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError("resolution: " + error);
  const fs::path out =
      f.output_dir.empty() ? fs::path(s.name + "_resolution") : fs::path(f.output_dir);
  const fs::path cache = f.bed_cache.empty() ? out / "beds" : fs::path(f.bed_cache);
  SOILBIN_ASSIGN_OR_RETURN(soil_bin::ResolutionSummary sum,
                           soil_bin::RunResolutionStudy(s, o, out, cache));
  std::cout << sum.ToString() << "\n";
  for (const auto& p : sum.outputs) LogInfo("wrote {}", p.string());
  return Status::Ok();
}

int RunResolutionCommand(int argc, char** argv) {
  ResolutionFlags f;
  po::options_description d(
      "soilbin-dem resolution BIN --speed MM_S --depth MM --diameters-mm D1 D2 D3 [options]");
  // clang-format off
  d.add_options()
      ("bin", po::value(&f.bin)->required(), "soil-bin file (positional)")
      ("speed", po::value(&f.speed_mm_s)->required(), "travel speed (mm/s)")
      ("depth", po::value(&f.depth_mm)->required(), "working depth (mm)")
      ("diameters-mm", po::value(&f.diameters_mm)->multitoken()->required(),
       "the ladder: at least three particle diameters (mm)")
      ("seeds", po::value(&f.seeds)->multitoken(), "bed seeds per size (default 1 2 3)")
      ("tolerance-percent", po::value(&f.tolerance_percent),
       "converged when the finest size is within this of the extrapolated value (default 5)")
      ("target-draft-cv-percent", po::value(&f.target_draft_cv_percent),
       "seed-to-seed CV of the draft to size the travel for (default 2)")
      ("target-rupture-cv-percent", po::value(&f.target_rupture_cv_percent),
       "seed-to-seed CV of the rupture area to size the travel for (default 5)")
      ("output-dir", po::value(&f.output_dir), "output folder (default BIN_NAME_resolution)")
      ("bed-cache", po::value(&f.bed_cache), "folder of prepared beds (default OUTPUT_DIR/beds)")
      ("threads", po::value(&f.threads), "DEM threads per run (default 1)")
      ("no-figure", po::bool_switch(&f.no_figure), "no resolution.png/.svg");
  // clang-format on
  po::positional_options_description pos;
  pos.add("bin", 1);
  return cli::ParseAndRun(std::string(kTool) + " resolution", argc, argv, d, &pos,
                          [&] { return RunResolution(f); });
}

// The flags each subcommand of the shared option list takes (besides -h, -q, -v and SCENARIO).
const std::map<std::string, std::set<std::string>>& SubcommandFlags() {
  static const auto* flags = [] {
    const std::set<std::string> model = {"seed", "effect-override", "bed-cache", "output-dir"};
    auto* m = new std::map<std::string, std::set<std::string>>{
        {"run", {"output-dir", "threads", "restart", "steps", "summary-json"}},
        {"validate", {}},
        {"hash", {}},
        {"effects", {"json"}},
        {"shank", {"output", "rake-deg", "thickness", "fore-aft-width", "length", "tip"}},
        {"bin", {"speed", "depth", "threads"}},
        {"export-liggghts", {"speed", "depth", "ranks"}},
        {"sweep",
         {"conditions",
          "table",
          "max-parallel",
          "threads",
          "engine",
          "ranks",
          "scheduler",
          "slurm-partition",
          "slurm-account",
          "slurm-time",
          "slurm-mem",
          "slurm-cpus-per-task",
          "slurm-max-concurrent",
          "slurm-units-per-task",
          "slurm-sbatch",
          "dry-run",
          "no-wait",
          "slurm-collect",
          "slurm-task-file",
          "slurm-task"}}};
    for (const char* c : {"bin", "export-liggghts", "sweep"})
      (*m)[c].insert(model.begin(), model.end());
    return m;
  }();
  return *flags;
}

Status CheckFlagsBelong(const std::string& cmd, const po::variables_map& vm) {
  const auto it = SubcommandFlags().find(cmd);
  if (it == SubcommandFlags().end()) return Status::Ok();  // Unknown: reported later.
  for (const auto& [name, value] : vm) {
    if (value.defaulted() || name == "help" || name == "quiet" || name == "verbose" ||
        name == "scenario" || it->second.count(name)) {
      continue;
    }
    std::string owners;
    for (const auto& [other, names] : SubcommandFlags()) {
      if (names.count(name)) owners += (owners.empty() ? "" : ", ") + other;
    }
    const std::string shown = cmd == "export-liggghts" ? "export liggghts" : cmd;
    return Usage(fmt::format("--{} is not a flag of `soilbin-dem {}`{}", name, shown,
                             owners.empty() ? "" : " (it belongs to: " + owners + ")"));
  }
  return Status::Ok();
}

int Run(int argc, char** argv) {
  if (argc < 2) return ReportAndExit(kTool, Usage("missing command"));
  g_command_line = {cli::ThisProgram(argv[0])};
  for (int i = 1; i < argc; ++i) g_command_line.emplace_back(argv[i]);
  std::string cmd = argv[1];
  if (cmd == "resolution") return RunResolutionCommand(argc - 1, argv + 1);
  // `export liggghts BIN`: the format is the second word.
  int skip = 1;
  if (cmd == "export") {
    if (argc < 3 || std::string(argv[2]) != "liggghts") {
      return ReportAndExit(kTool, Usage("export: expected `export liggghts BIN ...`"));
    }
    cmd = "export-liggghts";
    skip = 2;
  }
  if (cmd == "--help" || cmd == "-h") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (cmd == "--version") {
    std::cout << VersionString() << "\n";
    return kExitOk;
  }
  po::options_description opts("options");
  opts.add_options()("help,h", "show this help")("quiet,q", "errors only")(
      "verbose,v", "debug messages")("output-dir", po::value<std::string>(),
                                     "run: output directory (default: the scenario's)")(
      "threads", po::value<int>(), "run: OpenMP threads (0: all cores; default: the scenario's)")(
      "restart", po::value<std::string>(), "run: continue from a checkpoint of this scenario")(
      "steps", po::value<long long>(), "run: total steps (overrides duration)")(
      "summary-json", po::value<std::string>(), "run: write the run summary as JSON")(
      "json", po::value<std::string>(), "effects: write the catalogue as JSON")(
      "output,o", po::value<std::string>(), "shank: STL file to write")(
      "rake-deg", po::value<double>()->default_value(45.0), "shank: rake angle (deg)")(
      "thickness", po::value<double>()->default_value(0.025), "shank: soil-facing width (m)")(
      "fore-aft-width", po::value<double>()->default_value(0.110), "shank: fore-aft width (m)")(
      "length", po::value<double>()->default_value(0.533), "shank: length along the axis (m)")(
      "tip", po::value<std::string>()->default_value("0,0,0"), "shank: lowest point X,Y,Z (m)")(
      "speed", po::value<double>(), "bin, export: travel speed (mm/s)")(
      "depth", po::value<double>(), "bin, export: working depth (mm)")(
      "ranks", po::value<int>(),
      "export liggghts: also run the deck with mpirun -np N liggghts and read the draft back; "
      "sweep --engine liggghts: MPI ranks per condition (default 1)")(
      "engine", po::value<std::string>(),
      "sweep: soilbin (the bundled core, default) or liggghts (each condition a LIGGGHTS deck "
      "over MPI)")("bed-cache", po::value<std::string>(),
                   "bin, sweep: folder of prepared beds (default: OUTPUT_DIR/beds)")(
      "max-parallel", po::value<int>(), "sweep: conditions at once (0: the cores)")(
      "conditions", po::value<std::string>(),
      "sweep: CSV of the conditions (speed_mm_s, depth_mm), replacing the file's grid/list")(
      "seed", po::value<std::string>(),
      "bin, sweep: the DEM model's seed (the bed's packing; default: the physics file's)")(
      "effect-override", po::value<std::string>(),
      "bin, sweep: effects to switch on over every variant (soilbin-effect-override/1 JSON)")(
      "table", po::value<std::string>(),
      "sweep: also write the simulation table here (one variant; default output folder: "
      "FILE without extension + _sweep)")("scenario", po::value<std::string>(), "scenario file");
  cli::AddSchedulerFlags(&opts, &g_scheduler_values, /*with_no_wait=*/true);
  po::positional_options_description pos;
  pos.add("scenario", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc - skip, argv + skip).options(opts).positional(pos).run(),
              vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return ReportAndExit(kTool, Usage(e.what()));
  }
  if (vm.count("help")) {
    std::cout << kUsage << opts;
    return kExitOk;
  }
  // A flag of another subcommand is a usage error, not silently ignored.
  if (const Status st = CheckFlagsBelong(cmd, vm); !st.ok()) return ReportAndExit(kTool, st);
  if (vm.count("quiet")) SetVerbosity(Verbosity::kQuiet);
  if (vm.count("verbose")) SetVerbosity(Verbosity::kVerbose);

  if (cmd == "effects") {
    json all = json::array();
    for (const auto& e : dem::EffectCatalogue::Get().effects()) {
      const dem::EffectInfo& info = e->info();
      std::cout << fmt::format("{}  ({}; stage {})\n  {}\n  reference: {}\n  strength: {}\n",
                               info.name, info.title, dem::ToString(info.stage), info.description,
                               info.reference,
                               info.strength_parameter.empty() ? "-" : info.strength_parameter);
      json params = json::array();
      for (const auto& p : info.parameters) {
        std::cout << fmt::format("    {:<32} [{}] {:g} .. {:g}, default {:g}: {}\n", p.name, p.unit,
                                 p.min_value, p.max_value, p.default_value, p.description);
        params.push_back({{"name", p.name},
                          {"unit", p.unit},
                          {"min", p.min_value},
                          {"max", p.max_value},
                          {"default", p.default_value},
                          {"description", p.description}});
      }
      json exponents = json::object();
      for (const auto& [name, k] : info.size_exponents) {
        std::cout << fmt::format("    coarse graining: {} x s^{:g}\n", name, k);
        exponents[name] = k;
      }
      all.push_back({{"name", info.name},
                     {"title", info.title},
                     {"stage", dem::ToString(info.stage)},
                     {"description", info.description},
                     {"reference", info.reference},
                     {"strength_parameter", info.strength_parameter},
                     {"state_size", info.state_size},
                     {"size_exponents", exponents},
                     {"parameters", params}});
    }
    if (vm.count("json")) {
      const Status s = WriteFileAtomically(vm["json"].as<std::string>(), all.dump(2) + "\n");
      if (!s.ok()) return ReportAndExit(kTool, s);
    }
    return kExitOk;
  }
  if (cmd == "shank") {
    if (!vm.count("output"))
      return ReportAndExit(kTool, Usage("shank: --output FILE.stl is required"));
    dem::ShankParameters p;
    p.rake_angle_deg = vm["rake-deg"].as<double>();
    p.thickness = vm["thickness"].as<double>();
    p.fore_aft_width = vm["fore-aft-width"].as<double>();
    p.length = vm["length"].as<double>();
    const auto parts = Split(vm["tip"].as<std::string>(), ',');
    if (parts.size() != 3) return ReportAndExit(kTool, Usage("--tip takes X,Y,Z"));
    for (int k = 0; k < 3; ++k) {
      const auto v = ParseDouble(parts[k]);
      if (!v) return ReportAndExit(kTool, Usage("--tip takes three numbers"));
      p.tip[k] = *v;
    }
    std::string error;
    if (!p.IsValid(&error)) return ReportAndExit(kTool, Usage("shank: " + error));
    const Status s =
        dem::WriteStlAscii(vm["output"].as<std::string>(), dem::GenerateShank(p), "shank");
    if (!s.ok()) return ReportAndExit(kTool, s);
    LogInfo("wrote {} (12 triangles)", vm["output"].as<std::string>());
    return kExitOk;
  }
  if (cmd == "bin") return RunBinCommand(vm);
  if (cmd == "export-liggghts") return RunExportLiggghtsCommand(vm);
  if (cmd == "sweep") return RunSweepCommand(vm);
  if (cmd != "run" && cmd != "validate" && cmd != "hash") {
    return ReportAndExit(kTool, Usage("unknown command '" + cmd + "'"));
  }
  if (!vm.count("scenario")) return ReportAndExit(kTool, Usage(cmd + ": missing SCENARIO"));
  auto scenario = dem::LoadScenarioFile(vm["scenario"].as<std::string>());
  if (!scenario.ok()) return ReportAndExit(kTool, scenario.status());
  if (cmd == "hash") {
    std::cout << fmt::format("{:016x}\n", scenario->Hash());
    return kExitOk;
  }
  if (cmd == "validate") {
    auto sim = dem::BuildSimulation(*scenario);
    if (!sim.ok()) return ReportAndExit(kTool, sim.status());
    LogInfo("{}: valid; {} particles, {} geometries, dt {:.4g} s ({:.0f}% of Rayleigh {:.4g} s)",
            scenario->name, (*sim)->particles().size(), (*sim)->geometries().size(),
            (*sim)->time_step(), 100 * (*sim)->time_step() / (*sim)->rayleigh_time_step(),
            (*sim)->rayleigh_time_step());
    return kExitOk;
  }
  dem::RunOptions ro;
  if (vm.count("threads")) ro.num_threads = vm["threads"].as<int>();
  if (ro.num_threads < -1) return ReportAndExit(kTool, Usage("--threads must be >= 0"));
  if (vm.count("output-dir")) ro.output_directory = vm["output-dir"].as<std::string>();
  if (vm.count("restart")) ro.restart = vm["restart"].as<std::string>();
  if (vm.count("steps")) ro.steps_override = vm["steps"].as<long long>();
  ro.progress = GetVerbosity() != Verbosity::kQuiet;
  auto sum = dem::RunScenario(*scenario, ro);
  if (!sum.ok()) return ReportAndExit(kTool, sum.status());
  LogInfo("{}: {}", scenario->name, sum->ToString());
  if (vm.count("summary-json")) {
    json j = {{"scenario", scenario->name},
              {"scenario_hash", fmt::format("{:016x}", sum->scenario_hash)},
              {"steps", sum->steps},
              {"particles", sum->particles},
              {"time_step_s", sum->time_step},
              {"rayleigh_time_step_s", sum->rayleigh_time_step},
              {"stable_time_step_s", sum->stable_time_step},
              {"loop_seconds", sum->wall_seconds},
              {"particle_steps_per_second", sum->particle_steps_per_second},
              {"bytes_per_particle", sum->bytes_per_particle},
              {"neighbor_rebuilds", sum->stats.neighbor_rebuilds},
              {"resorts", sum->stats.resorts},
              {"neighbor_pairs", sum->stats.neighbor_pairs},
              {"touching_pairs", sum->stats.touching_pairs},
              {"energy_balance_error", sum->energy_balance_error},
              {"version", VersionString()}};
    json outs = json::array();
    for (const auto& p : sum->outputs) outs.push_back(p.string());
    j["outputs"] = outs;
    const Status s = WriteFileAtomically(vm["summary-json"].as<std::string>(), j.dump(2) + "\n");
    if (!s.ok()) return ReportAndExit(kTool, s);
  }
  return kExitOk;
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) { return soilbin::Run(argc, argv); }
