#include "soilbin/calibration_tests/repose.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "outputs.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/progress.h"
#include "soilbin/figure/figure.h"

namespace soilbin::calibration_tests {
namespace {

struct LineFit {
  double intercept = 0, slope = 0, slope_se = 0;
  int n = 0;
};

LineFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = static_cast<int>(x.size());
  if (f.n < 2) return f;
  double mx = 0, my = 0;
  for (int i = 0; i < f.n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= f.n;
  my /= f.n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < f.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx <= 0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (f.n > 2) {
    double ssr = 0;
    for (int i = 0; i < f.n; ++i) {
      const double e = y[i] - f.intercept - f.slope * x[i];
      ssr += e * e;
    }
    f.slope_se = std::sqrt(ssr / (f.n - 2) / sxx);
  }
  return f;
}

}  // namespace

ReposeOptions::ReposeOptions() {
  bed.container_diameter = 0.05;
  bed.bed_height = 0.10;
}

ReposeOptions ReposeOptions::Reduced() {
  ReposeOptions o;
  o.bed.particle_diameter = 0.005;
  o.bed.container_diameter = 0.04;
  o.bed.bed_height = 0.06;
  o.lift_speed = 0.1;
  o.numerics.rayleigh_fraction = 0.3;
  o.numerics.segments = 32;
  return o;
}

std::string ToString(FitWindow w) { return w == FitWindow::kHeight ? "height" : "radius"; }

Result<FitWindow> FitWindowFromString(const std::string& s) {
  if (s == "radius") return FitWindow::kRadius;
  if (s == "height") return FitWindow::kHeight;
  return InvalidArgumentError("fit window '" + s + "': expected radius or height");
}

bool ReposeOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!bed.IsValid(error) || !numerics.IsValid(error)) return false;
  if (!(lift_speed > 0 && lift_speed < 5)) return fail("lift_speed must be in (0, 5) m/s");
  if (retaining_width != 0 && !(retaining_width > 2 * bed.container_diameter))
    return fail("retaining_width must be 0 or more than twice the tube diameter");
  if (!(max_time > 0)) return fail("max_time must be > 0");
  if (sectors < 1 || sectors > 64) return fail("sectors must be in 1..64");
  if (!(toe_height > 0)) return fail("toe_height must be > 0");
  if (!(bin_width >= 0.25 && bin_width <= 4)) return fail("bin_width must be in [0.25, 4] d");
  if (!(fit_from >= 0 && fit_from < fit_to && fit_to <= 1))
    return fail("the fit range must satisfy 0 <= fit_from < fit_to <= 1");
  return true;
}

std::string ReposeSummary::ToString() const {
  return fmt::format(
      "angle of repose: {:.2f} +/- {:.2f} deg (SE over {} sectors, SD {:.2f}; pooled {:.2f} +/- "
      "{:.2f}; {}), pile radius {:.1f} mm, height {:.1f} mm; {} particles; {} + {} steps of {:.3g} "
      "s, {:.1f} s wall{}",
      repose_deg, repose_se_deg, sector_deg.size(), repose_sd_deg, pooled_deg, pooled_se_deg,
      method, pile_radius * 1000, pile_height * 1000, particles, bed_steps, steps, time_step,
      wall_seconds,
      at_rest ? "" : fmt::format(" (NOT at rest: mean speed {:.3g} m/s)", final_mean_speed));
}

