# The mirror-plane benchmark bin (benchmarks/dem/mirror_plane.sh, docs/resolution.md "Mirror
# plane"): the CI bin's model and 12 mm particles (tests/data/pipeline/bin_e2e.yaml) in a box
# made long enough for a steady window (450 mm, 300 mm of travel) and wide enough that the
# loosened zone stays off the side walls at 40 mm depth. A reduced bin: the shank is about two
# particles wide. mirror_plane: false here; the script runs it both ways.
name: bin_mirror
physics: ../../sample_data/dem/soil_bin_physics.yaml
bin: {length: 0.45, width: 0.20, height: 0.11}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.075, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.07, travel: 0.30, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
rupture: {slice_thickness: 0.048, sections: 3, section_span: 0.15}
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.6,
         engage_fraction: 0.2, spike_window_s: 0.02}
threads: 1
