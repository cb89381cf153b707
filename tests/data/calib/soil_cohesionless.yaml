# A cohesionless variant of sample_data/calibration/soil_model.yaml for the known-truth DEM
# calibration test (tests/calib/dem_known_truth_test.cpp): Table 1/Table 4 values without EEPA
# (Hertz-Mindlin with EPSD rolling resistance). Without EEPA's stiff unloading branch the stable
# time step is 1/sqrt(1 - 0.926) = 3.7x longer, so a reduced repose run costs seconds; the pile's
# angle is then set by sliding and rolling friction, which is what the test relies on.
name: soil_cohesionless
seed: 1
duration: 0.2
damping: edem
domain: {min: [-0.05, -0.05, -0.01], max: [0.05, 0.05, 0.2]}
materials:
  - {name: soil, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}
  - {name: steel, density: 7800, shear_modulus: 1.0e6, poisson_ratio: 0.30}
pairs:
  - materials: [soil, soil]
    restitution: 0.01
    friction: 0.21
    rolling_friction: 0.41
    effects:
      - {name: rolling_epsd}
  - materials: [soil, steel]
    restitution: 0.01
    friction: 0.31
    rolling_friction: 0.13
    effects:
      - {name: rolling_epsd}
  - {materials: [steel, steel], restitution: 0.5, friction: 0.3}
particles:
  - lattice:
      min: [0.0, 0.0, 0.0]
      max: [0.04, 0.04, 0.06]
      count: 1000
      material: soil
      diameter: {distribution: uniform, min: 0.0027, max: 0.0033}
geometry:
  - {name: box, material: steel, box: {min: [0, 0, 0], max: [0.04, 0.04, 0.2], open_top: true}}
output:
  directory: soil_cohesionless_out
