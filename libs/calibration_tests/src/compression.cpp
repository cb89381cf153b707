#include "soilbin/calibration_tests/compression.h"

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

// Integral of F dx from x = 0 to x = travel over the samples (F interpolated at both ends).
double EnergyOver(const std::vector<double>& x, const std::vector<double>& f, double x0,
                  double x1) {
  std::vector<double> xs, fs;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0 && x[i - 1] < x0 && x[i] > x0) {
      const double w = (x0 - x[i - 1]) / (x[i] - x[i - 1]);
      xs.push_back(x0);
      fs.push_back(f[i - 1] + w * (f[i] - f[i - 1]));
    }
    if (x[i] >= x0 && x[i] <= x1) {
      xs.push_back(x[i]);
      fs.push_back(f[i]);
    }
    if (i > 0 && x[i - 1] < x1 && x[i] > x1) {
      const double w = (x1 - x[i - 1]) / (x[i] - x[i - 1]);
      xs.push_back(x1);
      fs.push_back(f[i - 1] + w * (f[i] - f[i - 1]));
    }
  }
  return Trapezoid(xs, fs);
}

}  // namespace

CompressionOptions CompressionOptions::Reduced() {
  CompressionOptions o;
  o.bed.particle_diameter = 0.005;
  o.bed.container_diameter = 0.05;
  o.bed.bed_height = 0.04;
  o.speed_up = 20;
  o.sample_spacing = 2e-4;
  o.numerics.rayleigh_fraction = 0.3;
  o.numerics.segments = 32;
  return o;
}

bool CompressionOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!bed.IsValid(error) || !numerics.IsValid(error)) return false;
  if (!(plunger_diameter > 0 && plunger_diameter < bed.container_diameter))
    return fail(fmt::format("plunger_diameter {} m must be in (0, container_diameter {})",
                            plunger_diameter, bed.container_diameter));
  if (!(plunger_thickness > 0)) return fail("plunger_thickness must be > 0");
  if (!(speed > 0) || !(speed_up >= 1)) return fail("speed must be > 0 and speed_up >= 1");
  if (!(travel > 0 && travel < bed.bed_height))
    return fail(fmt::format("travel {} m must be in (0, bed_height {})", travel, bed.bed_height));
  if (!(start_gap >= 0)) return fail("start_gap must be >= 0");
  if (!(sample_spacing > 0 && sample_spacing <= travel / 5))
    return fail("sample_spacing must be in (0, travel / 5]");
  return true;
}

std::string CompressionSummary::ToString() const {
  return fmt::format(
      "confined compression: compaction energy {:.4g} J, max force {:.4g} N, max stress {:.4g} "
      "kPa; plunger {:.3g} m/s (inertial number {:.2g}); {} particles, bulk density {:.0f} kg/m3 "
      "(solid fraction {:.3f}){}; {} + {} steps of {:.3g} s, {:.1f} s wall",
      compaction_energy_j, max_force_n, max_stress_kpa, plunger_speed, inertial_number, particles,
      bulk_density, solid_fraction, bed_from_cache ? ", bed from cache" : "", bed_steps, steps,
      time_step, wall_seconds);
}

Result<CompressionSummary> RunConfinedCompression(const dem::Scenario& soil_model,
                                                  const CompressionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgumentError("compression options: " + why);
  SOILBIN_ASSIGN_OR_RETURN(PreparedBed bed,
                           PrepareBed(soil_model, options.roles, options.bed, options.numerics));
  return RunConfinedCompression(soil_model, options, bed);
}

