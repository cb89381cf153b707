// soilbin-dem's commands on a DEM scenario file and on the core's catalogues
// (docs/soilbin-dem.md; the scenario format in docs/dem-scenario.md):
//   run SCENARIO       the scenario to its end (energy.csv, geometry_forces.csv, VTK, checkpoint)
//   validate SCENARIO  schema check and build; one line on stderr (particles, geometries, dt)
//   hash SCENARIO      the scenario hash checkpoints carry, on stdout
//   effects            the contact-effect catalogue on stdout (and as JSON with a file)
//   shank              the article's injector shank as an ASCII STL
// Each takes its typed flags; a missing required one is InvalidArgument (a usage error).
#ifndef SOILBIN_DEM_SCENARIO_COMMANDS_H_
#define SOILBIN_DEM_SCENARIO_COMMANDS_H_

#include <optional>
#include <string>

#include "soilbin/core/status.h"

namespace soilbin::dem {

struct RunFlags {
  std::string scenario;
  std::optional<std::string> output_dir;    // Default: the scenario's.
  std::optional<int> threads;               // OpenMP threads; 0: all cores.
  std::optional<std::string> restart;       // A checkpoint of this scenario to continue from.
  std::optional<long long> steps;           // Total steps (overrides the duration).
  std::optional<std::string> summary_json;  // The run summary as JSON.
};
Status RunScenarioCommand(const RunFlags& flags);

// validate, hash: the scenario file only.
Status ValidateScenarioCommand(const std::string& scenario);
Status HashScenarioCommand(const std::string& scenario);

struct EffectsFlags {
  std::optional<std::string> json;  // Also the catalogue as JSON here.
};
Status ListEffectsCommand(const EffectsFlags& flags);

struct ShankFlags {
  std::string output;  // The STL file (required).
  double rake_deg = 45.0;
  double thickness = 0.025;       // m, soil-facing width.
  double fore_aft_width = 0.110;  // m.
  double length = 0.533;          // m, along the axis.
  std::string tip = "0,0,0";      // The lowest point X,Y,Z (m).
};
Status WriteShankCommand(const ShankFlags& flags);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SCENARIO_COMMANDS_H_
