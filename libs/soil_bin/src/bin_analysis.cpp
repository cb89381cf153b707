#include "soilbin/soil_bin/bin_analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "soilbin/core/check.h"
#include "soilbin/core/numbers.h"
#include "soilbin/profile/rupture.h"

namespace soilbin::soil_bin {

namespace {}  // namespace

Result<SteadyForces> SummarizeSteadyForces(const ForceTrace& trace,
                                           const signal::SteadyStateOptions& options) {
  const std::size_t n = trace.time_s.size();
  if (trace.draft_N.size() != n || trace.vertical_N.size() != n || trace.lateral_N.size() != n) {
    return InvalidArgumentError(
        fmt::format("force trace: {} times but {} draft, {} vertical, {} lateral samples", n,
                    trace.draft_N.size(), trace.vertical_N.size(), trace.lateral_N.size()));
  }
  SOILBIN_ASSIGN_OR_RETURN(const auto st,
                           signal::FindSteadyState(trace.time_s, trace.draft_N, options));
  SteadyForces f;
  f.found = st.found;
  f.reason = st.reason;
  if (!st.found) return f;
  f.draft_N = st.mean;
  f.draft_sd_N = st.sd;
  f.start_s = st.start_s;
  f.end_s = st.end_s;
  SOILBIN_ASSIGN_OR_RETURN(const auto vz,
                           signal::StatsOverWindow(trace.time_s, trace.vertical_N, st, options));
  SOILBIN_ASSIGN_OR_RETURN(const auto vy,
                           signal::StatsOverWindow(trace.time_s, trace.lateral_N, st, options));
  f.vertical_N = vz.mean;
  f.lateral_N = vy.mean;
  return f;
}

BinRupture AnalyzeBinRupture(const BinSettings& s, const ParticleMotion& p) {
  const std::size_t n = p.size();
  SOILBIN_CHECK(p.y0.size() == n && p.z0.size() == n && p.x.size() == n && p.y.size() == n &&
                p.z.size() == n && p.radius.size() == n);
  BinRupture out;
  const double half = 0.5 * s.SliceThickness(), thr = s.LoosenedDisplacement();
  const double margin = s.WallMargin();
  std::vector<char> loosened(n, 0);
  double min_y = s.width, max_y = 0, min_z = s.height, max_x = 0;
  int loosened_total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - p.x0[i], dy = p.y[i] - p.y0[i], dz = p.z[i] - p.z0[i];
    const double moved = std::sqrt(dx * dx + dy * dy + dz * dz);
    // NaN: the particle left the domain.
    const bool loose = !std::isfinite(moved) || moved > thr;
    if (loose) {
      loosened[i] = 1;
      ++loosened_total;
      min_y = std::min(min_y, p.y0[i]);
      max_y = std::max(max_y, p.y0[i]);
      min_z = std::min(min_z, p.z0[i]);
      max_x = std::max(max_x, p.x0[i]);
    }
  }
  // Domain check on where the loosened particles came from.
  bool reaches_side = false;
  if (loosened_total > 0) {
    out.loosened_max_x0 = max_x;
    out.loosened_min_y0 = min_y;
    out.loosened_max_y0 = max_y;
    out.loosened_min_z0 = min_z;
    // With the mirror plane the centreline is no wall: only the far side is checked.
    reaches_side = (!s.mirror_plane && min_y < margin) || max_y > s.width - margin;
    if (reaches_side) {
      out.warnings.push_back(fmt::format(
          "loosened particles reach a side wall (y from {:.1f} to {:.1f} mm, bin {:.0f} mm wide): "
          "widen the bin",
          1e3 * min_y, 1e3 * max_y, 1e3 * s.width));
    }
    if (min_z < margin) {
      out.warnings.push_back(fmt::format(
          "loosened particles reach the bottom (from z = {:.1f} mm): deepen the bed", 1e3 * min_z));
    }
    if (max_x > s.length - margin) {
      out.warnings.push_back(fmt::format(
          "loosened particles reach the end wall (x up to {:.1f} mm of {:.0f} mm): lengthen the "
          "bin or shorten the travel",
          1e3 * max_x, 1e3 * s.length));
    }
  }
  // The mirror plane holds when no particle has been pushed through it (a centre behind the plane
  // means an overlap above a radius: a time step or a load the rigid plane cannot carry).
  if (s.mirror_plane) {
    int through = 0;
    for (std::size_t i = 0; i < n; ++i) through += p.y[i] < s.YMin() ? 1 : 0;
    out.through_mirror_plane = through;
    if (through > 0) {
      out.warnings.push_back(fmt::format(
          "{} particle(s) pushed through the mirror plane (centre at y < {:.1f} mm): the half bin "
          "is not symmetric; shorten the time step",
          through, 1e3 * s.YMin()));
    }
  }
  // One section: the undisturbed particles' upper envelope and the photographs' routine.
  struct Section {
    double x = 0;
    int particles = 0, loosened = 0;
    bool found = false;
    std::string reason;
    double area = 0, width = 0, height = 0;
    std::vector<profile::ProfilePoint> profile;
  };
  auto analyze = [&](double xs) {
    Section sec;
    sec.x = xs;
    std::vector<profile::ProfilePoint> undisturbed;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::abs(p.x[i] - xs) <= half)) continue;  // Also a particle that left (NaN).
      ++sec.particles;
      if (loosened[i]) {
        ++sec.loosened;
        continue;
      }
      const double yc = 1e3 * (p.y[i] - 0.5 * s.width), top = 1e3 * (p.z[i] + p.radius[i]);
      undisturbed.push_back({yc, top});
      // The mirror half: the profile of the full tool is the simulated half and its image.
      if (s.mirror_plane && yc > 0) undisturbed.push_back({-yc, top});
    }
    profile::EnvelopeOptions eo;
    eo.bin_mm = 1e3 * s.particle_diameter;
    eo.x_min_mm = -500 * s.width;
    eo.x_max_mm = 500 * s.width;
    auto env = profile::UpperEnvelope(undisturbed, eo);
    if (!env.ok()) {
      sec.reason = env.status().message();
      return sec;
    }
    sec.profile = *env;
    profile::RuptureOptions ro;
    ro.boundary_resolution_mm = 1e3 * s.particle_diameter;
    auto rup = profile::AnalyzeRupture(sec.profile, ro);
    if (rup.ok()) {
      sec.found = true;
      sec.area = rup->area_mm2;
      sec.width = rup->width_mm;
      sec.height = rup->depth_mm;
    } else {
      sec.reason = rup.status().message();
    }
    return sec;
  };
  std::vector<Section> sections;
  for (double x : s.SectionPositions()) sections.push_back(analyze(x));
  std::size_t centre = 0;
  for (std::size_t k = 1; k < sections.size(); ++k) {
    if (std::abs(sections[k].x - s.SectionX()) < std::abs(sections[centre].x - s.SectionX()))
      centre = k;
  }
  std::vector<double> areas;
  for (const auto& sec : sections) {
    out.section_particles += sec.particles;
    out.loosened_particles += sec.loosened;
    out.section_x_m.push_back(sec.x);
    out.section_area_mm2.push_back(sec.found ? sec.area : kNaN);
    if (!sec.found) continue;
    areas.push_back(sec.area);
    out.width_mm += sec.width;
    out.height_mm += sec.height;
  }
  out.sections_found = static_cast<int>(areas.size());
  if (!areas.empty()) {
    out.found = true;
    for (double a : areas) out.rupture_mm2 += a;
    out.rupture_mm2 /= static_cast<double>(areas.size());
    out.width_mm /= static_cast<double>(areas.size());
    out.height_mm /= static_cast<double>(areas.size());
    if (sections.size() == 1) {  // Exactly the single section's numbers.
      out.rupture_mm2 = sections[0].area;
      out.width_mm = sections[0].width;
      out.height_mm = sections[0].height;
    }
    if (areas.size() > 1) {
      double ss = 0;
      for (double a : areas) ss += (a - out.rupture_mm2) * (a - out.rupture_mm2);
      out.section_sd_mm2 = std::sqrt(ss / static_cast<double>(areas.size() - 1));
    }
  } else {
    out.reason = sections[centre].reason;
    // The surface is fitted to the outer parts of the section: when the disturbed soil spans
    // the bin, those parts are heaved soil, the fit's scatter is large and even a deep cavity
    // is "no rupture". Say why, so the user widens the bin instead of doubting the physics.
    if (reaches_side) {
      out.reason +=
          "; the loosened soil reaches the side walls, so the section has no undisturbed surface "
          "on its sides to measure the rupture from: widen the bin";
    }
  }
  out.profile = std::move(sections[centre].profile);
  out.loosened = std::move(loosened);
  out.loosened_total = loosened_total;
  return out;
}

}  // namespace soilbin::soil_bin
