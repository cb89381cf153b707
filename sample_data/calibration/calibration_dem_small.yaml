# A reduced-size DEM calibration that runs in minutes on 2 cores: two free parameters (soil shear
# modulus and soil-soil static friction), the rest fixed at the article's Table 4 values, against
# the confined-compression and cone-penetrometer virtual tests at their Reduced() size
# (libs/calibration_tests). The targets are values of the reduced tests, not the lab's: the reduced
# column is smaller than the lab apparatus, so the lab's 5.2 J and 845.3 kPa are out of its reach.
#   soilbin-calibrate compare --calibration sample_data/calibration/calibration_dem_small.yaml
name: dem_small
soil_model: soil_model.yaml
tolerance: 0.03
max_parallel: 2
parameters:
  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7,
     maps_to: {kind: material_shear_modulus, material: soil}}
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {kind: pair_friction, pair: [soil, soil]}}
  - {name: rolling_friction, unit: "-", low: 0.01, high: 0.60, fixed: 0.41,
     maps_to: {kind: pair_rolling_friction, pair: [soil, soil]}}
  - {name: pull_off_force, unit: N, low: 0.0, high: 0.01, fixed: 0.005,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa,
               parameter: constant_pull_off_force, scale: -1}}
  - {name: surface_energy, unit: J/m2, low: 0.0, high: 1.0, fixed: 0.43,
     maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa, parameter: surface_energy}}
tests:
  - {name: compression}
  - {name: cone}
targets:
  - {name: compaction_energy_J, unit: J, test: compression, measured: 0.05}
  - {name: max_cone_index_kPa, unit: kPa, test: cone, measured: 100}
design: {kind: ccd, axial: face, centre_points: 1}
sequential: {max_runs: 10, batch_size: 2}
