#include "flags.h"

namespace po = boost::program_options;

namespace soilbin::tine_tool {
namespace {

void AddModelFlags(po::options_description* d, tine::ModelFlags* f) {
  // clang-format off
  d->add_options()
      ("model", po::value(&f->model)->default_value(f->model), "mckyes-ali or godwin-spoor")
      ("bulk-density", po::value(&f->bulk_density)->default_value(f->bulk_density),
       "soil bulk density (kg/m3); unit weight = density x 9.81")
      ("cohesion-kpa", po::value(&f->cohesion_kpa)->default_value(f->cohesion_kpa),
       "soil cohesion c (kPa)")
      ("friction-deg", po::value(&f->friction_deg)->default_value(f->friction_deg),
       "internal friction angle (deg)")
      ("tool-friction-deg", po::value(&f->tool_friction_deg)->default_value(f->tool_friction_deg),
       "soil-tool friction angle (deg; 17.2 = atan 0.31)")
      ("adhesion-kpa", po::value(&f->adhesion_kpa)->default_value(f->adhesion_kpa),
       "soil-tool adhesion (kPa)")
      ("surcharge-kpa", po::value(&f->surcharge_kpa)->default_value(f->surcharge_kpa),
       "surcharge on the surface (kPa)")
      ("width-mm", po::value(&f->width_mm)->default_value(f->width_mm),
       "tool width facing the soil (mm)")
      ("rake-deg", po::value(&f->rake_deg)->default_value(f->rake_deg),
       "rake angle from the horizontal (deg)")
      ("inertia-factor", po::value(&f->inertia_factor)->default_value(f->inertia_factor),
       "factor on McKyes' inertia term (0: off)")
      ("lateral-share", po::value(&f->lateral_share)->default_value(f->lateral_share),
       "share of lateral failure below the critical depth, 0..1 (0: crescent to full depth)");
  // clang-format on
}

void AddConditionFlags(po::options_description* d, tine::ConditionFlags* f) {
  d->add_options()("conditions", po::value(&f->conditions),
                   "CSV with speed_mm_s and depth_mm columns (an experiment or plan table)")(
      "speeds", po::value(&f->speeds), "grid speeds (mm/s, comma-separated)")(
      "depths", po::value(&f->depths), "grid depths (mm, comma-separated)");
}

}  // namespace

void Describe(const std::string& command, po::options_description* d, Flags* all) {
  if (command == "predict") {
    tine::PredictFlags& f = all->predict;
    AddModelFlags(d, &f.model);
    d->add_options()("speed", po::value(&f.speed_mm_s)->default_value(f.speed_mm_s),
                     "speed (mm/s)")("depth", po::value(&f.depth_mm)->default_value(f.depth_mm),
                                     "working depth (mm)");
  } else if (command == "table") {
    tine::TableFlags& f = all->table;
    AddModelFlags(d, &f.model);
    AddConditionFlags(d, &f.conditions);
    d->add_options()("out,o", po::value(&f.out)->required(), "simulation table to write (CSV)");
  } else if (command == "fingerprints") {
    tine::FingerprintsFlags& f = all->fingerprints;
    AddModelFlags(d, &f.model);
    AddConditionFlags(d, &f.conditions);
    // clang-format off
    d->add_options()
        ("out-dir,o", po::value(&f.out_dir)->required(),
         "where baseline.csv, fp_<term>.csv and manifest.json go")
        ("candidates", po::value(&f.candidates)->default_value(f.candidates),
         "terms to diagnose (switched off in the baseline)")
        ("outputs", po::value(&f.outputs)->default_value(f.outputs), "outputs the manifest names")
        ("experiment", po::value(&f.experiment), "experiment table the manifest names (optional)")
        ("reference-cohesion-kpa", po::value(&f.reference_cohesion_kpa),
         "cohesion of its fingerprint (default: --cohesion-kpa, or 5)")
        ("reference-adhesion-kpa", po::value(&f.reference_adhesion_kpa),
         "adhesion of its fingerprint (default: --adhesion-kpa, or 2)")
        ("reference-inertia-factor", po::value(&f.reference_inertia), "inertia factor (default 1)")
        ("reference-lateral-share", po::value(&f.reference_lateral), "lateral share (default 1)");
    // clang-format on
  } else if (command == "strength") {
    tine::StrengthFlags& f = all->strength;
    // clang-format off
    d->add_options()
        ("direct-shear", po::value(&f.direct_shear),
         "CSV with normal_stress_kPa, shear_stress_kPa per specimen")
        ("friction-deg", po::value(&f.friction_deg)->default_value(f.friction_deg),
         "friction angle for the bounds (deg; the direct shear fit's when given)")
        ("bulk-density", po::value(&f.bulk_density)->default_value(f.bulk_density), "kg/m3")
        ("cone-index-kpa", po::value(&f.cone_index_kpa), "cone index (kPa)")
        ("cone-depth-mm", po::value(&f.cone_depth_mm)->default_value(f.cone_depth_mm),
         "depth of the cone base at that index (mm)")
        ("cone-diameter-mm", po::value(&f.cone_diameter_mm)->default_value(f.cone_diameter_mm),
         "cone base diameter (mm; ASABE small cone 15.88)")
        ("compression-energy-j", po::value(&f.energy_j), "confined compression energy (J)")
        ("compression-travel-mm", po::value(&f.travel_mm)->default_value(f.travel_mm),
         "plunger travel over which that energy was spent (mm)")
        ("plunger-diameter-mm", po::value(&f.plunger_mm)->default_value(f.plunger_mm), "mm")
        ("repose-deg", po::value(&f.repose_deg), "angle of repose (deg)");
    // clang-format on
  }
}

}  // namespace soilbin::tine_tool