ReposeSummary FitPileSurface(const std::vector<dem::ParticleSpec>& particles, double d,
                             const ReposeOptions& o) {
  ReposeSummary s;
  s.particles = particles.size();
  double r_max = 0;
  std::vector<double> radii;
  for (const auto& p : particles) {
    radii.push_back(p.position.head<2>().norm());
    r_max = std::max(r_max, radii.back());
  }
  const double w = o.bin_width * d;
  const int bins = static_cast<int>(std::floor(r_max / w)) + 1;
  s.sector_height.assign(o.sectors, std::vector<double>(bins, 0.0));
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto& p = particles[i];
    const double theta = std::atan2(p.position.y(), p.position.x()) + std::numbers::pi;
    const int k =
        std::min(o.sectors - 1, static_cast<int>(theta / (2 * std::numbers::pi) * o.sectors));
    const int b = std::min(bins - 1, static_cast<int>(radii[i] / w));
    s.sector_height[k][b] = std::max(s.sector_height[k][b], p.position.z() + p.radius);
  }
  for (int b = 0; b < bins; ++b) {
    s.radius.push_back((b + 0.5) * w);
    double h = 0;
    for (int k = 0; k < o.sectors; ++k) {
      h += s.sector_height[k][b];
      s.pile_height = std::max(s.pile_height, s.sector_height[k][b]);
    }
    s.mean_height.push_back(h / o.sectors);
  }
  // The toe: the first bin below toe_height d, outward from the axis (radius window) or from the
  // profile's highest bin (height window: a sparse central bin may dip below the toe height).
  const int peak = static_cast<int>(std::max_element(s.mean_height.begin(), s.mean_height.end()) -
                                    s.mean_height.begin());
  const bool by_height = o.fit_window == FitWindow::kHeight;
  for (int b = by_height ? peak : 0; b < bins; ++b) {
    s.pile_radius = s.radius[b];
    if (s.mean_height[b] < o.toe_height * d) break;
  }
  std::vector<int> fit_bins;
  for (int b = 0; b < bins; ++b) {
    const bool in = by_height ? b > peak && s.mean_height[b] >= o.fit_from * s.mean_height[peak] &&
                                    s.mean_height[b] <= o.fit_to * s.mean_height[peak]
                              : s.radius[b] >= o.fit_from * s.pile_radius &&
                                    s.radius[b] <= o.fit_to * s.pile_radius;
    if (in) fit_bins.push_back(b);
  }
  if (!fit_bins.empty()) {
    s.fit_radius_from = s.radius[fit_bins.front()];
    s.fit_radius_to = s.radius[fit_bins.back()];
  }
  if (fit_bins.size() < 3) {
    s.method = "flat";
    std::vector<double> sorted = radii;
    std::sort(sorted.begin(), sorted.end());
    const double r95 =
        sorted.empty() ? 0 : sorted[static_cast<std::size_t>(0.95 * (sorted.size() - 1))];
    s.repose_deg = r95 > 0 ? std::atan(s.pile_height / r95) * kDegPerRad : 0;
    s.pooled_deg = s.repose_deg;
    return s;
  }
  s.method = "sector_fit";
  std::vector<double> all_x, all_y;
  for (int k = 0; k < o.sectors; ++k) {
    std::vector<double> x, y;
    for (int b : fit_bins) {
      if (s.sector_height[k][b] <= 0) continue;
      x.push_back(s.radius[b]);
      y.push_back(s.sector_height[k][b]);
    }
    all_x.insert(all_x.end(), x.begin(), x.end());
    all_y.insert(all_y.end(), y.begin(), y.end());
    const LineFit f = FitLine(x, y);
    if (f.n >= 3) s.sector_deg.push_back(std::atan(-f.slope) * kDegPerRad);
  }
  double mean = 0;
  for (double a : s.sector_deg) mean += a;
  if (!s.sector_deg.empty()) mean /= static_cast<double>(s.sector_deg.size());
  double var = 0;
  for (double a : s.sector_deg) var += (a - mean) * (a - mean);
  const auto n = static_cast<double>(s.sector_deg.size());
  s.repose_deg = mean;
  s.repose_sd_deg = n > 1 ? std::sqrt(var / (n - 1)) : 0;
  s.repose_se_deg = n > 1 ? s.repose_sd_deg / std::sqrt(n) : 0;
  const LineFit pooled = FitLine(all_x, all_y);
  s.fit_intercept = pooled.intercept;
  s.fit_slope = pooled.slope;
  s.pooled_deg = std::atan(-pooled.slope) * kDegPerRad;
  s.pooled_se_deg = pooled.slope_se / (1 + pooled.slope * pooled.slope) * kDegPerRad;
  return s;
}

