// soilbin-dem: the compact DEM core from the command line.
//
//   soilbin-dem run|validate|hash SCENARIO.yaml, effects, shank, bin BIN.yaml, export liggghts
//   BIN.yaml, sweep SCENARIO, resolution BIN.yaml: the flags of each subcommand
//   (docs/soilbin-dem.md)
// over the commands of libs/dem_scenario and libs/soil_bin (commands.h). Exit 0 ok, 1, 2 usage.
#include <boost/program_options.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/dem_scenario/commands.h"
#include "soilbin/soil_bin/commands.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-dem";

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

using cli::OptionalValue;

void AddModelFlags(po::options_description& d, soil_bin::ModelFlags* m, const char* out) {
  // clang-format off
  d.add_options()
      ("output-dir", OptionalValue(&m->output_dir), out)
      ("bed-cache", OptionalValue(&m->bed_cache),
       "folder of prepared beds (default: OUTPUT_DIR/beds)")
      ("seed", OptionalValue(&m->seed),
       "the DEM model's seed (the bed's packing; default: the bin file's)")
      ("effect-override", OptionalValue(&m->effect_override),
       "effects to switch on over every variant (soilbin-effect-override/1 JSON)");
}

// The flags of subcommand `cmd` into `d`, bound to `f`; its positional argument into `pos`.
void Describe(const std::string& cmd, po::options_description& d, Flags* f,
              po::positional_options_description* pos) {
  auto add = d.add_options();
  std::string* positional = nullptr;
  if (cmd == "run") {
    positional = &f->run.scenario;
    add("output-dir", OptionalValue(&f->run.output_dir),
        "output directory (default: the scenario's)")
       ("threads", OptionalValue(&f->run.threads),
        "OpenMP threads (0: all cores; default: the scenario's)")
       ("restart", OptionalValue(&f->run.restart), "continue from a checkpoint of this scenario")
       ("steps", OptionalValue(&f->run.steps), "total steps (overrides duration)")
       ("summary-json", OptionalValue(&f->run.summary_json), "write the run summary as JSON");
  } else if (cmd == "validate" || cmd == "hash") {
    positional = &f->scenario;
  } else if (cmd == "effects") {
    add("json", OptionalValue(&f->effects.json), "write the catalogue as JSON");
  } else if (cmd == "shank") {
    dem::ShankFlags& s = f->shank;
    add("output,o", po::value(&s.output), "STL file to write")
       ("rake-deg", po::value(&s.rake_deg)->default_value(s.rake_deg), "rake angle (deg)")
       ("thickness", po::value(&s.thickness)->default_value(s.thickness), "soil-facing width (m)")
       ("fore-aft-width", po::value(&s.fore_aft_width)->default_value(s.fore_aft_width), "(m)")
       ("length", po::value(&s.length)->default_value(s.length), "length along the axis (m)")
       ("tip", po::value(&s.tip)->default_value(s.tip), "lowest point X,Y,Z (m)");
  } else if (cmd == "bin") {
    positional = &f->bin.bin;
    add("speed", OptionalValue(&f->bin.speed_mm_s), "travel speed (mm/s)")
       ("depth", OptionalValue(&f->bin.depth_mm), "working depth (mm)")
       ("threads", OptionalValue(&f->bin.threads), "DEM threads (default: the bin file's)");
    AddModelFlags(d, &f->bin.model, "output directory (default: BIN_NAME_out)");
  } else if (cmd == "export liggghts") {
    soil_bin::ExportLiggghtsFlags& e = f->export_liggghts;
    positional = &e.bin;
    add("speed", OptionalValue(&e.speed_mm_s), "travel speed (mm/s)")
       ("depth", OptionalValue(&e.depth_mm), "working depth (mm)")
       ("ranks", OptionalValue(&e.ranks),
        "also run the deck with mpirun -np N and read the draft back");
    AddModelFlags(d, &e.model, "output directory (default: NAME_liggghts_vSPEED_dDEPTH)");
  } else if (cmd == "sweep") {
    soil_bin::SweepFlags& s = f->sweep;
    positional = &s.scenario;
    add("conditions", OptionalValue(&s.conditions),
        "CSV of conditions (speed_mm_s, depth_mm) for the grid")
       ("table", OptionalValue(&s.table),
        "also the simulation table here (one variant; output folder: "
        "FILE without extension + _sweep)")
       ("max-parallel", OptionalValue(&s.max_parallel), "conditions at once (0: the cores)")
       ("threads", OptionalValue(&s.threads), "DEM threads per condition (default: the file's)")
       ("engine", OptionalValue(&s.engine),
        "soilbin (the bundled core, default) or liggghts (MPI decks)")
       ("ranks", OptionalValue(&s.ranks), "--engine liggghts: MPI ranks per condition (default 1)");
    AddModelFlags(d, &s.model, "output directory (default: SWEEP_NAME_out)");
    cli::AddSchedulerFlags(&d, &f->scheduler, /*with_no_wait=*/true);
  } else if (cmd == "resolution") {
    soil_bin::ResolutionFlags& r = f->resolution;
    add("bin", po::value(&r.bin)->required(), "soil-bin file (positional)")
       ("speed", po::value(&r.speed_mm_s)->required(), "travel speed (mm/s)")
       ("depth", po::value(&r.depth_mm)->required(), "working depth (mm)")
       ("diameters-mm", po::value(&r.diameters_mm)->multitoken()->required(),
        "the ladder: at least three particle diameters (mm)")
       ("seeds", po::value(&r.seeds)->multitoken(), "bed seeds per size (default 1 2 3)")
       ("tolerance-percent", po::value(&r.tolerance_percent),
        "converged when the finest size is within this of the extrapolated value (default 5)")
       ("target-draft-cv-percent", po::value(&r.target_draft_cv_percent),
        "seed-to-seed CV of the draft to size the travel for (default 2)")
       ("target-rupture-cv-percent", po::value(&r.target_rupture_cv_percent),
        "seed-to-seed CV of the rupture area to size the travel for (default 5)")
       ("output-dir", po::value(&r.output_dir), "output folder (default BIN_NAME_resolution)")
       ("bed-cache", po::value(&r.bed_cache), "folder of prepared beds (default OUTPUT_DIR/beds)")
       ("threads", po::value(&r.threads), "DEM threads per run (default 1)")
       ("no-figure", po::bool_switch(&r.no_figure), "no resolution.png/.svg");
    pos->add("bin", 1);
  }
  // clang-format on
  if (positional != nullptr) {
    d.add_options()("scenario", po::value(positional), "the scenario file (positional)");
    pos->add("scenario", 1);
  }
}

const std::vector<std::string> kCommands = {"run", "validate",        "hash",  "effects",   "shank",
                                            "bin", "export liggghts", "sweep", "resolution"};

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
      kTool, cmd, argc, argv, kCommands,
      [&f](const std::string& c, po::options_description* d,
           po::positional_options_description* pos) { Describe(c, *d, &f, pos); },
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
