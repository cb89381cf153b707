# The cross-engine benchmark's bin (benchmarks/soil_bin/cross_engine.sh): bin_tiny's box, bed and
# model (tests/data/soil_bin/bin_tiny.yaml) with 10 mm particles instead of 12 mm, about 1.7 times
# as many (about 5,900 before the carve). Still tight (the loosened zone reaches the side walls);
# what it adds over the CI test is more particles per section and several beds per engine.
name: bin_cross_engine
physics: ../../sample_data/dem/soil_bin_physics.yaml
bin: {length: 0.32, width: 0.18, height: 0.14}
particles: {diameter: 0.010, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.09, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.08, travel: 0.14, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.3,
         spike_window_s: 0.02}
threads: 1
