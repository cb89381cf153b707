// Settings, variants and the YAML files of the soil bin and of a soil-bin sweep.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "schemas/soil_bin_schema.h"
#include "schemas/sweep_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem/coarse_graining.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "soilbin/io/config_file.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;
using nlohmann::json;

double BinSettings::SectionX() const {
  return std::isnan(section_x) ? start_x + 0.5 * travel : section_x;
}
double BinSettings::SliceThickness() const {
  return std::isnan(slice_thickness) ? 2.0 * particle_diameter : slice_thickness;
}
double BinSettings::LoosenedDisplacement() const {
  return std::isnan(loosened_displacement) ? 0.5 * particle_diameter : loosened_displacement;
}
double BinSettings::SectionSpan() const {
  return std::isnan(section_span) ? 0.5 * travel : section_span;
}
std::vector<double> BinSettings::SectionPositions() const {
  if (rupture_sections <= 1) return {SectionX()};
  std::vector<double> x;
  for (int k = 0; k < rupture_sections; ++k) {
    x.push_back(SectionX() +
                SectionSpan() * (static_cast<double>(k) / (rupture_sections - 1) - 0.5));
  }
  return x;
}
double BinSettings::WallMargin() const {
  return std::isnan(wall_margin) ? 1.5 * particle_diameter : wall_margin;
}

double BinSettings::ToolFrontOffset() const {
  return shank.fore_aft_width * std::sin(shank.rake_angle_deg * std::numbers::pi / 180.0);
}

double BinSettings::RestSpeed(double speed_m_s) const {
  return std::isnan(rest_speed) ? 0.01 * speed_m_s : rest_speed;
}
double BinSettings::WakeDistance() const {
  return std::isnan(wake_distance) ? 2.0 * bed_height : wake_distance;
}

double BinSettings::CoarseGrainingFactor() const {
  return calibrated_diameter > 0 ? particle_diameter / calibrated_diameter : 1.0;
}

Result<SizingTerms> ComputeSizing(const BinSettings& s) {
  const BinSizing& z = s.sizing;
  if (!(z.max_speed_mm_s > 0) || !(z.max_depth_mm > 0)) {
    return InvalidArgumentError(
        "sizing: max_speed_mm_s and max_depth_mm (the fastest speed and the deepest depth the bin "
        "is for) must be given and positive");
  }
  std::string sub;
  if (!s.steady.IsValid(&sub)) return InvalidArgumentError("steady: " + sub);
  if (!s.shank.IsValid(&sub)) return InvalidArgumentError("shank: " + sub);
  SizingTerms r;
  r.speed_m_s = 1e-3 * z.max_speed_mm_s;
  r.depth_m = 1e-3 * z.max_depth_mm;
  const double alpha = s.shank.rake_angle_deg * std::numbers::pi / 180.0;
  if (std::isnan(z.failure_zone_depths)) {
    if (!(z.friction_angle_deg > 0 && z.friction_angle_deg < 90)) {
      return InvalidArgumentError("sizing.friction_angle_deg must be in (0, 90)");
    }
    // McKyes & Ali (1977): the passive wedge's rupture plane leaves the tool's tip at
    // beta = 45 deg - phi / 2 to the horizontal and the face rises at the rake angle alpha, so the
    // surface rupture lies d (cot alpha + cot beta) ahead of the tip.
    const double beta = (45.0 - 0.5 * z.friction_angle_deg) * std::numbers::pi / 180.0;
    r.failure_zone_depths = 1.0 / std::tan(alpha) + 1.0 / std::tan(beta);
  } else {
    r.failure_zone_depths = z.failure_zone_depths;
  }
  r.approach_depths = std::isnan(z.approach_depths) ? r.failure_zone_depths : z.approach_depths;
  if (!(r.failure_zone_depths > 0) || !(r.approach_depths >= 0)) {
    return InvalidArgumentError(
        "sizing: failure_zone_depths must be positive and approach_depths >= 0");
  }
  r.failure_zone_m = r.failure_zone_depths * r.depth_m;
  r.approach_m = r.approach_depths * r.depth_m;
  r.ramp_m = 0.5 * r.speed_m_s * s.ramp_time;
  r.running_half_s = s.steady.HalfWindow() / s.steady.rate_hz;
  r.steady_window_s = std::isnan(z.steady_window_s)
                          ? s.steady.min_duration_s + s.steady.running_window_s
                          : z.steady_window_s;
  if (!(r.steady_window_s >= s.steady.min_duration_s)) {
    return InvalidArgumentError(fmt::format(
        "sizing.steady_window_s {} s is shorter than the steady routine's min_duration_s {} s",
        r.steady_window_s, s.steady.min_duration_s));
  }
  r.travel_m = std::max(r.approach_m, r.ramp_m) +
               r.speed_m_s * (2 * r.running_half_s + r.steady_window_s + s.force_interval_s);
  r.tool_front_m = s.ToolFrontOffset();
  r.wall_margin_m = s.WallMargin();
  // The shank's rear face rises from the tip at the rake angle: it crosses the surface D cot(alpha)
  // behind the tip, and the back wall's margin is kept free behind that.
  r.start_x_m = r.depth_m / std::tan(alpha) + r.wall_margin_m;
  const double start = z.auto_start_x ? r.start_x_m : s.start_x;
  const double travel = z.auto_travel ? r.travel_m : s.travel;
  r.length_m = start + travel + r.tool_front_m + r.failure_zone_m + r.wall_margin_m;
  r.steady_from_m = start + std::max(r.approach_m, r.ramp_m) + r.speed_m_s * r.running_half_s;
  r.steady_to_m = start + travel - r.speed_m_s * (r.running_half_s + s.force_interval_s);
  return r;
}

