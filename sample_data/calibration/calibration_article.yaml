# The article's DEM calibration (Zeng et al. 2026, Tables 2-5) as a soilbin-calibrate file.
# Five Table 2 parameters with their ranges and their place in the soil model; the other
# Table 1 values come from the base soil model; three lab targets.
#   soilbin-calibrate design     --calibration sample_data/calibration/calibration_article.yaml
#   soilbin-calibrate sequential --calibration sample_data/calibration/calibration_article.yaml
# The virtual tests run at the reduced size of libs/calibration_tests (options below); see
# docs/soilbin-calibrate.md for the measured run times.
name: article_calibration
description: Bayer sandy loam, 3 mm spheres, Hertz-Mindlin + EEPA; the 28-run CCD of Table 3.
soil_model: soil_model.yaml
tolerance: 0.02
parameters:
  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7,
     maps_to: {kind: material_shear_modulus, material: soil}}
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {kind: pair_friction, pair: [soil, soil]}}
  - {name: rolling_friction, unit: "-", low: 0.01, high: 0.60,
     maps_to: {kind: pair_rolling_friction, pair: [soil, soil]}}
  - {name: pull_off_force, unit: N, low: 0.0, high: 0.01,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa,
               parameter: constant_pull_off_force, scale: -1}}
  - {name: surface_energy, unit: J/m2, low: 0.0, high: 1.0,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa, parameter: surface_energy}}
tests:
  - {name: repose}
  - {name: compression}
  - {name: cone}
targets:
  - {name: repose_deg, unit: deg, test: repose, measured: 34.4}
  - {name: compaction_energy_J, unit: J, test: compression, measured: 5.2}
  - {name: max_cone_index_kPa, unit: kPa, test: cone, measured: 845.3}
design: {kind: ccd, axial: face, centre_points: 2, generators: ["E=-ABCD"], model: quadratic}
sequential: {max_runs: 28, batch_size: 2}
