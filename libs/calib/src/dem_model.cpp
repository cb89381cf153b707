#include "soilbin/calib/dem_model.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <type_traits>

#include "soilbin/calib/problem.h"
#include "soilbin/calibration_tests/compression.h"
#include "soilbin/calibration_tests/cone.h"
#include "soilbin/calibration_tests/repose.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "soilbin/sweep/slurm.h"
#include "soilbin/sweep/sweep.h"

namespace soilbin::calib {
namespace {

namespace ct = calibration_tests;

// Bed and numerics options, shared by every test; false when `key` is not one of them.
template <typename Options>
bool ApplyBedOption(const std::string& key, double v, Options* o) {
  if (key == "particle_diameter")
    o->bed.particle_diameter = v;
  else if (key == "container_diameter")
    o->bed.container_diameter = v;
  else if (key == "bed_height")
    o->bed.bed_height = v;
  else if (key == "seed")
    o->bed.seed = static_cast<std::uint64_t>(v);
  else if (key == "rayleigh_fraction")
    o->numerics.rayleigh_fraction = v;
  else if (key == "threads")
    o->numerics.num_threads = static_cast<int>(v);
  else
    return key == "full_size";  // Read by FullSize().
  return true;
}

// A test's options by name (the calibration file's tests[].options): the shared bed options,
// then those of the column tests (cone, compression) and of each test alone.
template <typename Options>
Status ApplyTestOptions(const std::vector<std::pair<std::string, double>>& given,
                        const std::string& test, Options* o) {
  constexpr bool kCone = std::is_same_v<Options, ct::ConeOptions>;
  constexpr bool kCompression = std::is_same_v<Options, ct::CompressionOptions>;
  for (const auto& [key, v] : given) {
    if (ApplyBedOption(key, v, o)) continue;
    if constexpr (kCone || kCompression) {
      if (key == "fill_friction_scale") {
        o->bed.fill_friction_scale = v;
        continue;
      }
      if (key == "speed_up") {
        o->speed_up = v;
        continue;
      }
    }
    if constexpr (kCone) {
      if (key == "max_depth") {
        o->max_depth = v;
        continue;
      }
    }
    if constexpr (kCompression) {
      if (key == "travel") {
        o->travel = v;
        continue;
      }
    }
    return InvalidArgumentError(fmt::format("tests[{}]: unknown option '{}'", test, key));
  }
  return Status::Ok();
}

bool FullSize(const std::vector<std::pair<std::string, double>>& given) {
  for (const auto& [k, v] : given)
    if (k == "full_size") return v != 0.0;
  return false;
}

// A test's options for one unit: the reduced size unless `full_size`, the file's options, the
// unit's threads unless the file gives them, the bed's seed moved by the replicate number, the
// unit's folder, no figure.
template <typename Options>
Result<Options> UnitOptions(const std::vector<std::pair<std::string, double>>& given,
                            const std::string& test, int threads, std::uint64_t replicate,
                            const std::filesystem::path& dir) {
  Options o = FullSize(given) ? Options() : Options::Reduced();
  SOILBIN_RETURN_IF_ERROR(ApplyTestOptions(given, test, &o));
  if (o.numerics.num_threads == 0) o.numerics.num_threads = threads;
  o.bed.seed += replicate;
  o.output_directory = dir / test;
  o.write_figure = false;
  return o;
}

// The sweep value naming a replicate of a point already in the batch (see EvaluateBatch).
constexpr char kReplicate[] = "replicate";

class SweepDemModel : public ResponseModel {
 public:
  SweepDemModel(CalibrationFile file, dem::Scenario soil, DemModelOptions options)
      : file_(std::move(file)), soil_(std::move(soil)), options_(std::move(options)) {}

  std::string Describe() const override { return "DEM virtual tests (libs/calibration_tests)"; }

  Status Check() const {
    for (const auto& t : file_.problem.targets) {
      if (t.test == "compression" || t.test == "cone" || t.test == "repose") continue;
      return FailedPreconditionError(fmt::format(
          "target '{}': virtual test '{}' is not available in this build (available: {})", t.name,
          t.test, AvailableDemTests()));
    }
    return Status::Ok();
  }