bool BinSizing::AnyAuto() const {
  return auto_length || auto_travel || auto_start_x || auto_section_x || auto_section_span;
}

Status ApplySizing(BinSettings* s) {
  const BinSizing& z = s->sizing;
  if (!z.AnyAuto()) return Status::Ok();
  SOILBIN_ASSIGN_OR_RETURN(const SizingTerms r, ComputeSizing(*s));
  if ((z.auto_section_x || z.auto_section_span) && !(r.steady_to_m > r.steady_from_m)) {
    return InvalidArgumentError(fmt::format(
        "rupture: sections 'auto' need a steady stretch, but the travel {:.3f} m ends before the "
        "steady window can start at {:.3f} m from start_x (use tool.travel: auto)",
        z.auto_travel ? r.travel_m : s->travel,
        r.steady_from_m - (z.auto_start_x ? r.start_x_m : s->start_x)));
  }
  if (z.auto_start_x) s->start_x = r.start_x_m;
  if (z.auto_travel) s->travel = r.travel_m;
  if (z.auto_section_x) s->section_x = 0.5 * (r.steady_from_m + r.steady_to_m);
  if (z.auto_section_span) s->section_span = r.steady_to_m - r.steady_from_m;
  if (z.auto_length) s->length = r.length_m;
  return Status::Ok();
}

Status ToRunSize(const BinSettings& s, dem::Scenario* model) {
  if (!(s.calibrated_diameter > 0)) return Status::Ok();
  return dem::CoarseGrain(s.CoarseGrainingFactor(), model).status();
}

