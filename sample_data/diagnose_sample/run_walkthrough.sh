#!/usr/bin/env bash
# The analysis of docs/diagnose.md "Walkthrough on the sample session", from the DEM tables in
# this directory (no DEM is run: every table here is a recorded soilbin-dem sweep run of the
# plan). Processes and files the sample lab session exactly as scripts/demo does, validates the
# baseline, and runs the three analyses: the screening pass, the completed leader, and the one
# after the confirmation rerun. Seconds in all.
#   sample_data/diagnose_sample/run_walkthrough.sh [BIN_DIR] [OUT_DIR]
# BIN_DIR: where soilbin-session, soilbin-archive, soilbin-validate and soilbin-diagnose are
# (default build/default/bin); OUT_DIR default out/diagnose_sample.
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

for stage in screening complete confirm; do
  manifest=$here/manifest_$stage.json
  [[ $stage == complete ]] && manifest=$here/manifest.json
  [[ -f $manifest ]] || continue
  echo "== analyze ($stage): $manifest" >&2
  "$bin/soilbin-diagnose" analyze --manifest "$manifest" "${exp[@]}" -o "$out/diagnosis_$stage"
done
