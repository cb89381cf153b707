# The active-zone benchmark bin (benchmarks/dem/active_zone.sh, docs/resolution.md "Active
# zone"): bin_mirror.yaml made twice as long (900 mm, 600 mm of travel) and run as a half against
# the mirror plane, so that most of the bed lies far ahead of or behind the tool at any time.
# A reduced bin (12 mm particles, the shank about two particles wide). The script runs it with
# and without the active zone.
name: bin_long
physics: ../../sample_data/dem/soil_bin_physics.yaml
bin: {length: 0.90, width: 0.20, height: 0.11, mirror_plane: true}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.075, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.07, travel: 0.60, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
rupture: {slice_thickness: 0.048, sections: 3, section_span: 0.3}
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.6,
         engage_fraction: 0.2, spike_window_s: 0.02}
threads: 1