bool BinSettings::IsValid(std::string* error) const {
  std::string e;
  auto need = [&](bool ok, const std::string& m) {
    if (!ok && e.empty()) e = m;
  };
  need(length > 0 && width > 0 && height > 0, "bin length, width and height must be positive");
  need(particle_diameter > 0, "particles.diameter must be positive");
  need(diameter_spread >= 0 && diameter_spread < 1, "particles.spread must be in [0, 1)");
  need(target_bulk_density > 0, "bed.target_bulk_density must be positive");
  need(bed_height > 2 * particle_diameter && bed_height < height,
       "bed.height must exceed two particle diameters and stay below the bin height");
  need(settle_time > 0 && plate_speed > 0 && hold_time >= 0 && relax_time >= 0,
       "bed times and plate_speed must be positive");
  need(max_presses >= 1 && density_tolerance > 0 && density_tolerance < 1,
       "bed.max_presses must be >= 1 and bed.density_tolerance in (0, 1)");
  need(start_x > 0 && travel > 0 && ramp_time >= 0, "tool start_x and travel must be positive");
  need(force_interval_s > 0 && energy_interval_s > 0, "output intervals must be positive");
  need(wall_force_ratio > 0, "domain_check.wall_force_ratio must be positive");
  need(std::isnan(rest_speed) || rest_speed > 0, "active_zone.rest_speed must be positive");
  need(std::isnan(wake_distance) || wake_distance >= 0, "active_zone.wake_distance must be >= 0");
  need(zone_interval >= 1, "active_zone.interval must be >= 1");
  need(SliceThickness() > 0 && LoosenedDisplacement() > 0, "rupture settings must be positive");
  need(SectionX() > 0 && SectionX() < length, "rupture.section_x must lie inside the bin");
  need(rupture_sections >= 1 && rupture_sections <= 100, "rupture.sections must be in [1, 100]");
  need(SectionSpan() >= 0, "rupture.section_span must be >= 0");
  if (e.empty() && rupture_sections > 1) {
    const auto xs = SectionPositions();
    need(xs.front() > 0 && xs.back() < length,
         "rupture: the sections (section_x +/- section_span / 2) must lie inside the bin");
  }
  std::string sub;
  if (e.empty() && !shank.IsValid(&sub)) e = "shank: " + sub;
  if (e.empty() && !steady.IsValid(&sub)) e = "steady: " + sub;
  bool soil = false, tool = false;
  for (const auto& m : physics.materials) {
    soil |= m.name == soil_material;
    tool |= m.name == tool_material;
  }
  need(soil, "the model has no material '" + soil_material + "'");
  for (const auto& m : physics.materials) {
    need(m.name != kWallMaterial, "the model must not have a material named '" +
                                      std::string(kWallMaterial) + "' (the bin walls' own)");
  }
  if (mirror_plane) {
    for (const auto& m : physics.materials) {
      need(m.name != kMirrorMaterial,
           "bin.mirror_plane: the model must not have a material named '" +
               std::string(kMirrorMaterial) + "' (the plane's own)");
    }
    need(2 * particle_diameter < 0.5 * width - 0.5 * shank.thickness,
         "bin.mirror_plane: the half bin must be wider than the half shank plus two diameters");
  }
  need(tool, "the model has no material '" + tool_material + "'");
  if (e.empty() && sizing.given) {
    const auto terms = ComputeSizing(*this);
    if (!terms.ok()) e = terms.status().message();
  }
  need(calibrated_diameter >= 0, "particles.calibrated_diameter must be >= 0");
  if (e.empty() && calibrated_diameter > 0) {
    dem::Scenario scaled = physics;
    const Status st = ToRunSize(*this, &scaled);
    if (!st.ok()) e = "particles.calibrated_diameter: " + st.message();
  }
  if (!e.empty() && error) *error = e;
  return e.empty();
}

std::string BinSettings::CanonicalText() const {
  const auto& st = steady;
  return fmt::format(
             "soil_bin;{};{};{};box={},{},{};d={},{};bed={},{},{},{},{},{},{},{},{},{};shank={},{},"
             "{},{};"
             "tool={},{},{};out={},{};rupture={},{},{};check={},{};steady={},{},{},{},{},{},{},{}"
             "\n{}",
             name, soil_material, tool_material, length, width, height, particle_diameter,
             diameter_spread, target_bulk_density, bed_height, settle_time, preparation_friction,
             compact, plate_speed, hold_time, relax_time, max_presses, density_tolerance,
             shank.rake_angle_deg, shank.thickness, shank.fore_aft_width, shank.length, start_x,
             travel, ramp_time, force_interval_s, energy_interval_s, SectionX(), SliceThickness(),
             LoosenedDisplacement(), WallMargin(), wall_force_ratio, st.rate_hz, st.tolerance,
             st.running_window_s, st.min_duration_s, st.engage_fraction, st.spike_threshold,
             st.spike_window_s, static_cast<int>(st.resample), physics.CanonicalText()) +
         (calibrated_diameter > 0 ? fmt::format("\ncoarse_graining={}", calibrated_diameter)
                                  : std::string()) +
         (rupture_sections > 1 ? fmt::format("\nsections={},{}", rupture_sections, SectionSpan())
                               : std::string()) +
         (mirror_plane ? std::string("\nmirror_plane=1") : std::string()) +
         (active_zone
              ? fmt::format("\nactive_zone={},{},{}", rest_speed, WakeDistance(), zone_interval)
              : std::string()) +
         // The envelope changes the warnings (a condition outside it), so the sweep's outputs.
         (sizing.given ? fmt::format("\nsizing={},{}", sizing.max_speed_mm_s, sizing.max_depth_mm)
                       : std::string());
}