Result<CompressionSummary> RunConfinedCompression(const dem::Scenario& soil_model,
                                                  const CompressionOptions& options,
                                                  const PreparedBed& bed) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgumentError("compression options: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  internal::PenetrationSetup setup;
  const double radius = 0.5 * options.plunger_diameter;
  setup.tool = ClosedCylinder(radius, options.plunger_thickness, options.numerics.segments);
  setup.tool_radius = radius;
  setup.speed = options.speed * options.speed_up;
  setup.start_gap = options.start_gap;
  setup.travel = options.travel;
  setup.sample_spacing = options.sample_spacing;
  SOILBIN_ASSIGN_OR_RETURN(
      internal::PenetrationRecord rec,
      internal::RunPenetration(soil_model, options.roles, bed, options.numerics, setup));
  CompressionSummary s;
  const double area = std::numbers::pi * radius * radius;
  s.time = rec.time;
  s.displacement = rec.depth;
  s.force = rec.force;
  for (double f : s.force) s.stress_kpa.push_back(f / area / 1000.0);
  s.compaction_energy_j = EnergyOver(s.displacement, s.force, 0.0, options.travel);
  for (std::size_t i = 0; i < s.force.size(); ++i) {
    if (s.displacement[i] >= 0 && s.displacement[i] <= options.travel + 1e-12)
      s.max_force_n = std::max(s.max_force_n, s.force[i]);
  }
  s.max_stress_kpa = s.max_force_n / area / 1000.0;
  const double mean_stress = s.compaction_energy_j / options.travel / area;
  s.plunger_speed = setup.speed;
  s.inertial_number = InertialNumber(setup.speed, options.plunger_diameter, bed.particle_diameter,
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
    SOILBIN_RETURN_IF_ERROR(
        WriteCompressionOutputs(s, options, options.output_directory, &s.outputs));
  }
  return s;
}

Status WriteCompressionOutputs(const CompressionSummary& s, const CompressionOptions& options,
                               const std::filesystem::path& dir,
                               std::vector<std::filesystem::path>* written) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::vector<double> x_mm, t = s.time;
  for (double x : s.displacement) x_mm.push_back(x * 1000.0);
  const auto curve = dir / "compression_curve.csv";
  SOILBIN_RETURN_IF_ERROR(internal::WriteCurveCsv(curve, {{"time_s", &t},
                                                          {"displacement_mm", &x_mm},
                                                          {"force_N", &s.force},
                                                          {"stress_kPa", &s.stress_kpa}}));
  if (written) written->push_back(curve);
  SOILBIN_RETURN_IF_ERROR(internal::WriteResultRow(
      dir / "compression_result",
      {internal::Text("test", "confined_compression"),
       internal::Num("compaction_energy_J", s.compaction_energy_j),
       internal::Num("max_stress_kPa", s.max_stress_kpa),
       internal::Num("max_force_N", s.max_force_n),
       internal::Num("travel_mm", options.travel * 1000.0),
       internal::Num("plunger_diameter_mm", options.plunger_diameter * 1000.0),
       internal::Num("plunger_speed_mm_s", s.plunger_speed * 1000.0),
       internal::Num("inertial_number", s.inertial_number),
       internal::Num("particles", static_cast<double>(s.particles)),
       internal::Num("particle_diameter_mm", options.bed.particle_diameter * 1000.0),
       internal::Num("bulk_density_kg_m3", s.bulk_density),
       internal::Num("steps", static_cast<double>(s.steps + s.bed_steps)),
       internal::Num("wall_s", s.wall_seconds)},
      written));
  if (!options.write_figure) return Status::Ok();
  figure::Figure fig;
  fig.title = fmt::format("Confined compression: W = {:.3g} J, sigma_max = {:.3g} kPa",
                          s.compaction_energy_j, s.max_stress_kpa);
  figure::Panel panel;
  panel.x_label = "plunger displacement below the bed surface (mm)";
  panel.y_label = "force (N)";
  figure::Series line;
  line.label = "DEM force";
  line.x = x_mm;
  line.y = s.force;
  panel.series.push_back(line);
  panel.x_intervals.push_back({0.0, options.travel * 1000.0, "energy integral", "#3b7dd8", 0.12});
  panel.legend_position = "top left";
  fig.panels.push_back(panel);
  auto r = figure::Render(fig, dir / "compression");
  if (!r.ok()) return r.status();
  if (written) written->insert(written->end(), r->files.begin(), r->files.end());
  return Status::Ok();
}

}  // namespace soilbin::calibration_tests
