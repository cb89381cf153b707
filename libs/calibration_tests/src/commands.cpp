#include "soilbin/calibration_tests/commands.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <utility>
#include <vector>

#include "soilbin/calibration_tests/compression.h"
#include "soilbin/calibration_tests/cone.h"
#include "soilbin/calibration_tests/repose.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem/coarse_graining.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::calibration_tests {
namespace {

namespace fs = std::filesystem;

Status CheckSize(const CommonFlags& f) {
  if (f.size != "reduced" && f.size != "full")
    return InvalidArgumentError("--size must be 'reduced' or 'full', found '" + f.size + "'");
  return Status::Ok();
}

// The test's options at the chosen size with the common flags applied (roles, bed, numerics,
// figure, output).
template <typename Options>
Options OptionsFor(const CommonFlags& f) {
  Options o = f.size == "full" ? Options() : Options::Reduced();
  o.roles.soil = f.soil;
  o.roles.tool = f.tool;
  o.roles.container = f.container;
  if (f.particle_diameter > 0) o.bed.particle_diameter = f.particle_diameter;
  if (f.container_diameter > 0) o.bed.container_diameter = f.container_diameter;
  if (f.bed_height > 0) o.bed.bed_height = f.bed_height;
  if (f.fill_friction_scale >= 0) o.bed.fill_friction_scale = f.fill_friction_scale;
  if (f.rayleigh_fraction > 0) o.numerics.rayleigh_fraction = f.rayleigh_fraction;
  if (f.settle_max_time > 0) o.bed.settle_max_time = f.settle_max_time;
  if (f.settle_min_time >= 0) o.bed.settle_min_time = f.settle_min_time;
  if (f.seed >= 0) o.bed.seed = static_cast<std::uint64_t>(f.seed);
  if (!f.bed_cache.empty()) o.bed.cache_directory = f.bed_cache;
  o.numerics.num_threads = f.threads;
  o.numerics.progress = true;
  o.output_directory = f.out_dir;
  o.write_figure = !f.no_figure;
  return o;
}

// The soil model, coarse-grained from --calibrated-diameter to the run's particle diameter.
Result<dem::Scenario> LoadModel(const CommonFlags& f, double particle_diameter) {
  SOILBIN_ASSIGN_OR_RETURN(dem::Scenario model, dem::LoadScenarioFile(f.scenario));
  if (f.calibrated_diameter > 0) {
    SOILBIN_ASSIGN_OR_RETURN(const auto sum,
                             dem::CoarseGrain(particle_diameter / f.calibrated_diameter, &model));
    LogInfo("{}", sum.ToString());
  }
  return model;
}

// The size check, the test's options with the common flags, the model; then `adjust` sets the
// test's own flags (it may refuse one), `run` runs the test, and its outputs and summary are
// reported (stderr).
template <typename Options, typename Adjust, typename Run>
Status RunVirtualTest(const CommonFlags& f, const Adjust& adjust, const Run& run) {
  SOILBIN_RETURN_IF_ERROR(CheckSize(f));
  auto o = OptionsFor<Options>(f);
  SOILBIN_ASSIGN_OR_RETURN(dem::Scenario model, LoadModel(f, o.bed.particle_diameter));
  SOILBIN_RETURN_IF_ERROR(adjust(&o));
  SOILBIN_ASSIGN_OR_RETURN(auto s, run(model, o));
  for (const auto& p : s.outputs) LogInfo("wrote {}", p.string());
  std::cerr << s.ToString() << "\n";
  return Status::Ok();
}

}  // namespace

Status RunCone(const ConeFlags& flags) {
  return RunVirtualTest<ConeOptions>(
      flags.common,
      [&](ConeOptions* o) {
        if (flags.common.speed_up > 0) o->speed_up = flags.common.speed_up;
        if (flags.max_depth > 0) o->max_depth = flags.max_depth;
        for (const std::string& s : SplitList(flags.report_depths)) {
          try {
            o->report_depths.push_back(std::stod(s));
          } catch (...) {
            return InvalidArgumentError("--report-depths: expected numbers (m), found '" + s + "'");
          }
        }
        return Status::Ok();
      },
      [](const dem::Scenario& model, const ConeOptions& o) {
        return RunConePenetrometer(model, o);
      });
}

Status RunCompression(const CompressionFlags& flags) {
  return RunVirtualTest<CompressionOptions>(
      flags.common,
      [&](CompressionOptions* o) {
        if (flags.common.speed_up > 0) o->speed_up = flags.common.speed_up;
        if (flags.travel > 0) o->travel = flags.travel;
        return Status::Ok();
      },
      [](const dem::Scenario& model, const CompressionOptions& o) {
        return RunConfinedCompression(model, o);
      });
}

Status RunRepose(const ReposeFlags& flags) {
  return RunVirtualTest<ReposeOptions>(
      flags.common,
      [&](ReposeOptions* o) {
        if (flags.lift_speed > 0) o->lift_speed = flags.lift_speed;
        if (flags.max_time > 0) o->max_time = flags.max_time;
        o->floor_material = flags.floor;
        o->fit_window = flags.fit_window;
        if (flags.bin_width > 0) o->bin_width = flags.bin_width;
        return Status::Ok();
      },
      [](const dem::Scenario& model, const ReposeOptions& o) -> Result<ReposeSummary> {
        SOILBIN_ASSIGN_OR_RETURN(auto s, RunAngleOfRepose(model, o));
        if (!s.at_rest) LogWarning("the pile was still moving when measured (see at_rest)");
        return s;
      });
}

Status RunResultTable(const TableFlags& flags) {
  const std::vector<std::pair<std::string, std::string>> wanted = {
      {"compression_result.csv", "compaction_energy_J"},
      {"compression_result.csv", "max_stress_kPa"},
      {"repose_result.csv", "repose_deg"},
      {"cone_result.csv", "max_cone_index_kPa"}};
  std::vector<std::vector<std::string>> rows;
  for (const std::string& dir : SplitList(flags.results)) {
    for (const auto& [file, column] : wanted) {
      const fs::path path = fs::path(dir) / file;
      if (!fs::exists(path)) continue;
      SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(path));
      SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(column));
      if (t.num_rows() != 1) return DataError(path.string() + ": expected one result row");
      SOILBIN_ASSIGN_OR_RETURN(const double v, t.Number(0, c));
      for (const auto& r : rows) {
        if (r[0] == column) return DataError(column + " found twice (" + path.string() + ")");
      }
      rows.push_back({column, fmt::format("{:.10g}", v)});
    }
  }
  if (rows.empty()) return NotFoundError("no *_result.csv found in " + flags.results);
  SOILBIN_RETURN_IF_ERROR(
      WriteFileAtomically(flags.output, io::FormatCsv({"measurement", "value"}, rows)));
  LogInfo("wrote {} ({} measurements)", flags.output, rows.size());
  return Status::Ok();
}

}  // namespace soilbin::calibration_tests