std::string Variant::CanonicalText() const {
  std::string t = "variant;" + name;
  for (const auto& p : pairs) {
    t += fmt::format(";pair={},{}", p.a, p.b);
    for (const auto& [k, v] : p.properties) t += fmt::format(";{}={}", k, v);
    for (const auto& e : p.effects) {
      t += ";effect=" + e.name;
      for (const auto& [k, v] : e.given) t += fmt::format(",{}={}", k, v);
    }
    for (const auto& r : p.remove_effects) t += ";remove=" + r;
  }
  return t;
}

Status ApplyVariant(const Variant& v, dem::Scenario* physics) {
  for (const auto& po : v.pairs) {
    dem::Scenario::Pair* pair = nullptr;
    for (auto& p : physics->pairs) {
      if ((p.a == po.a && p.b == po.b) || (p.a == po.b && p.b == po.a)) pair = &p;
    }
    if (!pair) {
      return InvalidArgumentError(
          fmt::format("variant '{}': the model has no pair [{}, {}]", v.name, po.a, po.b));
    }
    for (const auto& [k, val] : po.properties) {
      if (k == "restitution")
        pair->properties.restitution = val;
      else if (k == "friction")
        pair->properties.friction = val;
      else if (k == "rolling_friction")
        pair->properties.rolling_friction = val;
      else
        return InvalidArgumentError(
            fmt::format("variant '{}': unknown pair property '{}'", v.name, k));
    }
    auto& effects = pair->properties.effects;
    for (const auto& r : po.remove_effects) {
      std::erase_if(effects, [&](const dem::EffectSetting& e) { return e.name == r; });
    }
    for (const auto& e : po.effects) {
      bool replaced = false;
      for (auto& old : effects) {
        if (old.name == e.name) {
          old = e;
          replaced = true;
        }
      }
      if (!replaced) effects.push_back(e);
    }
  }
  return Status::Ok();
}

namespace {

double Num(const json& j, const char* key, double fallback) {
  return j.contains(key) ? j[key].get<double>() : fallback;
}

fs::path Resolve(const fs::path& p, const fs::path& source) {
  return p.is_absolute() || source.empty() ? p : source.parent_path() / p;
}

// The one configuration loader (io/config_file.h): YAML -> JSON with positions, validated by
// the schema; a violation is an invalid argument (soilbin-dem exits 2).
Result<json> LoadValidatedYaml(std::string_view yaml, const fs::path& source,
                               const std::string& schema, const char* schema_name) {
  io::ValidateOptions validate;
  validate.schema_name = schema_name;
  validate.code = StatusCode::kInvalidArgument;
  SOILBIN_ASSIGN_OR_RETURN(io::ConfigDocument doc,
                           io::LoadConfig(yaml, source.string(), schema, validate));
  return std::move(doc.root);
}

}  // namespace

