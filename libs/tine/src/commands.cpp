#include "soilbin/tine/commands.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/tine/soil_strength.h"
#include "soilbin/tine/tine_model.h"

namespace soilbin::tine {
namespace {

Result<std::vector<double>> ParseNumbers(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  for (const std::string& s : SplitList(text)) {
    auto v = ParseDouble(s);
    if (!v) return InvalidArgumentError(fmt::format("{}: expected numbers, found '{}'", flag, s));
    out.push_back(*v);
  }
  return out;
}

}  // namespace

Result<ModelSetup> ToSetup(const ModelFlags& f) {
  ModelSetup s;
  SOILBIN_ASSIGN_OR_RETURN(s.options.model, FailureModelFromString(f.model));
  s.soil.unit_weight = f.bulk_density * kGravity;
  s.soil.cohesion = f.cohesion_kpa * 1000.0;
  s.soil.friction_angle_deg = f.friction_deg;
  s.soil.tool_friction_angle_deg = f.tool_friction_deg;
  s.soil.adhesion = f.adhesion_kpa * 1000.0;
  s.soil.surcharge = f.surcharge_kpa * 1000.0;
  s.tool.width = f.width_mm / 1000.0;
  s.tool.rake_angle_deg = f.rake_deg;
  s.options.inertia_factor = f.inertia_factor;
  s.options.lateral_share = f.lateral_share;
  std::string why;
  if (!s.soil.IsValid(&why) || !s.tool.IsValid(&why) || !s.options.IsValid(&why))
    return InvalidArgumentError(why);
  return s;
}

Result<std::vector<Condition>> ToConditions(const ConditionFlags& f) {
  if (!f.conditions.empty()) {
    if (!f.speeds.empty() || !f.depths.empty())
      return InvalidArgumentError("give --conditions or --speeds/--depths, not both");
    return ReadConditions(f.conditions);
  }
  if (f.speeds.empty() || f.depths.empty())
    return InvalidArgumentError("give --conditions CSV, or both --speeds and --depths");
  SOILBIN_ASSIGN_OR_RETURN(auto v, ParseNumbers("--speeds", f.speeds));
  SOILBIN_ASSIGN_OR_RETURN(auto d, ParseNumbers("--depths", f.depths));
  for (double x : v)
    if (!(x >= 0)) return InvalidArgumentError("--speeds: values must be >= 0 mm/s");
  for (double x : d)
    if (!(x >= 0)) return InvalidArgumentError("--depths: values must be >= 0 mm");
  return GridConditions(v, d);
}

Status RunPredict(const PredictFlags& flags, std::ostream& out) {
  SOILBIN_ASSIGN_OR_RETURN(ModelSetup s, ToSetup(flags.model));
  SOILBIN_ASSIGN_OR_RETURN(TinePrediction p, PredictTine(s.soil, s.tool, flags.depth_mm / 1000.0,
                                                         flags.speed_mm_s / 1000.0, s.options));
  out << fmt::format(
      "model {}\nspeed_mm_s {}\ndepth_mm {}\ndraft_N {:.3f}\n"
      "vertical_N {:.3f}\nrupture_mm2 {:.1f}\nwidth_mm {:.2f}\n"
      "height_mm {:.2f}\ncritical_depth_mm {:.2f}\n"
      "crescent_depth_mm {:.2f}\nfailure_angle_deg {:.2f}\n"
      "rupture_distance_mm {:.2f}\n"
      "draft_weight_N {:.3f}\ndraft_cohesion_N {:.3f}\n"
      "draft_surcharge_N {:.3f}\ndraft_adhesion_N {:.3f}\n"
      "draft_inertia_N {:.3f}\ndraft_lateral_N {:.3f}\n",
      flags.model.model, flags.speed_mm_s, flags.depth_mm, p.draft, p.vertical,
      p.rupture_area * 1e6, p.rupture_width * 1e3, p.rupture_height * 1e3, p.critical_depth * 1e3,
      p.crescent_depth * 1e3, p.failure_angle_deg, p.rupture_distance * 1e3, p.draft_weight,
      p.draft_cohesion, p.draft_surcharge, p.draft_adhesion, p.draft_inertia, p.draft_lateral);
  return Status::Ok();
}

Status RunTable(const TableFlags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(ModelSetup s, ToSetup(flags.model));
  SOILBIN_ASSIGN_OR_RETURN(auto conditions, ToConditions(flags.conditions));
  SOILBIN_ASSIGN_OR_RETURN(auto rows, PredictConditions(conditions, s));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(flags.out, FormatSimulationTable(rows)));
  LogInfo("wrote {} ({} conditions, {})", flags.out, rows.size(), DescribeSetup(s));
  return Status::Ok();
}

