#include "flags.h"

#include "soilbin/cli/optional_value.h"

namespace po = boost::program_options;

namespace soilbin::dem_tool {
namespace {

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
  // clang-format on
}

}  // namespace

void Describe(const std::string& cmd, po::options_description& d, Flags* f,
              po::positional_options_description* pos) {
  // clang-format off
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
       ("threads", OptionalValue(&f->bin.threads), "DEM threads (default: the bin file's)")
       ("checkpoint-every", po::value(&f->bin.checkpoint_every_s),
        "a mid-run checkpoint every S wall seconds (0: none); a rerun resumes from it");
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
       ("ranks", OptionalValue(&s.ranks), "--engine liggghts: MPI ranks per condition (default 1)")
       ("checkpoint-every", po::value(&s.checkpoint_every_s),
        "each condition's mid-run checkpoint every S wall seconds (0: none)");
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
       ("checkpoint-every", po::value(&r.checkpoint_every_s),
        "each run's mid-run checkpoint every S wall seconds (0: none)")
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

}  // namespace soilbin::dem_tool