Result<BinSettings> ParseBinYaml(std::string_view yaml, const fs::path& source) {
  SOILBIN_ASSIGN_OR_RETURN(const json j, LoadValidatedYaml(yaml, source, BinSchemaText(),
                                                           "data_schema/soil_bin.schema.json"));
  BinSettings s;
  s.name = j.value("name", source.stem().string());
  const fs::path physics = Resolve(j["physics"].get<std::string>(), source);
  auto model = dem::LoadScenarioFile(physics);
  if (!model.ok()) return model.status().WithContext(source.string() + ": physics");
  s.physics = std::move(*model);
  s.soil_material = j.value("soil_material", s.soil_material);
  s.tool_material = j.value("tool_material", s.tool_material);
  const json& b = j["bin"];
  // `auto`: sized by ApplySizing once the rest is read (the schema allows a number or "auto").
  auto number_or_auto = [](const json& v, bool* is_auto) {
    *is_auto = v.is_string();
    return *is_auto ? 1.0 : v.get<double>();  // 1.0: a placeholder until ApplySizing.
  };
  s.length = number_or_auto(b["length"], &s.sizing.auto_length);
  s.width = b["width"].get<double>();
  s.height = b["height"].get<double>();
  s.mirror_plane = b.value("mirror_plane", s.mirror_plane);
  const json& p = j["particles"];
  s.particle_diameter = p["diameter"].get<double>();
  s.diameter_spread = Num(p, "spread", s.diameter_spread);
  s.calibrated_diameter = Num(p, "calibrated_diameter", s.calibrated_diameter);
  const json& bed = j["bed"];
  s.target_bulk_density = Num(bed, "target_bulk_density", s.target_bulk_density);
  s.bed_height = bed["height"].get<double>();
  s.settle_time = Num(bed, "settle_time", s.settle_time);
  s.preparation_friction = Num(bed, "preparation_friction", s.preparation_friction);
  s.compact = bed.value("compact", s.compact);
  s.plate_speed = Num(bed, "plate_speed", s.plate_speed);
  s.hold_time = Num(bed, "hold_time", s.hold_time);
  s.relax_time = Num(bed, "relax_time", s.relax_time);
  s.max_presses = bed.value("max_presses", s.max_presses);
  s.density_tolerance = Num(bed, "density_tolerance", s.density_tolerance);
  if (j.contains("shank")) {
    const json& sh = j["shank"];
    s.shank.rake_angle_deg = Num(sh, "rake_angle_deg", s.shank.rake_angle_deg);
    s.shank.thickness = Num(sh, "thickness", s.shank.thickness);
    s.shank.fore_aft_width = Num(sh, "fore_aft_width", s.shank.fore_aft_width);
    s.shank.length = Num(sh, "length", s.shank.length);
  }
  const json& t = j["tool"];
  s.start_x = number_or_auto(t["start_x"], &s.sizing.auto_start_x);
  s.travel = number_or_auto(t["travel"], &s.sizing.auto_travel);
  s.ramp_time = Num(t, "ramp_time", s.ramp_time);
  if (j.contains("output")) {
    const json& o = j["output"];
    s.force_interval_s = Num(o, "force_interval_s", s.force_interval_s);
    s.energy_interval_s = Num(o, "energy_interval_s", s.energy_interval_s);
    s.figures = o.value("figures", s.figures);
  }
  if (j.contains("rupture")) {
    const json& r = j["rupture"];
    if (r.contains("section_x") && r["section_x"].is_string()) {
      s.sizing.auto_section_x = true;
    } else {
      s.section_x = Num(r, "section_x", s.section_x);
    }
    s.slice_thickness = Num(r, "slice_thickness", s.slice_thickness);
    s.loosened_displacement = Num(r, "loosened_displacement", s.loosened_displacement);
    s.rupture_sections = r.value("sections", s.rupture_sections);
    if (r.contains("section_span") && r["section_span"].is_string()) {
      s.sizing.auto_section_span = true;
    } else {
      s.section_span = Num(r, "section_span", s.section_span);
    }
  }
  if (j.contains("domain_check")) {
    const json& d = j["domain_check"];
    s.wall_margin = Num(d, "wall_margin", s.wall_margin);
    s.wall_force_ratio = Num(d, "wall_force_ratio", s.wall_force_ratio);
  }
  if (j.contains("active_zone")) {
    const json& z = j["active_zone"];
    s.active_zone = z.value("enabled", true);
    s.rest_speed = Num(z, "rest_speed", s.rest_speed);
    s.wake_distance = Num(z, "wake_distance", s.wake_distance);
    s.zone_interval = z.value("interval", s.zone_interval);
  }
  if (j.contains("steady")) {
    const json& st = j["steady"];
    auto& o = s.steady;
    o.rate_hz = Num(st, "rate_hz", o.rate_hz);
    o.tolerance = Num(st, "tolerance", o.tolerance);
    o.running_window_s = Num(st, "running_window_s", o.running_window_s);
    o.min_duration_s = Num(st, "min_duration_s", o.min_duration_s);
    o.engage_fraction = Num(st, "engage_fraction", o.engage_fraction);
    o.spike_threshold = Num(st, "spike_threshold", o.spike_threshold);
    o.spike_window_s = Num(st, "spike_window_s", o.spike_window_s);
  }
  s.num_threads = j.value("threads", s.num_threads);
  if (j.contains("sizing")) {
    const json& z = j["sizing"];
    auto& o = s.sizing;
    o.given = true;
    o.max_speed_mm_s = Num(z, "max_speed_mm_s", o.max_speed_mm_s);
    o.max_depth_mm = Num(z, "max_depth_mm", o.max_depth_mm);
    o.steady_window_s = Num(z, "steady_window_s", o.steady_window_s);
    o.friction_angle_deg = Num(z, "friction_angle_deg", o.friction_angle_deg);
    o.failure_zone_depths = Num(z, "failure_zone_depths", o.failure_zone_depths);
    o.approach_depths = Num(z, "approach_depths", o.approach_depths);
  } else if (s.sizing.AnyAuto()) {
    return InvalidArgumentError(source.string() +
                                ": bin.length, tool.start_x, tool.travel or a rupture section key "
                                "is 'auto' but there is no sizing section (sizing: "
                                "{max_speed_mm_s, max_depth_mm})");
  }
  if (const Status st = ApplySizing(&s); !st.ok()) {
    return InvalidArgumentError(source.string() + ": " + st.message());
  }
  std::string error;
  if (!s.IsValid(&error)) return InvalidArgumentError(source.string() + ": " + error);
  return s;
}

