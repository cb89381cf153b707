// What a soil-bin run is analysed into, whichever engine ran it (the bundled DEM core in RunBin,
// LIGGGHTS through liggghts_deck.h): one routine each, so both engines' tables mean the same.
//
//  - SummarizeSteadyForces: the tool-force trace (box-filtered samples, N) -> the steady draft.
//    The lab's routine on the draft (signal::FindSteadyState with the bin's steady options, as
//    soilbin-draft runs it on a load cell), then the vertical and lateral forces averaged over the
//    same window (signal::StatsOverWindow). draft = -Fx, vertical = -Fz, lateral = Fy on the tool.
//  - AnalyzeBinRupture: every particle's start and end position -> the rupture profile at the
//    measuring cross-section(s), as the photographs are analysed (docs/soil-bin.md): a particle
//    is "loosened" when it moved more than BinSettings::LoosenedDisplacement(); in each section
//    slice (thickness SliceThickness(), at SectionPositions(), by the particles' end x) the upper
//    envelope of the undisturbed particles' tops (profile::UpperEnvelope, bins of one particle
//    diameter, y about the bin's centre line) is the disturbed surface, and profile::AnalyzeRupture
//    gives the area between it and the undisturbed surface (mm^2), the width and the height. With
//    several sections the area, width and height are the means over the sections with a rupture
//    (and the section-to-section SD); the profile kept is the section nearest SectionX(). The
//    loosened particles' start positions give the domain check (a side wall, the bottom or the end
//    wall within WallMargin(): a warning).
#ifndef SOILBIN_SOIL_BIN_BIN_ANALYSIS_H_
#define SOILBIN_SOIL_BIN_BIN_ANALYSIS_H_

#include <limits>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/profile/envelope.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {

struct SteadyForces {
  bool found = false;
  std::string reason;  // Why no steady window was found.
  double draft_N = 0, draft_sd_N = 0, vertical_N = 0, lateral_N = 0;
  double start_s = 0, end_s = 0;  // The window.
};

// Errors: the trace's columns of unequal length, or too short for the options (signal's message).
Result<SteadyForces> SummarizeSteadyForces(const ForceTrace& trace,
                                           const signal::SteadyStateOptions& options);

// Every particle at the run's start and end (m), index by index. A particle that left the
// engine's domain during the run has NaN end coordinates: it counts as loosened and is in no
// section.
struct ParticleMotion {
  std::vector<double> x0, y0, z0, x, y, z, radius;
  std::size_t size() const { return x0.size(); }
};

struct BinRupture {
  bool found = false;
  std::string reason;                                   // The centre section's, when not found.
  double rupture_mm2 = 0, width_mm = 0, height_mm = 0;  // Means over the sections found.
  int section_particles = 0, loosened_particles = 0;    // Summed over the sections.
  std::vector<double> section_x_m, section_area_mm2;    // Per section (NaN: no rupture).
  int sections_found = 0;
  double section_sd_mm2 = std::numeric_limits<double>::quiet_NaN();  // With >= 2 found.
  std::vector<profile::ProfilePoint> profile;  // The section nearest SectionX() (mm).
  std::vector<std::string> warnings;           // The domain check.
  // The loosened particles' extreme bed positions (m; NaN when none was loosened): the domain
  // check's measures of how close the disturbance came to the end wall, the far side wall and the
  // bottom.
  double loosened_max_x0 = std::numeric_limits<double>::quiet_NaN();
  double loosened_min_y0 = std::numeric_limits<double>::quiet_NaN();
  double loosened_max_y0 = std::numeric_limits<double>::quiet_NaN();
  double loosened_min_z0 = std::numeric_limits<double>::quiet_NaN();
  int through_mirror_plane = 0;  // Particle centres behind the mirror plane at the end.
  std::vector<char> loosened;    // Per particle: moved beyond the threshold.
  int loosened_total = 0;
};

// CHECK: the ParticleMotion's columns have equal lengths.
BinRupture AnalyzeBinRupture(const BinSettings& s, const ParticleMotion& p);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_BIN_ANALYSIS_H_
