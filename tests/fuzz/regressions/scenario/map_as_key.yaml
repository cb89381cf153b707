# The article's shank (45 deg rake, 25 mm wide) pulled at 0.45 m/s through the bed that
# settle_small.yaml prepared (run that first; the bed is reused, jot rebuilt). Reduced size:
# the shank's tip is 20 mm deep in a 40 mm bed.
name: shank_small
duration: 0.05
rayleigh_fraction: 0.2
domain: {min: [-0.05, -0.01, -0.01], max: [0.15, 0.05, 0.7]}
materials:
  - {name: soil, densitp: 2177, shear_modulus: 0.63e6, poisson_ratio: 0.32}: settle_small_out/bed.# A small soil bed settled under gravity in an opeckpt}
gen o