// A rigid tool driven vertically into a prepared bed at constant speed, its vertical resistance
// recorded: the common core of the cone penetrometer and the confined compression tests.
#ifndef SOILBIN_CALIBRATION_TESTS_PENETRATION_H_
#define SOILBIN_CALIBRATION_TESTS_PENETRATION_H_

#include <cstdint>
#include <vector>

#include "soilbin/calibration_tests/bed.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::calibration_tests::internal {

struct PenetrationSetup {
  std::vector<dem::Triangle> tool;  // Lowest point at z = 0, axis x = y = 0.
  double tool_radius = 0;           // Footprint radius (for the local surface above the bed).
  double speed = 0;                 // m/s, downward.
  double start_gap = 0;             // Gap between the tool and the highest particle under it (m).
  double travel = 0;                // Final depth of the tool's lowest point below the surface (m).
  double sample_spacing = 1e-4;     // Tool travel per recorded sample (m).
};

struct PenetrationRecord {
  // Per sample: time at the window's end (s), depth of the tool's lowest point below the bed
  // surface at the window's centre (m; negative above it), vertical force of the particles on
  // the tool averaged over the window (N, positive resisting the motion).
  std::vector<double> time, depth, force;
  std::size_t particles = 0;
  std::int64_t steps = 0;
  double time_step = 0, wall_seconds = 0;
  double surface_height = 0;  // Of the bed (m).
};

Result<PenetrationRecord> RunPenetration(const dem::Scenario& soil_model,
                                         const MaterialRoles& roles, const PreparedBed& bed,
                                         const NumericsOptions& numerics,
                                         const PenetrationSetup& setup);

}  // namespace soilbin::calibration_tests::internal

#endif  // SOILBIN_CALIBRATION_TESTS_PENETRATION_H_
