# The smallest useful virtual soil bin (tests): 12 mm particles (about 3,500), a 90 mm bed, 140 mm
# of travel. Deliberately tight: the domain check must report the side and end walls.
name: bin_tiny
physics: ../../../sample_data/dem/soil_bin_physics.yaml
bin: {length: 0.32, width: 0.18, height: 0.14}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.09, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.08, travel: 0.14, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
# Reduced-size steady options: the coarse bed fails in wedges every ~0.15 s (+/-25 % draft
# cycles), so the band is wider and the windows shorter than the lab's (docs/soil-bin.md).
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.3,
         spike_window_s: 0.02}
threads: 1
