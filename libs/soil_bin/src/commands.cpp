#include "soilbin/soil_bin/commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/soil_bin/effect_override.h"
#include "soilbin/soil_bin/liggghts_deck.h"
#include "soilbin/soil_bin/resolution.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"
#include "soilbin/sweep/slurm.h"
#include "soilbin/sweep/sweep.h"

namespace soilbin::soil_bin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

json OverrideJson(const EffectOverride& o) {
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

// The seed and the effect override, read and checked.
struct ModelChanges {
  std::optional<std::uint64_t> seed;
  std::optional<EffectOverride> effect_override;
};

Result<ModelChanges> ReadModelFlags(const ModelFlags& f) {
  ModelChanges m;
  if (f.seed) {
    SOILBIN_ASSIGN_OR_RETURN(m.seed, ParseSeed(*f.seed));
  }
  if (f.effect_override) {
    SOILBIN_ASSIGN_OR_RETURN(m.effect_override, LoadEffectOverride(*f.effect_override));
  }
  return m;
}

// The bin settings with the seed, and the variant(s) with the effect override applied.
Status ApplyModelFlags(const ModelChanges& m, BinSettings* s, std::vector<Variant>* variants) {
  if (m.seed) s->physics.seed = *m.seed;
  for (auto& v : *variants) {
    if (m.effect_override) {
      SOILBIN_RETURN_IF_ERROR(ApplyEffectOverride(*m.effect_override, *s, &v));
    }
    SOILBIN_RETURN_IF_ERROR(CheckVariantBuilds(*s, v));
  }
  return Status::Ok();
}

// One condition's model: the bin file with the seed and the effect override applied to its
// single variant (bin, export liggghts).
struct OneConditionModel {
  BinSettings settings;
  Variant variant;
};

Result<OneConditionModel> LoadOneConditionModel(const ModelFlags& flags, const fs::path& file) {
  SOILBIN_ASSIGN_OR_RETURN(const ModelChanges changes, ReadModelFlags(flags));
  OneConditionModel m;
  SOILBIN_ASSIGN_OR_RETURN(m.settings, LoadBinFile(file));
  std::vector<Variant> variant(1);
  SOILBIN_RETURN_IF_ERROR(ApplyModelFlags(changes, &m.settings, &variant));
  m.variant = variant[0];
  return m;
}

}  // namespace

Status RunBinCommand(const BinFlags& f) {
  if (f.bin.empty()) return InvalidArgumentError("bin: missing BIN");
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  if (!f.speed_mm_s || !f.depth_mm) {
    return InvalidArgumentError("bin: --speed MM_S and --depth MM are required");
  }
  SOILBIN_ASSIGN_OR_RETURN(OneConditionModel model, LoadOneConditionModel(f.model, f.bin));
  BinSettings* s = &model.settings;
  const fs::path out =
      f.model.output_dir ? fs::path(*f.model.output_dir) : fs::path(s->name + "_out");
  const fs::path cache = f.model.bed_cache ? fs::path(*f.model.bed_cache) : out / "beds";
  if (f.threads) s->num_threads = *f.threads;
  SOILBIN_ASSIGN_OR_RETURN(const BedSummary bed, PrepareBed(*s, cache, progress));
  if (!(f.checkpoint_every_s >= 0)) {
    return InvalidArgumentError("bin: --checkpoint-every must be >= 0 seconds");
  }
  RunBinOptions o;
  o.progress = progress;
  o.checkpoint_every_s = f.checkpoint_every_s;
  SOILBIN_ASSIGN_OR_RETURN(const BinRunSummary r,
                           RunBin(*s, bed, {*f.speed_mm_s, *f.depth_mm}, out, o, model.variant));
  LogInfo("{}", r.ToString());
  for (const auto& w : r.warnings) LogWarning("{}", w);
  return Status::Ok();
}

