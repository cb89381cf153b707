# The article's soil bin at full size as a virtual soil-bin file (libs/soil_bin): the 1830 x 610 mm
# bin, a 450 mm bed of 3 mm spheres (the article's coarse-graining factor of 3 over D60 = 0.98 mm)
# at 1.34 Mg/m3, the injector shank over the 1016 mm stroke, the lab's steady-state options.
#
# NOT RUN here. Size: N = 1340 x 1.83 x 0.61 x 0.45 / m(3 mm) = about 2.2e7 particles (the
# schema and code take it; memory about 2 kB per particle = 45 GB). Cost, extrapolated from the
# throughput measured for the reduced bins on this 2-core machine (about 1e6 particle-steps/s per
# core, docs/soil-bin.md): time step 0.2 x Rayleigh = 2.0e-5 s, the stroke at 450 mm/s takes
# 2.27 s = 1.1e5 steps, i.e. 2.5e12 particle-steps, roughly 1.2e6 s (two weeks) per condition on
# 2 cores, plus the bed. Use soil_bin_sample.yaml (reduced) here, or a larger machine.
name: soil_bin_article
physics: soil_bin_physics.yaml
bin: {length: 1.83, width: 0.61, height: 0.61}
particles: {diameter: 0.003, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.45, settle_time: 0.6, preparation_friction: 0.0,
      relax_time: 0.1}
tool: {start_x: 0.30, travel: 1.016, ramp_time: 0.05}
output: {force_interval_s: 0.01, energy_interval_s: 0.01, figures: true}
# steady: absent, i.e. soilbin-draft's defaults (100 Hz, +/-5 %, 0.25 s running average, 0.5 s).
