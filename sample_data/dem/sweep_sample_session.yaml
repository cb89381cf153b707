# The 15 conditions of the sample lab session (sample_data/session) on the reduced virtual soil
# bin: `soilbin-dem sweep sweep_sample_session.yaml --output-dir sweep_out` writes
# sweep_out/baseline.csv, the simulation table soilbin-validate reads.
name: sweep_sample_session
bin: soil_bin_sample.yaml
speeds_mm_s: [350, 400, 450]
depths_mm: [100, 150, 175, 200, 250]
variants:
  - {name: baseline}
