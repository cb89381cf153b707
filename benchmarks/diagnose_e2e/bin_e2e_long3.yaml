# The CI bin of tests/pipeline (tests/data/pipeline/bin_e2e.yaml) lengthened to three times its
# stroke (330 mm of travel, the box 220 mm longer: about 3,600 particles): issue 17 measured the
# steady draft's seed scatter at 400 mm/s falling from 9.8-12.6 % over 110 mm to 3.5-4.1 % over
# 330 mm. For benchmarks/diagnose_e2e/other_packings.sh (BIN=...), to set the detectable sizes and
# the cases of issue 18 on a bin whose scatter is not the CI bin's.
name: bin_e2e_long3
physics: ../../sample_data/dem/soil_bin_physics.yaml
bin: {length: 0.48, width: 0.15, height: 0.11}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.075, settle_time: 0.25, preparation_friction: 0.0,
      compact: false, relax_time: 0.1}
tool: {start_x: 0.07, travel: 0.33, ramp_time: 0.02}
output: {force_interval_s: 0.002, energy_interval_s: 0.004, figures: false}
# The cavity section: a slice of 4 diameters (the default 2 leaves too few undisturbed particles
# per 12 mm column for a surface fit whose scatter lets a 25 mm deep cavity count as a rupture).
rupture: {slice_thickness: 0.048}
# Reduced-size steady options (docs/soil-bin.md): the coarse bed fails in wedges every ~0.15 s and
# one wedge can lift the running average to twice the draft. With bin_tiny's ±30 % band and the
# window mean required above half the peak, 2 of 6 baseline conditions had no window (450 mm/s at
# 25 and 40 mm); a ±60 % band and a fifth of the peak find one in every condition, so the
# steady draft is the mean over the run after the ramp, as a coarse run allows.
steady: {rate_hz: 500, running_window_s: 0.1, min_duration_s: 0.08, tolerance: 0.6,
         engage_fraction: 0.2, spike_window_s: 0.02}
threads: 1
