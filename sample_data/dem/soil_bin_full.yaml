# The article's soil bin at full size (1830 x 610 mm, bed filled by a lattice to 300 mm before
# settling) with 3 mm spheres and the calibrated soil contact (Hertz-Mindlin + EEPA + EPSD
# rolling), the injector shank at 150 mm working depth moving at 450 mm/s over its 1016 mm stroke.
#
# Size: about 6.4 million particles. NOT RUN in this repository: at the throughput measured for
# the 20k/100k benchmark beds on this 2-core machine (about 2-4e6 particle-steps/s), one second
# of simulated time (55,000 steps at 1.8e-5 s) would take roughly 1e5 s (28 h) per second simulated;
# the stroke at 450 mm/s lasts 2.26 s. Use coarse-graining (larger particles), a narrower bin
# segment, or a GPU back end for runs of this size; shank_small.yaml is the reduced version.
name: soil_bin_full
seed: 1
duration: 2.5
rayleigh_fraction: 0.2
domain: {min: [-0.05, -0.05, -0.05], max: [1.9, 0.7, 1.2]}
materials:
  - {name: soil, density: 2177, shear_modulus: 1.0e8, poisson_ratio: 0.32}
  - {name: steel, density: 7800, shear_modulus: 1.0e6, poisson_ratio: 0.30}
pairs:
  - materials: [soil, soil]
    restitution: 0.01
    friction: 0.50
    rolling_friction: 0.50
    effects:
      - name: eepa
        parameters: {constant_pull_off_force: -0.005, surface_energy: 0.43,
                     contact_plasticity_ratio: 0.926, slope_exponent: 1.5, tensile_exponent: 1.5,
                     tangential_stiffness_multiplier: 0.66667}
      - {name: rolling_epsd}
  - materials: [soil, steel]
    restitution: 0.01
    friction: 0.31
    rolling_friction: 0.13
    effects:
      - {name: rolling_epsd}
  - {materials: [steel, steel], restitution: 0.5, friction: 0.3}
particles:
  - checkpoint: {file: soil_bin_full_bed.ckpt}
geometry:
  - {name: bin, material: steel, box: {min: [0, 0, 0], max: [1.83, 0.61, 0.61], open_top: true}}
  - name: shank
    material: steel
    shank: {rake_angle_deg: 45, thickness: 0.025, fore_aft_width: 0.110, length: 0.533,
            tip: [0.2, 0.305, 0.15]}
    write_stl: shank.stl
    motion: {velocity: [0.45, 0, 0]}
    reference_point: [0.2, 0.305, 0.15]
    carve_distance: 0.0017
output:
  directory: soil_bin_full_out
  energy_interval: 1000
  force_interval: 55
  vtk_interval: 11000