Status RunFingerprints(const FingerprintsFlags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(ModelSetup s, ToSetup(flags.model));
  SOILBIN_ASSIGN_OR_RETURN(auto conditions, ToConditions(flags.conditions));
  FingerprintSetOptions o;
  o.outputs = SplitList(flags.outputs);
  o.experiment = flags.experiment;
  for (const std::string& name : SplitList(flags.candidates)) {
    SOILBIN_ASSIGN_OR_RETURN(TineTerm t, TineTermFromString(name));
    double ref = DefaultReference(s, t);
    if (t == TineTerm::kCohesion && flags.reference_cohesion_kpa >= 0)
      ref = flags.reference_cohesion_kpa * 1000;
    if (t == TineTerm::kAdhesion && flags.reference_adhesion_kpa >= 0)
      ref = flags.reference_adhesion_kpa * 1000;
    if (t == TineTerm::kInertia && flags.reference_inertia >= 0) ref = flags.reference_inertia;
    if (t == TineTerm::kLateralFailure && flags.reference_lateral >= 0)
      ref = flags.reference_lateral;
    o.candidates.push_back({t, ref});
  }
  SOILBIN_ASSIGN_OR_RETURN(auto summary, WriteFingerprintSet(flags.out_dir, conditions, s, o));
  LogInfo("wrote {} ({} fingerprints over {} conditions)", summary.manifest.string(),
          summary.fingerprints.size(), conditions.size());
  return Status::Ok();
}

Status RunStrength(const StrengthFlags& f, std::ostream& out) {
  const double gamma = f.bulk_density * kGravity;
  double phi = f.friction_deg;
  bool any = false;
  if (!f.direct_shear.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(auto fit, ReadDirectShear(f.direct_shear));
    out << fmt::format(
        "direct shear ({} specimens): c = {:.2f} kPa (SE {:.2f}), phi = {:.2f} deg (SE "
        "{:.2f}), R2 = {:.4f}\n",
        fit.num_points, fit.cohesion / 1000, fit.cohesion_se / 1000, fit.friction_angle_deg,
        fit.friction_angle_se_deg, fit.r_squared);
    phi = fit.friction_angle_deg;
    any = true;
  }
  if (f.cone_index_kpa >= 0) {
    const double c_max = CohesionUpperBound(f.cone_index_kpa * 1000, phi, gamma,
                                            f.cone_diameter_mm / 1000, f.cone_depth_mm / 1000);
    out << fmt::format("cone index {} kPa at {} mm: c <= {:.2f} kPa (phi = {:.2f} deg)\n",
                       f.cone_index_kpa, f.cone_depth_mm, c_max / 1000, phi);
    any = true;
  }
  if (f.energy_j >= 0) {
    const double area = std::numbers::pi * std::pow(f.plunger_mm / 2000, 2);
    const double stress = f.energy_j / (f.travel_mm / 1000) / area;
    const double c_max =
        CohesionUpperBound(stress, phi, gamma, f.plunger_mm / 1000, f.travel_mm / 1000);
    out << fmt::format(
        "confined compression {} J over {} mm (mean stress {:.1f} kPa): c <= {:.2f} kPa "
        "(phi = {:.2f} deg; order of magnitude)\n",
        f.energy_j, f.travel_mm, stress / 1000, c_max / 1000, phi);
    any = true;
  }
  if (f.repose_deg >= 0) {
    out << fmt::format("angle of repose {} deg: phi >= ~{} deg (loose pour)\n", f.repose_deg,
                       f.repose_deg);
    any = true;
  }
  if (!any)
    return InvalidArgumentError(
        "give at least one of --direct-shear, --cone-index-kpa, --compression-energy-j, "
        "--repose-deg");
  return Status::Ok();
}

}  // namespace soilbin::tine
