// soilbin-dem's flag table: every subcommand's flags (declarations only, bound to the typed flags
// structs of libs/dem_scenario and libs/soil_bin, commands.h), for main.cpp to parse with
// cli::ParseSubcommand. docs/soilbin-dem.md documents each flag.
#ifndef SOILBIN_APPS_SOILBIN_DEM_FLAGS_H_
#define SOILBIN_APPS_SOILBIN_DEM_FLAGS_H_

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/dem_scenario/commands.h"
#include "soilbin/soil_bin/commands.h"

namespace soilbin::dem_tool {

// Every subcommand's flags, bound to one value of each flags struct.
struct Flags {
  dem::RunFlags run;
  std::string scenario;  // validate, hash
  dem::EffectsFlags effects;
  dem::ShankFlags shank;
  soil_bin::BinFlags bin;
  soil_bin::ExportLiggghtsFlags export_liggghts;
  soil_bin::SweepFlags sweep;
  cli::SchedulerFlagValues scheduler;
  soil_bin::ResolutionFlags resolution;
};

// The subcommands, as ParseSubcommand names them ("export liggghts" is one).
extern const std::vector<std::string> kCommands;

// The flags of subcommand `cmd` into `d`, bound to `f`; its positional argument into `pos`.
void Describe(const std::string& cmd, boost::program_options::options_description& d, Flags* f,
              boost::program_options::positional_options_description* pos);

}  // namespace soilbin::dem_tool

#endif  // SOILBIN_APPS_SOILBIN_DEM_FLAGS_H_
