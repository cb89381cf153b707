#include "soilbin/calibration_tests/cone.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "outputs.h"
#include "penetration.h"
#include "soilbin/figure/figure.h"

namespace soilbin::calibration_tests {
namespace {

double ConeHeight(const ConeOptions& o) {
  return 0.5 * o.BaseDiameter() / std::tan(0.5 * o.apex_angle_deg * std::numbers::pi / 180.0);
}

// Linear interpolation of y at x (x increasing); NaN outside.
double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i - 1] <= at && at <= x[i]) {
      const double w = x[i] > x[i - 1] ? (at - x[i - 1]) / (x[i] - x[i - 1]) : 0;
      return y[i - 1] + w * (y[i] - y[i - 1]);
    }
  }
  return NAN;
}

}  // namespace

double ConeOptions::BaseDiameter() const { return std::sqrt(4 * base_area / std::numbers::pi); }

ConeOptions ConeOptions::Reduced() {
  ConeOptions o;
  o.bed.particle_diameter = 0.005;
  o.bed.container_diameter = 0.05;
  o.bed.bed_height = 0.07;
  o.max_depth = 0.015;
  o.shaft_length = 0.04;
  o.speed_up = 25;
  o.sample_spacing = 5e-4;
  o.numerics.rayleigh_fraction = 0.3;
  o.numerics.segments = 32;
  return o;
}

bool ConeOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!bed.IsValid(error) || !numerics.IsValid(error)) return false;
  if (!(base_area > 0 && BaseDiameter() < bed.container_diameter))
    return fail(
        fmt::format("cone base_area {} m2 must be > 0 and its diameter below the "
                    "container_diameter {} m",
                    base_area, bed.container_diameter));
  if (!(apex_angle_deg > 5 && apex_angle_deg < 170))
    return fail(fmt::format("apex_angle_deg {} is outside (5, 170)", apex_angle_deg));
  if (!(shaft_diameter > 0 && shaft_diameter <= BaseDiameter()))
    return fail("shaft_diameter must be in (0, base diameter]");
  if (!(shaft_length > 0)) return fail("shaft_length must be > 0");
  if (!(speed > 0) || !(speed_up >= 1)) return fail("speed must be > 0 and speed_up >= 1");
  if (!(max_depth > 0)) return fail("max_depth must be > 0");
  // The tip stays two particle diameters above the floor (closer, the floor stiffens the
  // response: a steep rise of CI over the last 2 d).
  if (max_depth + ConeHeight(*this) > bed.bed_height - 2 * bed.particle_diameter)
    return fail(
        fmt::format("the cone tip would reach {:.4g} m below the surface, closer than 2 "
                    "particle diameters to the floor of a bed_height {} m bed: lower "
                    "max_depth or raise bed_height",
                    max_depth + ConeHeight(*this), bed.bed_height));
  if (!(start_gap >= 0)) return fail("start_gap must be >= 0");
  if (!(sample_spacing > 0 && sample_spacing <= max_depth / 5))
    return fail("sample_spacing must be in (0, max_depth / 5]");
  for (double z : report_depths) {
    if (!(z >= 0 && z <= max_depth))
      return fail(fmt::format("report depth {} m is outside [0, max_depth {}]", z, max_depth));
  }
  return true;
}

std::string ConeSummary::ToString() const {
  return fmt::format(
      "cone penetrometer: max cone index {:.4g} kPa at {:.1f} mm; cone {:.3g} m/s (inertial "
      "number {:.2g}); {} particles, bulk density {:.0f} kg/m3 (solid fraction {:.3f}){}; {} + {} "
      "steps of {:.3g} s, {:.1f} s wall",
      max_cone_index_kpa, depth_at_max * 1000, cone_speed, inertial_number, particles, bulk_density,
      solid_fraction, bed_from_cache ? ", bed from cache" : "", bed_steps, steps, time_step,
      wall_seconds);
}

Result<ConeSummary> RunConePenetrometer(const dem::Scenario& soil_model,
                                        const ConeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgumentError("cone options: " + why);
  SOILBIN_ASSIGN_OR_RETURN(PreparedBed bed,
                           PrepareBed(soil_model, options.roles, options.bed, options.numerics));
  return RunConePenetrometer(soil_model, options, bed);
}