Result<ReposeSummary> RunAngleOfRepose(const dem::Scenario& soil_model, const ReposeOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) return InvalidArgumentError("repose options: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  SOILBIN_ASSIGN_OR_RETURN(PreparedBed bed, PrepareBed(soil_model, o.roles, o.bed, o.numerics));
  SOILBIN_ASSIGN_OR_RETURN(dem::MaterialTable table, MaterialsOf(soil_model));
  SOILBIN_ASSIGN_OR_RETURN(const int soil, table.IndexOf(o.roles.soil));
  SOILBIN_ASSIGN_OR_RETURN(const int wall, table.IndexOf(o.roles.ContainerMaterial()));
  SOILBIN_ASSIGN_OR_RETURN(const int tube_material, table.IndexOf(o.roles.tool));
  SOILBIN_ASSIGN_OR_RETURN(
      const int floor_material,
      table.IndexOf(o.floor_material.empty() ? o.roles.soil : o.floor_material));
  const double radius = 0.5 * o.bed.container_diameter;
  const double d = bed.particle_diameter;
  const double half =
      0.5 * (o.retaining_width > 0 ? o.retaining_width : 6 * o.bed.container_diameter);
  const double tube_height = bed.surface_height + 3 * d;
  const double lift = bed.surface_height + 2 * d;
  const double margin = 4 * d;
  auto sim = std::make_unique<dem::Simulation>(
      table, TestSimulationOptions(
                 soil_model, o.numerics, Eigen::Vector3d(-half - margin, -half - margin, -margin),
                 Eigen::Vector3d(half + margin, half + margin, lift + tube_height + margin)));
  dem::Geometry floor;
  floor.name = "floor";
  floor.material = floor_material;
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(floor));
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> walls[] = {{{-half, 0, 0}, {1, 0, 0}},
                                                               {{half, 0, 0}, {-1, 0, 0}},
                                                               {{0, -half, 0}, {0, 1, 0}},
                                                               {{0, half, 0}, {0, -1, 0}}};
  int k = 0;
  for (const auto& [pt, nrm] : walls) {
    dem::Geometry g;
    g.name = fmt::format("retaining.{}", k++);
    g.material = wall;
    g.point = pt;
    g.normal = nrm;
    SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(g));
  }
  SOILBIN_ASSIGN_OR_RETURN(
      dem::TriangleMesh tube_mesh,
      dem::TriangleMesh::FromTriangles(CylinderTube(radius, 0, tube_height, o.numerics.segments)));
  dem::Geometry tube;
  tube.name = "tube";
  tube.kind = dem::Geometry::Kind::kMesh;
  tube.material = tube_material;
  tube.mesh = std::make_shared<const dem::TriangleMesh>(std::move(tube_mesh));
  const double t_lift = lift / o.lift_speed;
  SOILBIN_ASSIGN_OR_RETURN(
      tube.motion, dem::MotionProfile::FromKnots(
                       {0.0, t_lift, t_lift + 1e-4},
                       {Eigen::Vector3d(0, 0, o.lift_speed), Eigen::Vector3d(0, 0, o.lift_speed),
                        Eigen::Vector3d::Zero()}));
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(tube));
  for (dem::ParticleSpec p : bed.particles) {
    p.material = soil;
    SOILBIN_RETURN_IF_ERROR(sim->AddParticle(p));
  }
  SOILBIN_RETURN_IF_ERROR(sim->Initialize());
  const double t_end = t_lift + o.max_time;
  std::optional<ProgressBar> bar;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(t_end / sim->time_step()));
  if (o.numerics.progress) bar.emplace(max_steps, "steps");
  bool rest = false;
  while (sim->time() < t_end) {
    Status st = sim->Step(200);
    if (!st.ok()) return st.WithContext("repose");
    if (bar) bar->Advance(200);
    if (sim->time() > t_lift + 0.05 && MeanSpeed(*sim) < o.bed.settle_speed) {
      rest = true;
      break;
    }
  }
  const dem::ParticleArrays& pa = sim->particles();
  std::vector<dem::ParticleSpec> rest_particles(pa.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    rest_particles[i].position = {pa.x[i], pa.y[i], pa.z[i]};
    rest_particles[i].radius = pa.radius[i];
  }
  // A fixed order for the fit's sums: by id.
  std::vector<std::size_t> order(pa.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pa.id[a] < pa.id[b]; });
  std::vector<dem::ParticleSpec> sorted;
  for (std::size_t i : order) sorted.push_back(rest_particles[i]);
  ReposeSummary s = FitPileSurface(sorted, d, o);
  s.time_step = sim->time_step();
  s.steps = sim->step_count();
  s.bed_steps = bed.steps;
  s.simulated_time = sim->time();
  s.at_rest = rest;
  s.final_mean_speed = MeanSpeed(*sim);
  s.bed_from_cache = bed.from_cache;
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.output_directory.empty())
    SOILBIN_RETURN_IF_ERROR(WriteReposeOutputs(s, o, o.output_directory, &s.outputs));
  return s;
}

