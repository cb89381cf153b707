#!/usr/bin/env bash
# The analysis of docs/diagnose.md "Walkthrough on the sample session", from the DEM tables in
# this directory (no DEM is run: every table here is a recorded soilbin-dem sweep run of the
# plan). Processes and files the sample lab session exactly as scripts/demo does, validates the
# baseline, and runs the three analyses: the screening pass, the completed leader, and the one
# after the confirmation rerun. Seconds in all.
#   sample_data/diagnose_sample/run_walkthrough.sh [BIN_DIR] [OUT_DIR]
# BIN_DIR: where soilbin-session, soilbin-archive, soilbin-validate and soilbin-diagnose are
# (default build/default/bin); OUT_DIR default out/diagnose_sample.
# The DEM runs that made the tables (not run here; 55 runs, 56 min on one core, docs/diagnose.md):
#   soilbin-diagnose plan --manifest sample_data/diagnose_sample/manifest.json \
#     --experiment-archive DB --archive-session 2026-08-03-bayer-shank-synthetic --seeds 1 \
#     --screening -o PLAN
# then PLAN/run_plan.sh's commands (seed 2 on PLAN/conditions_screening.csv only; no
# liquid_bridge), rate_damping completed with --conditions PLAN/conditions_all.csv and the same
# --output-dir, and the confirmation with --effect-override diagnosis_complete/effect_override.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/default/bin}
out=${2:-out/diagnose_sample}
here=sample_data/diagnose_sample
session=sample_data/session/2026-08-03-bayer-shank
id=2026-08-03-bayer-shank-synthetic
mkdir -p "$out"

"$bin/soilbin-session" process "$session" --out-dir "$out/session" -q
"$bin/soilbin-archive" add "$out/session" --archive "$out/archive.sqlite" --replace -q
exp=(--experiment-archive "$out/archive.sqlite" --archive-session "$id")

"$bin/soilbin-validate" "${exp[@]}" --simulation "$here/baseline.csv" \
  --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2 \
  --out-dir "$out" --prefix validation_baseline -q

# 1. The screening pass: both screened fingerprints on the 5 corner and centre conditions.
"$bin/soilbin-diagnose" analyze --manifest "$here/manifest_screening.json" "${exp[@]}" \
  -o "$out/diagnosis_screening"
# 2. The leader completed on all 15 conditions. tool_adhesion's table covers the screening
#    conditions only (the screening dropped it), so only the completed candidate is scored.
"$bin/soilbin-diagnose" analyze --manifest "$here/manifest.json" "${exp[@]}" \
  --candidates rate_damping -o "$out/diagnosis_complete"
# 3. After the confirmation rerun at the estimated strength (the override analyze 2 wrote).
"$bin/soilbin-diagnose" analyze --manifest "$here/manifest_confirm.json" "${exp[@]}" \
  --candidates rate_damping -o "$out/diagnosis_confirm"
