# The DEM soil model the virtual soil bin uses (materials, contact pairs, time step, damping,
# seed): the article's soil particle (2177 kg/m3) with Hertz-Mindlin + EPSD rolling resistance,
# at the reduced stiffness of shank_small.yaml. The bin files (soil_bin_*.yaml) take only the
# model from here; the particles and geometry below just make this a valid stand-alone scenario
# (`soilbin-dem validate soil_bin_physics.yaml`).
name: soil_bin_physics
seed: 7
duration: 0.01           # unused by the bin (each stage sets its own)
rayleigh_fraction: 0.2
damping: edem
domain: {min: [-0.05, -0.05, -0.05], max: [0.15, 0.15, 0.15]}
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
  - lattice: {min: [0, 0, 0], max: [0.05, 0.05, 0.05], count: 8, material: soil,
              diameter: {distribution: fixed, value: 0.01}}
geometry:
  - {name: floor, material: steel, plane: {point: [0, 0, 0], normal: [0, 0, 1]}}