  Result<std::vector<std::vector<double>>> EvaluateBatch(
      const std::vector<std::vector<double>>& points) override {
    // A point that appears again in the batch (a design's replicated centre runs) is a
    // replicate: the same parameters on a bed packed from another seed (the seed of every test
    // plus the replicate number), so replicates measure the DEM's packing scatter (the pure
    // error of the response surfaces) instead of repeating one deterministic run. The first
    // occurrence keeps the plain id, so a later single run of the same point reuses it.
    std::vector<sweep::Unit> units;
    std::map<std::string, int> seen;
    for (const auto& p : points) {
      sweep::Unit u;
      std::string key;
      for (std::size_t j = 0; j < p.size(); ++j) {
        u.values.emplace_back(file_.problem.parameters[j].name, p[j]);
        key += fmt::format("{}={:.17g};", file_.problem.parameters[j].name, p[j]);
      }
      const int replicate = seen[key]++;
      if (replicate > 0) {
        u.values.emplace_back(kReplicate, replicate);
        key += fmt::format("{}={};", kReplicate, replicate);
      }
      u.id = "p" + Sha256Hex(key).substr(0, 16);
      units.push_back(u);
    }
    sweep::SweepOptions so;
    so.state_directory = options_.state_directory;
    so.max_parallel = options_.max_parallel;
    so.progress = options_.progress;
    so.fingerprint = Fingerprint();
    const sweep::SchedulingOptions& sched = options_.scheduling;
    const std::filesystem::path job_dir =
        options_.state_directory / "slurm" / fmt::format("batch_{}", batch_++);
    if (sched.task_mode() &&
        std::filesystem::absolute(*sched.task_file).lexically_normal().parent_path() ==
            std::filesystem::absolute(job_dir).lexically_normal()) {
      RunTaskShareAndExit(units, so);
    }
    if (sched.task_mode()) {
      // An earlier batch than the task's: replayed from its stored results.
      so.run_missing = false;
      so.progress = false;
    } else if (sched.scheduler == sweep::Scheduler::kSlurm) {
      SOILBIN_ASSIGN_OR_RETURN(const sweep::SlurmSubmission sub,
                               sweep::SubmitToSlurm({{units, so}}, sched.command_line, job_dir,
                                                    sched.slurm, sched.dry_run));
      if (sched.dry_run && sub.pending_units > 0) {
        // The first batch that would be submitted; later batches depend on its results.
        std::fputs(sub.script_text.c_str(), stdout);
        std::fflush(stdout);
        std::exit(0);
      }
      if (sub.pending_units > 0) LogInfo("slurm: {}", sub.ToString());
      so.run_missing = false;
    }
    const int threads = sweep::RecommendedThreadsPerUnit(
        sweep::EffectiveParallelism(so, static_cast<int>(units.size())));
    auto fn = [this, threads](const sweep::Unit& unit,
                              const std::filesystem::path& dir) -> Result<sweep::UnitResult> {
      return RunUnit(unit, dir, threads);
    };
    SOILBIN_ASSIGN_OR_RETURN(const sweep::SweepSummary summary, sweep::RunSweep(units, fn, so));
    if (!summary.failures.empty())
      return DataError(fmt::format("{} of {} DEM runs failed; first: {}: {}",
                                   summary.failures.size(), units.size(), summary.failures[0].first,
                                   summary.failures[0].second));
    std::map<std::string, const sweep::UnitResult*> by_id;
    for (const auto& r : summary.results) by_id[r.id] = &r;
    std::vector<std::vector<double>> out;
    for (const auto& u : units) {
      auto it = by_id.find(u.id);
      if (it == by_id.end()) return InternalError("sweep lost unit " + u.id);
      std::vector<double> y;
      for (const auto& t : file_.problem.targets)
        y.push_back(sweep::Get(it->second->outputs, t.name));
      out.push_back(y);
    }
    return out;
  }

 private:
  // A Slurm task at its own batch: runs exactly its share (on the CPUs Slurm gave it), then ends
  // the process; the submitting command assembles the batch and goes on.
  [[noreturn]] void RunTaskShareAndExit(const std::vector<sweep::Unit>& units,
                                        sweep::SweepOptions so) const {
    const sweep::SchedulingOptions& sched = options_.scheduling;
    auto mine = sweep::ReadSlurmTask(*sched.task_file, sched.task, {so});
    int code = 0;
    if (!mine.ok()) {
      LogError("{}", mine.status().ToString());
      code = 1;
    } else {
      const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
      const auto n = cpus ? ParseDouble(cpus) : std::nullopt;
      so.max_parallel = n && *n >= 1 ? static_cast<int>(*n) : 1;
      so.progress = false;
      so.only_ids = sweep::TaskIdsFor(*mine, so.state_directory);
      const int parallel = std::min<int>(so.max_parallel, static_cast<int>(so.only_ids.size()));
      const int threads = std::max(1, so.max_parallel / std::max(1, parallel));
      auto fn = [this, threads](const sweep::Unit& unit,
                                const std::filesystem::path& dir) -> Result<sweep::UnitResult> {
        return RunUnit(unit, dir, threads);
      };
      auto summary = so.only_ids.empty() ? Result<sweep::SweepSummary>(sweep::SweepSummary())
                                         : sweep::RunSweep(units, fn, so);
      if (!summary.ok()) {
        LogError("{}", summary.status().ToString());
        code = 1;
      } else {
        LogInfo("task {}: {}", sched.task, summary->ToString());
        for (const auto& [id, m] : summary->failures) LogError("{}: {}", id, m);
        code = summary->failed > 0 ? 1 : 0;
      }
    }
    std::fflush(stdout);
    std::fflush(stderr);
    std::exit(code);
  }

  const std::vector<std::pair<std::string, double>>& TestOptions(const std::string& test) const {
    static const std::vector<std::pair<std::string, double>> kNone;
    for (const auto& t : file_.tests)
      if (t.name == test) return t.options;
    return kNone;
  }