Result<BinSettings> LoadBinFile(const fs::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseBinYaml(text, path);
}

Result<Variant> VariantFromJson(const json& v) {
  Variant out;
  out.name = v["name"].get<std::string>();
  if (v.contains("pairs")) {
    for (const json& p : v["pairs"]) {
      PairOverride po;
      po.a = p["materials"][0].get<std::string>();
      po.b = p["materials"][1].get<std::string>();
      for (const char* k : {"restitution", "friction", "rolling_friction"}) {
        if (p.contains(k)) po.properties.emplace_back(k, p[k].get<double>());
      }
      if (p.contains("effects")) {
        for (const json& e : p["effects"]) {
          dem::EffectSetting es;
          es.name = e["name"].get<std::string>();
          if (e.contains("parameters")) {
            for (auto it = e["parameters"].begin(); it != e["parameters"].end(); ++it) {
              es.given.emplace_back(it.key(), it.value().get<double>());
            }
          }
          po.effects.push_back(es);
        }
      }
      if (p.contains("remove_effects")) {
        for (const json& r : p["remove_effects"]) po.remove_effects.push_back(r.get<std::string>());
      }
      out.pairs.push_back(po);
    }
  }
  return out;
}

Result<SweepFile> ParseSweepYaml(std::string_view yaml, const fs::path& source,
                                 bool require_conditions) {
  SOILBIN_ASSIGN_OR_RETURN(const json j, LoadValidatedYaml(yaml, source, SweepSchemaText(),
                                                           "data_schema/sweep.schema.json"));
  SweepFile f;
  f.source = source;
  f.name = j.value("name", source.stem().string());
  f.bin_file = Resolve(j["bin"].get<std::string>(), source);
  if (j.contains("speeds_mm_s") != j.contains("depths_mm")) {
    return InvalidArgumentError(source.string() + ": speeds_mm_s and depths_mm go together");
  }
  if (j.contains("speeds_mm_s")) {
    for (const json& v : j["speeds_mm_s"]) {
      for (const json& d : j["depths_mm"])
        f.conditions.push_back({v.get<double>(), d.get<double>()});
    }
  }
  if (j.contains("conditions")) {
    for (const json& c : j["conditions"]) {
      f.conditions.push_back({c["speed_mm_s"].get<double>(), c["depth_mm"].get<double>()});
    }
  }
  if (f.conditions.empty() && require_conditions) {
    return InvalidArgumentError(source.string() +
                                ": no conditions (give speeds_mm_s and depths_mm, or conditions)");
  }
  if (j.contains("variants")) {
    for (const json& v : j["variants"]) {
      SOILBIN_ASSIGN_OR_RETURN(Variant var, VariantFromJson(v));
      for (const auto& o : f.variants) {
        if (o.name == var.name) {
          return InvalidArgumentError(source.string() + ": variant '" + var.name + "' twice");
        }
      }
      f.variants.push_back(var);
    }
  }
  if (f.variants.empty()) f.variants.push_back(Variant{});
  f.max_parallel = j.value("max_parallel", 0);
  f.threads_per_run = j.value("threads_per_run", 0);
  return f;
}

