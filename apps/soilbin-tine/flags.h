// soilbin-tine's flag table: every subcommand's flags (declarations only, bound to the typed flags
// structs of libs/tine, commands.h), for main.cpp to parse with cli::ParseSubcommand.
// docs/tine-model.md documents each flag.
#ifndef SOILBIN_APPS_SOILBIN_TINE_FLAGS_H_
#define SOILBIN_APPS_SOILBIN_TINE_FLAGS_H_

#include <boost/program_options.hpp>
#include <string>

#include "soilbin/tine/commands.h"

namespace soilbin::tine_tool {

// Every subcommand's flags, so that a flag of another subcommand is refused by name.
struct Flags {
  tine::PredictFlags predict;
  tine::TableFlags table;
  tine::FingerprintsFlags fingerprints;
  tine::StrengthFlags strength;
};

// The flags of subcommand `command` into `d`, bound to `all`.
void Describe(const std::string& command, boost::program_options::options_description* d,
              Flags* all);

}  // namespace soilbin::tine_tool

#endif  // SOILBIN_APPS_SOILBIN_TINE_FLAGS_H_
