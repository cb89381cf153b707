// soilbin-rupture's flag table: every subcommand's flags (declarations only, bound to the typed
// flags structs of libs/rupture, commands.h), for main.cpp to parse with cli::ParseSubcommand.
// docs/soilbin-rupture.md documents each flag.
#ifndef SOILBIN_APPS_SOILBIN_RUPTURE_FLAGS_H_
#define SOILBIN_APPS_SOILBIN_RUPTURE_FLAGS_H_

#include <boost/program_options.hpp>
#include <string>

#include "soilbin/rupture/commands.h"

namespace soilbin::rupture_tool {

// Every subcommand's flags, so that a flag of another subcommand is refused by name.
struct Flags {
  rupture::AnalyzeFlags analyze;
  rupture::ProfileFlags profile;
  rupture::SynthFlags synth;
  rupture::CameraFlags camera;
};

// The flags of subcommand `command` into `d`, bound to `all`.
void Describe(const std::string& command, boost::program_options::options_description* d,
              boost::program_options::positional_options_description* pos, Flags* all);

}  // namespace soilbin::rupture_tool

#endif  // SOILBIN_APPS_SOILBIN_RUPTURE_FLAGS_H_