Result<SweepFile> LoadSweepFile(const fs::path& path, bool require_conditions) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseSweepYaml(text, path, require_conditions);
}

const char* ToString(ScenarioKind kind) {
  return kind == ScenarioKind::kSweepFile ? "sweep file" : "soil-bin file";
}

Result<ScenarioKind> DetectScenarioKind(const fs::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  SOILBIN_ASSIGN_OR_RETURN(const io::ConfigDocument doc,
                           io::ParseConfigText(text, path.string(), io::ConfigSyntax::kYaml));
  const std::string name = path.string();
  const std::string expected =
      "expected a sweep file (bin: PATH of a soil-bin file, docs/sweep.md) or a soil-bin file "
      "(bin: {length, width, height}, docs/soil-bin.md)";
  if (!doc.root.is_object())
    return DataError(fmt::format("{}:1:1: not a mapping: {}", name, expected));
  if (!doc.root.contains("bin"))
    return DataError(fmt::format("{}:1:1: no key 'bin': {}", name, expected));
  const json& bin = doc.root["bin"];
  if (bin.is_string()) return ScenarioKind::kSweepFile;
  if (bin.is_object()) return ScenarioKind::kBinFile;
  return DataError(
      fmt::format("{}: 'bin' is neither a path nor a mapping: {}", doc.Where("/bin"), expected));
}

Result<SweepFile> LoadSweepScenario(const fs::path& path, bool require_conditions) {
  SOILBIN_ASSIGN_OR_RETURN(const ScenarioKind kind, DetectScenarioKind(path));
  if (kind == ScenarioKind::kSweepFile) return LoadSweepFile(path, require_conditions);
  SOILBIN_ASSIGN_OR_RETURN(const BinSettings s, LoadBinFile(path));
  SweepFile f;
  f.source = path;
  f.kind = ScenarioKind::kBinFile;
  f.name = s.name;
  f.bin_file = path;
  f.variants.push_back(Variant{});
  f.threads_per_run = std::max(0, s.num_threads);
  if (require_conditions) {
    return InvalidArgumentError(path.string() +
                                ": a soil-bin file has no conditions: give --conditions FILE");
  }
  return f;
}

Result<std::vector<Condition>> LoadConditionsCsv(const fs::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const io::CsvTable t, io::ReadCsvFile(path));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t vs, t.ColumnIndex("speed_mm_s"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t ds, t.ColumnIndex("depth_mm"));
  if (t.num_rows() == 0) {
    return DataError(path.string() + ":2: no conditions (expected rows of speed_mm_s, depth_mm)");
  }
  std::vector<Condition> out;
  std::vector<int> lines;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    Condition c;
    for (const auto& [col, value] : {std::pair{vs, &c.speed_mm_s}, std::pair{ds, &c.depth_mm}}) {
      SOILBIN_ASSIGN_OR_RETURN(*value, t.Number(r, col));
      if (!(*value > 0) || !std::isfinite(*value)) {
        return DataError(fmt::format("{}:{}:{} '{}': expected a positive number, found '{}'",
                                     t.source(), t.line_of_row(r), col + 1, t.header()[col],
                                     t.cell(r, col)));
      }
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out[k].speed_mm_s == c.speed_mm_s && out[k].depth_mm == c.depth_mm) {
        return DataError(fmt::format("{}: condition speed_mm_s {:g}, depth_mm {:g} twice (line {})",
                                     t.Where(r), c.speed_mm_s, c.depth_mm, lines[k]));
      }
    }
    out.push_back(c);
    lines.push_back(t.line_of_row(r));
  }
  return out;
}

const std::string& BinSchemaText() {
  static const std::string kText(schemas::kSoilBinSchema);
  return kText;
}

const std::string& SweepSchemaText() {
  static const std::string kText(schemas::kSweepSchema);
  return kText;
}

}  // namespace soilbin::soil_bin
