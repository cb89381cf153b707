// soilbin-tine: the analytic narrow-tine models (Godwin & Spoor, McKyes & Ali) beside the DEM.
//   predict       one condition: draft, vertical force, rupture and the draft's terms
//   table         a speed x depth grid or a conditions CSV into the simulation table
//   fingerprints  the diagnosis' baseline (terms off), one table per term, and the manifest
//   strength      soil strength from the lab's tests (direct shear fit, cone and compression
//   bounds)
// The subcommands (their flags are declared in flags.cpp); the commands are libs/tine (commands.h).
// Every flag is documented in docs/tine-model.md.
#include <boost/program_options.hpp>
#include <functional>
#include <iostream>
#include <string>

#include "flags.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/tine/commands.h"

namespace soilbin {
namespace {

using tine_tool::Describe;
using tine_tool::Flags;

namespace po = boost::program_options;
using tine::kTool;

// `soilbin-tine COMMAND`: its flags (ParseSubcommand) under its own --help caption.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv,
            const std::function<Status(const Flags&)>& run) {
  Flags f;
  return cli::ParseSubcommand(
      kTool, command, argc, argv, {"predict", "table", "fingerprints", "strength"},
      [&](const std::string& c, po::options_description* d, po::positional_options_description*) {
        Describe(c, d, &f);
      },
      [&] { return run(f); }, {.caption = caption, .prefix = ""});
}

int PredictMain(int argc, char** argv) {
  return SubMain("predict", "soilbin-tine predict --speed MM_S --depth MM [model options]", argc,
                 argv, [](const Flags& f) { return tine::RunPredict(f.predict, std::cout); });
}

int TableMain(int argc, char** argv) {
  return SubMain("table",
                 "soilbin-tine table (--conditions CSV | --speeds A,B --depths X,Y) --out FILE "
                 "[model options]",
                 argc, argv, [](const Flags& f) { return tine::RunTable(f.table); });
}

int FingerprintsMain(int argc, char** argv) {
  return SubMain(
      "fingerprints",
      "soilbin-tine fingerprints (--conditions CSV | --speeds --depths) --out-dir DIR [options]",
      argc, argv, [](const Flags& f) { return tine::RunFingerprints(f.fingerprints); });
}

int StrengthMain(int argc, char** argv) {
  return SubMain("strength", "soilbin-tine strength [--direct-shear CSV] [--cone-index-kpa X] ...",
                 argc, argv,
                 [](const Flags& f) { return tine::RunStrength(f.strength, std::cout); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  using soilbin::cli::Subcommand;
  return soilbin::cli::RunSubcommands(
      soilbin::tine::kTool, argc, argv,
      {Subcommand{"predict", "one condition: draft, vertical force, rupture, the draft's terms",
                  soilbin::PredictMain},
       Subcommand{"table", "a speed x depth grid or a conditions CSV into the simulation table",
                  soilbin::TableMain},
       Subcommand{"fingerprints",
                  "the diagnosis' baseline (terms off), one table per term, and its manifest",
                  soilbin::FingerprintsMain},
       Subcommand{"strength", "soil strength from direct shear, cone index, compression, repose",
                  soilbin::StrengthMain}});
}
