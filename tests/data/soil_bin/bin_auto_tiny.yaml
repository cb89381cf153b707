# bin_tiny.yaml with its length and travel sized by the rule (docs/resolution.md, "Only the bin
# length the steady window needs"): the envelope 450 mm/s, 40 mm deep; 12 mm particles, run as the
# half against the mirror plane. The rule gives 236 mm of travel and a 521 mm bin (the arithmetic
# is tests/soil_bin/sizing_test.cpp); the run is tests/soil_bin/sizing_long_test.cpp.
name: bin_auto_tiny
physics: ../../../sample_data/dem/soil_bin_physics.yaml
bin: {length: auto, width: 0.18, height: 0.14, mirror_plane: true}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.09, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.08, travel: auto, ramp_time: 0.02}
sizing: {max_speed_mm_s: 450, max_depth_mm: 40}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.3,
         spike_window_s: 0.02}
threads: 1
