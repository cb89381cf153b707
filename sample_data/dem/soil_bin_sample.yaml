# The virtual soil bin at reduced size for the sample session's 15 conditions (speeds 350-450
# mm/s, depths 100-250 mm): the article's shank and working depths, coarse 25 mm particles
# (about 8x the article's 3 mm), a 820 x 500 mm bin segment with a 350 mm bed and 300 mm of
# travel. Runtimes are in docs/soil-bin.md. Far too coarse for quantitative agreement (the
# shank is one particle wide); it exercises the whole chain in minutes.
name: soil_bin_sample
physics: soil_bin_physics.yaml
bin: {length: 0.82, width: 0.50, height: 0.45}
particles: {diameter: 0.025, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.35, settle_time: 0.4, preparation_friction: 0.0,
      relax_time: 0.08}
tool: {start_x: 0.27, travel: 0.30, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.005, figures: true}
# Reduced-size steady options (coarse beds fail in wedges; docs/soil-bin.md).
steady: {rate_hz: 500, running_window_s: 0.15, min_duration_s: 0.15, tolerance: 0.3,
         spike_window_s: 0.02}
threads: 1
