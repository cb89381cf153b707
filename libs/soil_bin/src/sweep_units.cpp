#include <fmt/format.h>

#include "soilbin/core/logging.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/version.h"
#include "soilbin/soil_bin/sweep_file.h"

namespace soilbin::soil_bin {

std::vector<sweep::Unit> SweepUnits(const SweepFile& f) {
  std::vector<sweep::Unit> units;
  for (std::size_t k = 0; k < f.variants.size(); ++k) {
    for (const Condition& c : f.conditions) {
      sweep::Unit u;
      u.values = {{"speed_mm_s", c.speed_mm_s}, {"depth_mm", c.depth_mm}};
      u.id = f.variants[k].name + "_" + sweep::MakeUnitId(u.values, {"v", "d"});
      u.values.emplace_back("variant_index", static_cast<double>(k));
      units.push_back(u);
    }
  }
  return units;
}

std::string SweepFingerprint(const BinSettings& s, const BedSummary& bed, const Variant& v) {
  return Sha256Hex(fmt::format("{}\n{}\nbed={:016x}\n{}", s.CanonicalText(), v.CanonicalText(),
                               bed.bed_hash, VersionString()));
}

sweep::UnitFunction MakeBinUnitFunction(const BinSettings& s, const BedSummary& bed,
                                        const std::vector<Variant>& variants, int threads,
                                        double checkpoint_every_s) {
  return [s, bed, variants, threads, checkpoint_every_s](
             const sweep::Unit& u, const std::filesystem::path& dir) -> Result<sweep::UnitResult> {
    const double vi = sweep::Get(u.values, "variant_index");
    const std::size_t k = std::isnan(vi) ? 0 : static_cast<std::size_t>(vi);
    if (k >= variants.size()) {
      return InvalidArgumentError(fmt::format("unit {}: variant index {} out of range", u.id, vi));
    }
    Condition c{sweep::Get(u.values, "speed_mm_s"), sweep::Get(u.values, "depth_mm")};
    RunBinOptions o;
    o.num_threads = threads;
    o.checkpoint_every_s = checkpoint_every_s;
    SOILBIN_ASSIGN_OR_RETURN(const BinRunSummary r, RunBin(s, bed, c, dir, o, variants[k]));
    LogInfo("{}", r.ToString());
    sweep::UnitResult out;
    out.values = u.values;
    out.outputs = r.Outputs();
    out.outputs.emplace_back("wall_seconds", r.wall_seconds);
    out.wall_seconds = r.wall_seconds;
    return out;
  };
}

}  // namespace soilbin::soil_bin
