# A small soil bed settled under gravity in an open box and saved as a checkpoint, with the
# article's particle (3 mm spheres, 2177 kg/m3) and Hertz-Mindlin + EPSD rolling resistance.
# About 1,600 particles; runs in ~10 s on 2 cores.
name: settle_small
seed: 42
duration: 0.3            # s
rayleigh_fraction: 0.2
damping: edem
domain: {min: [-0.01, -0.01, -0.01], max: [0.09, 0.05, 0.2]}
materials:
  - {name: soil, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}
  - {name: steel, density: 7800, shear_modulus: 5.63e6, poisson_ratio: 0.30}
pairs:
  - materials: [soil, soil]
    restitution: 0.1
    friction: 0.5
    rolling_friction: 0.2
    effects:
      - {name: rolling_epsd}
  - {materials: [soil, steel], restitution: 0.1, friction: 0.31, rolling_friction: 0.13}
  - {materials: [steel, steel], restitution: 0.5, friction: 0.3}
particles:
  - lattice:
      min: [0.0, 0.0, 0.0]
      max: [0.08, 0.04, 0.12]
      count: 1600
      material: soil
      diameter: {distribution: uniform, min: 0.0027, max: 0.0033}
geometry:
  - {name: bin, material: steel, box: {min: [0, 0ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ, 0], max: [0.08, 0.04, 0.2], open_top: true}}
output:
  directory: settle_small_out
  energy_interval: 500
  vtk_interval: 5000
  checkpoint: bed.ckpt