Status WriteReposeOutputs(const ReposeSummary& s, const ReposeOptions& o,
                          const std::filesystem::path& dir,
                          std::vector<std::filesystem::path>* written) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::vector<std::vector<double>> mm;
  std::vector<double> r_mm, h_mm;
  for (double r : s.radius) r_mm.push_back(r * 1000);
  for (double h : s.mean_height) h_mm.push_back(h * 1000);
  std::vector<internal::Column> cols = {{"radius_mm", &r_mm}, {"mean_height_mm", &h_mm}};
  mm.reserve(s.sector_height.size());
  for (const auto& sec : s.sector_height) {
    std::vector<double> v;
    for (double h : sec) v.push_back(h * 1000);
    mm.push_back(v);
  }
  for (std::size_t k = 0; k < mm.size(); ++k)
    cols.push_back({fmt::format("sector_{}_height_mm", k), &mm[k]});
  const auto curve = dir / "repose_profile.csv";
  SOILBIN_RETURN_IF_ERROR(internal::WriteCurveCsv(curve, cols));
  if (written) written->push_back(curve);
  SOILBIN_RETURN_IF_ERROR(internal::WriteResultRow(
      dir / "repose_result",
      {internal::Text("test", "angle_of_repose"), internal::Num("repose_deg", s.repose_deg),
       internal::Num("repose_se_deg", s.repose_se_deg),
       internal::Num("repose_sd_deg", s.repose_sd_deg), internal::Num("pooled_deg", s.pooled_deg),
       internal::Num("pooled_se_deg", s.pooled_se_deg), internal::Text("method", s.method),
       internal::Num("sectors", static_cast<double>(s.sector_deg.size())),
       internal::Num("pile_radius_mm", s.pile_radius * 1000),
       internal::Num("pile_height_mm", s.pile_height * 1000),
       internal::Num("tube_diameter_mm", o.bed.container_diameter * 1000),
       internal::Num("lift_speed_mm_s", o.lift_speed * 1000),
       internal::Num("particles", static_cast<double>(s.particles)),
       internal::Num("particle_diameter_mm", o.bed.particle_diameter * 1000),
       internal::Text("at_rest", s.at_rest ? "true" : "false"),
       internal::Num("final_mean_speed_m_s", s.final_mean_speed),
       internal::Num("steps", static_cast<double>(s.steps + s.bed_steps)),
       internal::Num("wall_s", s.wall_seconds)},
      written));
  if (!o.write_figure) return Status::Ok();
  figure::Figure fig;
  fig.title = fmt::format("Angle of repose (lifted cylinder): {:.1f} +/- {:.1f} deg ({})",
                          s.repose_deg, s.repose_se_deg, s.method);
  figure::Panel panel;
  panel.x_label = "radius from the tube axis (mm)";
  panel.y_label = "surface height (mm)";
  for (std::size_t k = 0; k < mm.size(); ++k) {
    figure::Series sec;
    sec.label = k == 0 ? "sectors" : "";
    sec.x = r_mm;
    sec.y = mm[k];
    sec.style = figure::SeriesStyle::kPoints;
    sec.color = "#9aa7b8";
    panel.series.push_back(sec);
  }
  figure::Series mean;
  mean.label = "sector mean";
  mean.x = r_mm;
  mean.y = h_mm;
  mean.color = "#1f4e9a";
  panel.series.push_back(mean);
  if (s.method == "sector_fit") {
    figure::Series fit;
    fit.label = fmt::format("pooled fit ({:.0f}-{:.0f} % of {})", 100 * o.fit_from, 100 * o.fit_to,
                            o.fit_window == FitWindow::kHeight ? "H_p" : "R_p");
    const double r0 = s.fit_radius_from, r1 = s.fit_radius_to;
    fit.x = {r0 * 1000, r1 * 1000};
    fit.y = {(s.fit_intercept + s.fit_slope * r0) * 1000,
             (s.fit_intercept + s.fit_slope * r1) * 1000};
    fit.color = "#c0392b";
    fit.line_width = 2.5;
    panel.series.push_back(fit);
    panel.x_intervals.push_back({r0 * 1000, r1 * 1000, "fit range", "#c0392b", 0.08});
  }
  fig.panels.push_back(panel);
  auto r = figure::Render(fig, dir / "repose");
  if (!r.ok()) return r.status();
  if (written) written->insert(written->end(), r->files.begin(), r->files.end());
  return Status::Ok();
}

}  // namespace soilbin::calibration_tests