  std::string Fingerprint() const {
    std::string f = soil_.CanonicalText();
    for (const auto& t : file_.tests) {
      f += t.name;
      for (const auto& [k, v] : t.options) f += fmt::format("{}={:.17g}", k, v);
    }
    for (const auto& t : file_.problem.targets) f += t.name + t.test;
    for (const auto& p : file_.problem.parameters)
      f += fmt::format("{}:{}:{}:{}:{}:{}", p.name, ToString(p.mapping.kind), p.mapping.material,
                       p.mapping.effect, p.mapping.effect_name, p.mapping.scale);
    return Sha256Hex(f);
  }

  Result<sweep::UnitResult> RunUnit(const sweep::Unit& unit, const std::filesystem::path& dir,
                                    int threads) const {
    dem::Scenario s = soil_;
    std::vector<double> values;
    for (const auto& p : file_.problem.parameters)
      values.push_back(sweep::Get(unit.values, p.name));
    SOILBIN_RETURN_IF_ERROR(ApplyParameters(file_.problem.parameters, values, &s));
    std::uint64_t replicate = 0;
    for (const auto& [k, v] : unit.values)
      if (k == kReplicate) replicate = static_cast<std::uint64_t>(v);
    sweep::UnitResult r;
    r.id = unit.id;
    r.values = unit.values;
    std::set<std::string> tests;
    for (const auto& t : file_.problem.targets) tests.insert(t.test);
    for (const std::string& test : tests) {
      const auto& given = TestOptions(test);
      if (test == "compression") {
        SOILBIN_ASSIGN_OR_RETURN(const auto o, UnitOptions<ct::CompressionOptions>(
                                                   given, test, threads, replicate, dir));
        SOILBIN_ASSIGN_OR_RETURN(const ct::CompressionSummary c, ct::RunConfinedCompression(s, o));
        r.outputs.emplace_back("compaction_energy_J", c.compaction_energy_j);
        r.outputs.emplace_back("max_stress_kPa", c.max_stress_kpa);
        r.outputs.emplace_back("compression_particles", static_cast<double>(c.particles));
      } else if (test == "repose") {
        SOILBIN_ASSIGN_OR_RETURN(
            const auto o, UnitOptions<ct::ReposeOptions>(given, test, threads, replicate, dir));
        SOILBIN_ASSIGN_OR_RETURN(const ct::ReposeSummary c, ct::RunAngleOfRepose(s, o));
        r.outputs.emplace_back("repose_deg", c.repose_deg);
        r.outputs.emplace_back("repose_se_deg", c.repose_se_deg);
      } else if (test == "cone") {
        SOILBIN_ASSIGN_OR_RETURN(
            const auto o, UnitOptions<ct::ConeOptions>(given, test, threads, replicate, dir));
        SOILBIN_ASSIGN_OR_RETURN(const ct::ConeSummary c, ct::RunConePenetrometer(s, o));
        r.outputs.emplace_back("max_cone_index_kPa", c.max_cone_index_kpa);
        r.outputs.emplace_back("cone_particles", static_cast<double>(c.particles));
      }
    }
    // Targets read their value by name; a target named after an output of its test gets it,
    // otherwise the test's main output.
    for (const auto& t : file_.problem.targets) {
      bool have = false;
      for (const auto& [k, v] : r.outputs) have = have || k == t.name;
      if (have) continue;
      const char* main = t.test == "compression" ? "compaction_energy_J"
                         : t.test == "cone"      ? "max_cone_index_kPa"
                                                 : "repose_deg";
      r.outputs.emplace_back(t.name, sweep::Get(r.outputs, main));
    }
    return r;
  }

  CalibrationFile file_;
  dem::Scenario soil_;
  DemModelOptions options_;
  int batch_ = 0;  // Batches this command has evaluated so far (each its own Slurm job).
};

}  // namespace

std::string AvailableDemTests() { return "repose, compression, cone"; }

Result<std::unique_ptr<ResponseModel>> MakeDemModel(const CalibrationFile& file,
                                                    const DemModelOptions& options) {
  if (file.soil_model.empty())
    return InvalidArgumentError(
        fmt::format("{}: the DEM model needs 'soil_model'", file.source.string()));
  SOILBIN_ASSIGN_OR_RETURN(dem::Scenario soil, dem::LoadScenarioFile(file.soil_model));
  {
    dem::Scenario probe = soil;
    std::vector<double> centre;
    for (const auto& p : file.problem.parameters)
      centre.push_back(p.fixed ? p.fixed_value : p.AsFactor().centre());
    SOILBIN_RETURN_IF_ERROR(ApplyParameters(file.problem.parameters, centre, &probe));
  }
  auto m = std::make_unique<SweepDemModel>(file, std::move(soil), options);
  SOILBIN_RETURN_IF_ERROR(m->Check());
  return std::unique_ptr<ResponseModel>(std::move(m));
}

}  // namespace soilbin::calib
