# The article's calibration (Zeng et al. 2026, Tables 2-5) end to end at the reduced size of the
# virtual tests (libs/calibration_tests Reduced(): 5 mm spheres, 50 mm columns, 20-25x the lab
# speeds, a 40 mm x 60 mm repose tube). The five Table 2 parameters, three tests, three targets,
# a face-centred CCD and the sequential Ceres method. Three of the five are free (shear modulus,
# static and rolling friction) and the two EEPA parameters are fixed at Table 4; the CCD here is
# the 11-run face-centred one with the half-fraction core C = AB (Hartley's small composite
# design, the three-factor analogue of the article's E = -ABCD), + 1 verification
# (docs/soilbin-calibrate.md has the measured wall). The five-parameter case with the article's
# 28-run design is calibration_article_reduced5.yaml.
#   soilbin-calibrate compare -c sample_data/calibration/calibration_article_reduced.yaml -o OUT
# The lab's 5.2 J, 845.3 kPa and 34.4 deg are out of reach of the reduced beds (solid fraction
# 0.49-0.51 against the article's 0.62; 5 mm spheres in 50 mm columns). The targets below are the
# reduced tests' own responses at the Table 4 parameters (G 5.63e6 Pa, mu 0.21, mu_r 0.41, f0
# 0.005 N, dgamma 0.43 J/m2), measured by `soilbin-calibrate evaluate` with this file
# (sample_data/calibration/run_article_reduced.sh): a second known-truth case, in which the tool
# has to find Table 4 (or report that it cannot). Measured 2026-12-14 with this engine: repose
# 44.83 +/- 0.81 deg (SE), compaction energy 0.0341 J, max cone index 36.97 kPa.
name: article_calibration_reduced
description: Bayer sandy loam (Table 4) at the reduced virtual-test size; targets from the DEM.
soil_model: soil_model.yaml
tolerance: 0.05
max_parallel: 2
parameters:
  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7,
     maps_to: {kind: material_shear_modulus, material: soil}}
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {kind: pair_friction, pair: [soil, soil]}}
  - {name: rolling_friction, unit: "-", low: 0.01, high: 0.60,
     maps_to: {kind: pair_rolling_friction, pair: [soil, soil]}}
  - {name: pull_off_force, unit: N, low: 0.0, high: 0.01, fixed: 0.005,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa,
               parameter: constant_pull_off_force, scale: -1}}
  - {name: surface_energy, unit: J/m2, low: 0.0, high: 1.0, fixed: 0.43,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa, parameter: surface_energy}}
tests:
  - {name: repose}
  - {name: compression}
  - {name: cone}
targets:
  - {name: repose_deg, unit: deg, test: repose, measured: 44.83417992}
  - {name: compaction_energy_J, unit: J, test: compression, measured: 0.03406638253}
  - {name: max_cone_index_kPa, unit: kPa, test: cone, measured: 36.97024289}
design: {kind: ccd, axial: face, centre_points: 1, generators: ["C=AB"], model: quadratic}
sequential: {initial_runs: 4, max_runs: 6, batch_size: 2}
