# The article's calibration (Zeng et al. 2026, Tables 2-5) with all FIVE Table 2 parameters free,
# at the reduced size of the virtual tests (libs/calibration_tests Reduced(): 5 mm spheres, 50 mm
# columns, 20-25x the lab speeds, a 40 mm x 60 mm repose tube): shear modulus, soil-soil static
# and rolling friction, EEPA pull-off force and surface energy over Table 2's ranges; the article's
# 28-run design of Table 3 (face-centred CCD, half-fraction core E = -ABCD, 10 axial + 2 centre
# runs); three tests, three targets.
#   soilbin-calibrate compare -c sample_data/calibration/calibration_article_reduced5.yaml -o OUT
# The targets are those of calibration_article_reduced.yaml: the reduced tests' own responses at
# Table 4 (G 5.63e6 Pa, mu 0.21, mu_r 0.41, f0 0.005 N, dgamma 0.43 J/m2), measured by
# `soilbin-calibrate evaluate` with all five parameters at Table 4 (run_article_reduced.sh), so
# they are the known truth of this five-parameter case too: repose 44.83 +/- 0.81 deg (SE),
# compaction energy 0.03407 J, max cone index 36.97 kPa. Three targets cannot pin five
# parameters; `identify` says which combinations they leave free (docs/soilbin-calibrate.md).
name: article_calibration_reduced5
description: Bayer sandy loam (Table 4) at the reduced virtual-test size, five parameters free.
soil_model: soil_model.yaml
tolerance: 0.05
max_parallel: 1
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
  - {name: repose_deg, unit: deg, test: repose, measured: 44.83417992}
  - {name: compaction_energy_J, unit: J, test: compression, measured: 0.03406638253}
  - {name: max_cone_index_kPa, unit: kPa, test: cone, measured: 36.97024289}
design: {kind: ccd, axial: face, centre_points: 2, generators: ["E=-ABCD"], model: quadratic}
sequential: {initial_runs: 7, max_runs: 12, batch_size: 1}