Result<ConeSummary> RunConePenetrometer(const dem::Scenario& soil_model, const ConeOptions& options,
                                        const PreparedBed& bed) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgumentError("cone options: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  const double h = ConeHeight(options);
  internal::PenetrationSetup setup;
  setup.tool =
      ConeOnShaft(0.5 * options.BaseDiameter(), options.apex_angle_deg,
                  0.5 * options.shaft_diameter, options.shaft_length, options.numerics.segments);
  setup.tool_radius = 0.5 * options.BaseDiameter();
  setup.speed = options.speed * options.speed_up;
  setup.start_gap = options.start_gap;
  setup.travel = options.max_depth + h;  // The tip's final depth.
  setup.sample_spacing = options.sample_spacing;
  SOILBIN_ASSIGN_OR_RETURN(
      internal::PenetrationRecord rec,
      internal::RunPenetration(soil_model, options.roles, bed, options.numerics, setup));
  ConeSummary s;
  s.time = rec.time;
  s.tip_depth = rec.depth;
  s.force = rec.force;
  for (double z : rec.depth) s.depth.push_back(z - h);
  for (double f : s.force) s.cone_index_kpa.push_back(f / options.base_area / 1000.0);
  double mean_stress = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.depth.size(); ++i) {
    if (s.depth[i] < 0 || s.depth[i] > options.max_depth + 1e-12) continue;
    mean_stress += s.force[i] / options.base_area;
    ++n;
    if (s.cone_index_kpa[i] > s.max_cone_index_kpa) {
      s.max_cone_index_kpa = s.cone_index_kpa[i];
      s.depth_at_max = s.depth[i];
    }
  }
  if (n) mean_stress /= n;
  for (double z : options.report_depths)
    s.cone_index_at_kpa.push_back(Interpolate(s.depth, s.cone_index_kpa, z));
  s.cone_speed = setup.speed;
  s.inertial_number = InertialNumber(setup.speed, options.BaseDiameter(), bed.particle_diameter,
                                     bed.solid_density, mean_stress);
  s.particles = rec.particles;
  s.bulk_density = bed.bulk_density;
  s.solid_fraction = bed.solid_fraction;
  s.bed_surface_height = bed.surface_height;
  s.bed_from_cache = bed.from_cache;
  s.time_step = rec.time_step;
  s.steps = rec.steps;
  s.bed_steps = bed.steps;
  s.wall_seconds = (bed.from_cache ? 0.0 : bed.wall_seconds) +
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.output_directory.empty()) {
    SOILBIN_RETURN_IF_ERROR(WriteConeOutputs(s, options, options.output_directory, &s.outputs));
  }
  return s;
}

Status WriteConeOutputs(const ConeSummary& s, const ConeOptions& options,
                        const std::filesystem::path& dir,
                        std::vector<std::filesystem::path>* written) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::vector<double> z_mm, tip_mm, t = s.time;
  for (double z : s.depth) z_mm.push_back(z * 1000.0);
  for (double z : s.tip_depth) tip_mm.push_back(z * 1000.0);
  const auto curve = dir / "cone_curve.csv";
  SOILBIN_RETURN_IF_ERROR(internal::WriteCurveCsv(curve, {{"time_s", &t},
                                                          {"depth_mm", &z_mm},
                                                          {"tip_depth_mm", &tip_mm},
                                                          {"force_N", &s.force},
                                                          {"cone_index_kPa", &s.cone_index_kpa}}));
  if (written) written->push_back(curve);
  std::vector<internal::Field> fields = {internal::Text("test", "cone_penetrometer"),
                                         internal::Num("max_cone_index_kPa", s.max_cone_index_kpa),
                                         internal::Num("depth_at_max_mm", s.depth_at_max * 1000.0)};
  for (std::size_t i = 0; i < options.report_depths.size(); ++i) {
    fields.push_back(
        internal::Num(fmt::format("cone_index_at_{:g}mm_kPa", options.report_depths[i] * 1000.0),
                      s.cone_index_at_kpa[i]));
  }
  for (auto f : {internal::Num("max_depth_mm", options.max_depth * 1000.0),
                 internal::Num("base_diameter_mm", options.BaseDiameter() * 1000.0),
                 internal::Num("cone_speed_mm_s", s.cone_speed * 1000.0),
                 internal::Num("inertial_number", s.inertial_number),
                 internal::Num("particles", static_cast<double>(s.particles)),
                 internal::Num("particle_diameter_mm", options.bed.particle_diameter * 1000.0),
                 internal::Num("bulk_density_kg_m3", s.bulk_density),
                 internal::Num("steps", static_cast<double>(s.steps + s.bed_steps)),
                 internal::Num("wall_s", s.wall_seconds)})
    fields.push_back(f);
  SOILBIN_RETURN_IF_ERROR(internal::WriteResultRow(dir / "cone_result", fields, written));
  if (!options.write_figure) return Status::Ok();
  figure::Figure fig;
  fig.title = fmt::format("Cone penetrometer (ASABE, 30 deg, {:.0f} mm2): max CI = {:.4g} kPa",
                          options.base_area * 1e6, s.max_cone_index_kpa);
  figure::Panel panel;
  panel.x_label = "depth of the cone base below the bed surface (mm)";
  panel.y_label = "cone index (kPa)";
  figure::Series line;
  line.label = "DEM cone index";
  line.x = z_mm;
  line.y = s.cone_index_kpa;
  panel.series.push_back(line);
  panel.y_lines.push_back({s.max_cone_index_kpa, "maximum", "#aa3333", true});
  panel.legend_position = "top left";
  fig.panels.push_back(panel);
  auto r = figure::Render(fig, dir / "cone");
  if (!r.ok()) return r.status();
  if (written) written->insert(written->end(), r->files.begin(), r->files.end());
  return Status::Ok();
}

}  // namespace soilbin::calibration_tests
