// soilbin-dem: the compact DEM core from the command line.
//
//   soilbin-dem run|validate|hash SCENARIO.yaml, effects, shank, bin BIN.yaml, export liggghts
//   BIN.yaml, sweep SCENARIO, resolution BIN.yaml: the flags of each subcommand
//   (docs/soilbin-dem.md; their table is flags.cpp)
// over the commands of libs/dem_scenario and libs/soil_bin (commands.h). Exit 0 ok, 1, 2 usage.
#include <boost/program_options.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "flags.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-dem";
using dem_tool::Flags;

Status Run(const std::string& cmd, const Flags& f) {
  if (cmd == "run") return dem::RunScenarioCommand(f.run);
  if (cmd == "validate") return dem::ValidateScenarioCommand(f.scenario);
  if (cmd == "hash") return dem::HashScenarioCommand(f.scenario);
  if (cmd == "effects") return dem::ListEffectsCommand(f.effects);
  if (cmd == "shank") return dem::WriteShankCommand(f.shank);
  if (cmd == "bin") return soil_bin::RunBinCommand(f.bin);
  if (cmd == "export liggghts") return soil_bin::RunExportLiggghtsCommand(f.export_liggghts);
  if (cmd == "sweep") return soil_bin::RunSweepCommand(f.sweep);
  return soil_bin::RunResolutionCommand(f.resolution);
}

// `argv` from the subcommand's name on ("export" then "liggghts" for export liggghts).
int SubMain(const std::string& cmd, int argc, char** argv) {
  const std::vector<std::string> command_line = cli::TaskCommandLine(argc, argv);
  if (cmd == "export liggghts") {  // The format is the second word.
    if (argc < 2 || std::string(argv[1]) != "liggghts") {
      std::cerr << kTool << ": usage error: export: expected `export liggghts BIN ...`\n";
      return 2;
    }
    --argc, ++argv;
  }
  Flags f;
  f.sweep.scheduling = [&] { return cli::ResolveScheduling(f.scheduler, command_line); };
  return cli::ParseSubcommand(
      kTool, cmd, argc, argv, dem_tool::kCommands,
      [&f](const std::string& c, po::options_description* d,
           po::positional_options_description* pos) { dem_tool::Describe(c, *d, &f, pos); },
      [&] { return Run(cmd, f); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  using soilbin::SubMain;
  auto sub = [](const char* name, const char* summary) -> soilbin::cli::Subcommand {
    const std::string cmd = std::string(name) == "export" ? "export liggghts" : name;
    return {name, summary, [cmd](int ac, char** av) { return SubMain(cmd, ac, av); }};
  };
  return soilbin::cli::RunSubcommands(
      soilbin::kTool, argc, argv,
      {sub("run", "run a scenario (outputs: energy.csv, geometry_forces.csv, VTK, checkpoint)"),
       sub("validate", "check a scenario file against the schema and build it"),
       sub("effects", "list the contact-effect catalogue"),
       sub("shank", "write the article's injector shank as STL"),
       sub("hash", "print the scenario hash carried by checkpoints"),
       sub("bin", "one virtual soil-bin condition (--speed, --depth): forces, draft, rupture"),
       sub("sweep",
           "the soil bin over a speed x depth grid (and variants), parallel, resumable or on "
           "Slurm; the simulation table soilbin-validate reads"),
       sub("export",
           "export liggghts BIN: one condition as a LIGGGHTS 3.8 deck (--ranks N runs it)"),
       sub("resolution", "one condition at a ladder of particle sizes and seeds: a verdict")});
}