Status RunExportLiggghtsCommand(const ExportLiggghtsFlags& f) {
  if (f.bin.empty()) return InvalidArgumentError("export liggghts: missing BIN");
  if (!f.speed_mm_s || !f.depth_mm) {
    return InvalidArgumentError("export liggghts: --speed MM_S and --depth MM are required");
  }
  const int ranks = f.ranks.value_or(0);
  if (ranks < 0) return InvalidArgumentError("--ranks must be >= 1");
  SOILBIN_ASSIGN_OR_RETURN(const OneConditionModel model, LoadOneConditionModel(f.model, f.bin));
  const BinSettings* s = &model.settings;
  const Condition c{*f.speed_mm_s, *f.depth_mm};
  const fs::path out =
      f.model.output_dir
          ? fs::path(*f.model.output_dir)
          : fs::path(fmt::format("{}_liggghts_v{:g}_d{:g}", s->name, c.speed_mm_s, c.depth_mm));
  const fs::path cache = f.model.bed_cache ? fs::path(*f.model.bed_cache) : out / "beds";
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  SOILBIN_ASSIGN_OR_RETURN(const BedSummary bed, PrepareBed(*s, cache, progress));
  SOILBIN_ASSIGN_OR_RETURN(const LiggghtsDeck deck,
                           WriteLiggghtsDeck(*s, bed, c, model.variant, out));
  LogInfo("wrote {} ({} particles, dt {:.4g} s, {} steps{})", deck.input.string(), deck.particles,
          deck.time_step, deck.steps, deck.rolling ? ", epsd3 rolling" : "");
  if (ranks == 0) return Status::Ok();
  LiggghtsRunOptions lo;
  lo.ranks = ranks;
  SOILBIN_ASSIGN_OR_RETURN(const LiggghtsRun run, RunLiggghtsDeck(deck, *s, lo));
  LogInfo("{}", run.ToString());
  if (!run.steady_found) return DataError("the LIGGGHTS run's draft has no steady state");
  return Status::Ok();
}

