// soilbin-diagnose's flag table: every subcommand's flags (declarations only, bound to the typed
// flags structs of libs/diagnose, commands.h, and the scheduler flags), for main.cpp to parse with
// cli::ParseSubcommand. docs/diagnose.md documents each flag.
#ifndef SOILBIN_APPS_SOILBIN_DIAGNOSE_FLAGS_H_
#define SOILBIN_APPS_SOILBIN_DIAGNOSE_FLAGS_H_

#include <boost/program_options.hpp>
#include <string>

#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/diagnose/commands.h"

namespace soilbin::diagnose_tool {

// Every subcommand's flags, so that a flag of another one is refused by name.
struct Flags {
  diagnose::PlanFlags plan;
  cli::SchedulerFlagValues scheduler;  // plan's --scheduler slurm, --slurm-*, --no-wait, ...
  diagnose::AnalyzeFlags analyze;
  diagnose::SizeFlags size;
};

// The flags of subcommand `command` into `d`, bound to `all`.
void Describe(const std::string& command, boost::program_options::options_description* desc,
              Flags* all);

}  // namespace soilbin::diagnose_tool

#endif  // SOILBIN_APPS_SOILBIN_DIAGNOSE_FLAGS_H_
