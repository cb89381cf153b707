name: tiny
seed: 7
steps: 300
time_step: 2.0e-5
domain: {min: [-0.01, -0.01, -0.01], max: [0.03, 0.03, 0.1]}
materials:
  - {name: soil, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}
pairs:
  - materials: [soil, soil]
    restitution: 0.3
    friction: 0.5
    rolling_friction: 0.2
    effects:
      - {name: rolling_epsd}
particles:
  - lattice:
      min: [0, 0, 0]
      max: [0.02, 0.02, 0.03]
      count: 120
      material: soil
      diameter: {distribution: uniform, min: 0.0027, max: 0.0033}
geometry:
  - {name: bin, material: soil, box: {min: [0, 0, 0], max: [0.02, 0.02, 0.1]}}
  - name: blade
    material: soil
    shank: {rake_angle_deg: 45, thickness: 0.01, fore_aft_width: 0.01, length: 0.03, tip: [0.002, 0.01, 0.004]}
    motion: {profile: [[0, 0, 0, 0], [0.002, 0.2, 0, 0]]}
    carve_distance: 0.0017
output: {energy_interval: 50, force_interval: 50, vtk_interval: 150}
# A 120-particle scenario of 300 steps with a shank: tests/dem_scenario (schema, hash; the
# line numbers above are part of its expected messages) and tests/apps/soilbin-dem (run,
# restart identity).
