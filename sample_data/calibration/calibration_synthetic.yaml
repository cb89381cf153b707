# A synthetic calibration with known truth: `soilbin-calibrate ... --model synthetic` replaces
# the DEM by the analytic model of libs/calib/include/soilbin/calib/synthetic_model.h, whose
# responses at the coded point (0.1, -0.3, 0.2, 0.0, 0.1) are the targets below. Runs in a second;
# docs/identifiability.md walks through its output.
name: synthetic_calibration
tolerance: 0.02
parameters:
  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7}
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60}
  - {name: rolling_friction, unit: "-", low: 0.01, high: 0.60}
  - {name: pull_off_force, unit: N, low: 0.0, high: 0.01}
  - {name: surface_energy, unit: J/m2, low: 0.0, high: 1.0}
targets:
  - {name: repose_deg, unit: deg, measured: 27.785}
  - {name: compaction_energy_J, unit: J, measured: 5.15227267}
  - {name: max_cone_index_kPa, unit: kPa, measured: 849.6192}
design: {kind: ccd, axial: face, centre_points: 2, generators: ["E=-ABCD"]}
sequential: {max_runs: 28}