// Every input is read and checked before the bed is prepared, so that a bad flag or file costs
// no DEM time.
Status RunSweepCommand(const SweepFlags& f) {
  if (f.scenario.empty()) return InvalidArgumentError("sweep: missing SCENARIO");
  if (!(f.checkpoint_every_s >= 0)) {
    return InvalidArgumentError("sweep: --checkpoint-every must be >= 0 seconds");
  }
  auto sched =
      f.scheduling ? f.scheduling() : Result<sweep::SchedulingOptions>(sweep::SchedulingOptions());
  if (!sched.ok()) return InvalidArgumentError(sched.status().message());
  const bool task_mode = sched->task_mode();
  // --engine liggghts --ranks N: each unit a LIGGGHTS deck run over MPI (docs/scale-out.md).
  Engine engine = Engine::kSoilbin;
  if (f.engine) {
    auto e = EngineFromString(*f.engine);
    if (!e.ok()) return InvalidArgumentError(e.status().message());
    engine = *e;
  }
  const bool on_liggghts = engine == Engine::kLiggghts;
  LiggghtsRunOptions liggghts;
  if (f.ranks) {
    if (!on_liggghts) return InvalidArgumentError("--ranks needs --engine liggghts");
    liggghts.ranks = *f.ranks;
    if (liggghts.ranks < 1) return InvalidArgumentError("--ranks must be >= 1");
  }
  // A LIGGGHTS unit's mpirun needs its ranks as Slurm tasks (slots) of the array task.
  if (on_liggghts) sched->slurm.ntasks = liggghts.ranks;
  const fs::path file = f.scenario;
  const bool progress = GetVerbosity() != Verbosity::kQuiet;
  const bool has_conditions = f.conditions.has_value();
  SOILBIN_ASSIGN_OR_RETURN(SweepFile sw, LoadSweepScenario(file, !has_conditions));
  if (has_conditions) {
    SOILBIN_ASSIGN_OR_RETURN(sw.conditions, LoadConditionsCsv(*f.conditions));
  }
  SOILBIN_ASSIGN_OR_RETURN(const ModelChanges flags, ReadModelFlags(f.model));
  const std::optional<fs::path> table_file =
      f.table ? std::optional<fs::path>(*f.table) : std::nullopt;
  if (table_file && sw.variants.size() != 1) {
    return InvalidArgumentError(
        fmt::format("--table writes one simulation table, but {} has {} "
                    "variants (use the per-variant tables in the output "
                    "folder)",
                    file.string(), sw.variants.size()));
  }
  SOILBIN_ASSIGN_OR_RETURN(BinSettings settings, LoadBinFile(sw.bin_file));
  BinSettings* s = &settings;
  SOILBIN_RETURN_IF_ERROR(ApplyModelFlags(flags, s, &sw.variants));
  // Each planned run (one --table) keeps its own resumable state next to its table.
  fs::path out = fs::path(sw.name + "_out");
  if (f.model.output_dir) {
    out = *f.model.output_dir;
  } else if (table_file) {
    out = fs::path(*table_file).replace_extension().string() + "_sweep";
  }
  const fs::path cache = f.model.bed_cache ? fs::path(*f.model.bed_cache) : out / "beds";
  // The bed is prepared alone, before the conditions: on --threads when given, else the bin's.
  BinSettings bed_settings = *s;
  if (f.threads) bed_settings.num_threads = *f.threads;
  SOILBIN_ASSIGN_OR_RETURN(const BedSummary prepared, PrepareBed(bed_settings, cache, progress));
  const BedSummary* bed = &prepared;
  LogInfo("{}", bed->ToString());
  const auto units = SweepUnits(sw);
  sweep::SweepOptions so;
  so.max_parallel = f.max_parallel ? *f.max_parallel : sw.max_parallel;
  if (so.max_parallel < 0) return InvalidArgumentError("--max-parallel must be >= 0");
  so.progress = progress;
  if (task_mode) {
    // A Slurm task runs its share on the CPUs Slurm gave it, not on the node's cores.
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    const auto n = cpus ? ParseDouble(cpus) : std::nullopt;
    so.max_parallel = n && *n >= 1 ? static_cast<int>(*n) : 1;
    so.progress = false;
  }
  int threads = f.threads ? *f.threads : sw.threads_per_run;
  if (threads <= 0) {
    threads = sweep::RecommendedThreadsPerUnit(
        sweep::EffectiveParallelism(so, static_cast<int>(units.size())));
  }
  // One state folder per variant: each variant has its own fingerprint (with the override's
  // effects in the variant, so a resumed sweep never mixes runs of different overrides).
  sweep::SweepSummary all;
  json summary = {{"sweep", sw.name},
                  {"scenario", file.string()},
                  {"scenario_kind", ToString(sw.kind)},
                  {"bin", s->name},
                  {"seed", s->physics.seed},
                  {"conditions", has_conditions ? json(*f.conditions) : json(nullptr)},
                  {"effect_override",
                   flags.effect_override ? OverrideJson(*flags.effect_override) : json(nullptr)},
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
  std::vector<sweep::SlurmSweep> sweeps(sw.variants.size());
  for (std::size_t k = 0; k < sw.variants.size(); ++k) {
    for (const auto& u : units) {
      if (sweep::Get(u.values, "variant_index") == static_cast<double>(k)) {
        sweeps[k].units.push_back(u);
      }
    }
    sweeps[k].options = so;
    sweeps[k].options.state_directory = out / "state" / sw.variants[k].name;
    sweeps[k].options.fingerprint = SweepFingerprint(*s, *bed, sw.variants[k]);
    if (on_liggghts) {
      sweeps[k].options.fingerprint = LiggghtsFingerprint(sweeps[k].options.fingerprint, liggghts);
    }
  }
  if (task_mode) {
    // A Slurm array task: exactly the units tasks.json gives it, results stored as a local run
    // stores them; the submitting command assembles the tables.
    std::vector<sweep::SweepOptions> options;
    for (const auto& sw : sweeps) options.push_back(sw.options);
    auto mine = sweep::ReadSlurmTask(*sched->task_file, sched->task, options);
    if (!mine.ok()) return mine.status();
    if (!f.threads && sw.threads_per_run <= 0) {
      const int parallel = std::min<int>(so.max_parallel, static_cast<int>(mine->size()));
      threads = std::max(1, so.max_parallel / std::max(1, parallel));
    }
    const auto fn = on_liggghts
                        ? MakeLiggghtsUnitFunction(*s, *bed, sw.variants, liggghts)
                        : MakeBinUnitFunction(*s, *bed, sw.variants, threads, f.checkpoint_every_s);
    int task_failed = 0;
    for (auto& sw : sweeps) {
      sw.options.only_ids = sweep::TaskIdsFor(*mine, sw.options.state_directory);
      if (sw.options.only_ids.empty()) continue;
      auto sum = sweep::RunSweep(sw.units, fn, sw.options);
      if (!sum.ok()) return sum.status();
      LogInfo("task {}: {}", sched->task, sum->ToString());
      for (const auto& [id, m] : sum->failures) LogError("{}: {}", id, m);
      task_failed += sum->failed;
    }
    if (task_failed > 0) {
      return DataError(fmt::format("task {}: {} unit(s) failed", sched->task, task_failed));
    }
    return Status::Ok();
  }
  if (sched->collect) {
    // --slurm-collect: the job of an earlier --no-wait submission, waited for and assembled.
    auto job = sweep::WaitForSubmittedJob(out / "slurm", sched->slurm);
    if (!job.ok()) return job.status();
    if (!job->empty()) LogInfo("slurm: job {} has left the queue", *job);
    for (auto& sw : sweeps) sw.options.run_missing = false;
  } else if (sched->scheduler == sweep::Scheduler::kSlurm) {
    auto sub = sweep::SubmitToSlurm(sweeps, sched->command_line, out / "slurm", sched->slurm,
                                    sched->dry_run);
    if (!sub.ok()) return sub.status();
    if (sched->dry_run) {
      std::cout << (sub->pending_units == 0 ? "# nothing to submit: every unit has a result\n"
                                            : sub->script_text);
      return Status::Ok();
    }
    LogInfo("slurm: {}", sub->ToString());
    if (!sched->slurm.wait && sub->pending_units > 0) {
      LogInfo("rerun the same command without --no-wait to wait for job {} and write the tables",
              sub->job_id);
      return Status::Ok();
    }
    // The tasks' stored results, assembled as a local run assembles them; a unit without one is
    // a failure (rerunning the command resubmits only those).
    for (auto& sw : sweeps) sw.options.run_missing = false;
  }
  const auto fn = on_liggghts
                      ? MakeLiggghtsUnitFunction(*s, *bed, sw.variants, liggghts)
                      : MakeBinUnitFunction(*s, *bed, sw.variants, threads, f.checkpoint_every_s);
  int failed = 0;
  for (std::size_t k = 0; k < sw.variants.size(); ++k) {
    const std::vector<sweep::Unit>& vu = sweeps[k].units;
    so = sweeps[k].options;
    LogInfo("variant {}: {} conditions, {} DEM thread(s) each", sw.variants[k].name, vu.size(),
            threads);
    auto sum = sweep::RunSweep(vu, fn, so);
    if (!sum.ok()) return sum.status();
    LogInfo("variant {}: {}", sw.variants[k].name, sum->ToString());
    for (const auto& [id, m] : sum->failures) LogError("{}: {}", id, m);
    failed += sum->failed;
    double wall = 0;
    for (const auto& r : sum->results) wall += r.wall_seconds;
    const fs::path table = out / (sw.variants[k].name + ".csv");
    SOILBIN_RETURN_IF_ERROR(sweep::WriteSweepTable(VariantTable(*sum, k), table));
    variants.push_back(
        {{"name", sw.variants[k].name},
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
  SOILBIN_RETURN_IF_ERROR(st);
  LogInfo("wrote {} (per variant: <variant>.csv){}", (out / "all_units.csv").string(),
          table_file && failed == 0 ? " and " + table_file->string() : "");
  if (failed > 0) return DataError(fmt::format("{} condition(s) failed", failed));
  return Status::Ok();
}

Status RunResolutionCommand(const ResolutionFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(BinSettings s, LoadBinFile(f.bin));
  ResolutionOptions o;
  for (double mm : f.diameters_mm) o.diameters.push_back(1e-3 * mm);
  o.seeds = f.seeds;
  o.condition = {f.speed_mm_s, f.depth_mm};
  o.tolerance = 1e-2 * f.tolerance_percent;
  o.target_draft_cv = 1e-2 * f.target_draft_cv_percent;
  o.target_rupture_cv = 1e-2 * f.target_rupture_cv_percent;
  o.num_threads = f.threads;
  o.checkpoint_every_s = f.checkpoint_every_s;
  o.figure = !f.no_figure;
  o.progress = GetVerbosity() == Verbosity::kVerbose;
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError("resolution: " + error);
  const fs::path out =
      f.output_dir.empty() ? fs::path(s.name + "_resolution") : fs::path(f.output_dir);
  const fs::path cache = f.bed_cache.empty() ? out / "beds" : fs::path(f.bed_cache);
  SOILBIN_ASSIGN_OR_RETURN(ResolutionSummary sum, RunResolutionStudy(s, o, out, cache));
  std::cout << sum.ToString() << "\n";
  for (const auto& p : sum.outputs) LogInfo("wrote {}", p.string());
  return Status::Ok();
}

}  // namespace soilbin::soil_bin
