// A profile from a point cloud: the upper envelope of the points of undisturbed material in a
// slice at the measuring cross-section, for the DEM virtual soil bin (the centres of the
// particles that were not loosened, projected on the x-z plane) or for a laser scan.
//
// For bins [x_min + k b, x_min + (k + 1) b) of width b = bin_mm, the profile point is
//   (bin centre, max z of the points in the bin + z_offset_mm)
// where z_offset_mm is, for particle centres, the particle radius (so the profile is the top of
// the particles). Bins with fewer than min_points_per_bin points are left out (the trapezoidal
// rule then bridges them). The result feeds AnalyzeRupture (rupture.h) unchanged.
#ifndef SOILBIN_PROFILE_ENVELOPE_H_
#define SOILBIN_PROFILE_ENVELOPE_H_

#include <cmath>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/profile/rupture.h"

namespace soilbin::profile {

struct EnvelopeOptions {
  double bin_mm = 3.0;
  double z_offset_mm = 0.0;
  int min_points_per_bin = 1;
  // Range of x covered; NaN: the cloud's own extent.
  double x_min_mm = std::nan("");
  double x_max_mm = std::nan("");

  bool IsValid(std::string* error) const;
};

Result<std::vector<ProfilePoint>> UpperEnvelope(const std::vector<ProfilePoint>& cloud,
                                                const EnvelopeOptions& options = {});

}  // namespace soilbin::profile

#endif  // SOILBIN_PROFILE_ENVELOPE_H_
