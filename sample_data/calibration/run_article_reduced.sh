#!/usr/bin/env bash
# The reduced-size article calibration of docs/soilbin-calibrate.md, reproducibly:
#  1. the targets: the reduced virtual tests at the article's Table 4 parameters
#     (soilbin-calibrate evaluate), written into calibration_article_reduced.yaml in OUT;
#  2. soilbin-calibrate compare on that file: the 11-run CCD + verification, then the sequential
#     Ceres method to the CCD's error, then identifiability on every DEM run.
# calibration_article_reduced.yaml holds the targets of the run in the docs (this script wrote
# them into OUT/calibration.yaml; they were copied back).
# Usage: run_article_reduced.sh SOILBIN_CALIBRATE OUT   (DEM runs: 2 at a time, niced; hours of
# CPU on a loaded 2-core machine, resumable: rerun the same command to continue).
set -euo pipefail
tool=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
template="$here/calibration_article_reduced.yaml"
abs_soil='s|^soil_model: soil_model.yaml|soil_model: '"$here"'/soil_model.yaml|'
# The truth run: the same file with the repose standard error as a fourth target (an output of
# the same test).
sed -e "$abs_soil" "$template" \
    | sed -e '/^targets:/a\  - {name: repose_se_deg, unit: deg, test: repose, measured: 1}' \
    > "$out/truth.yaml"
start=$(date +%s)
nice -n 10 "$tool" evaluate -c "$out/truth.yaml" -o "$out/truth" --state-dir "$out/dem_runs" \
  --fix shear_modulus=5.63e6 --fix static_friction=0.21 --fix rolling_friction=0.41 \
  --fix pull_off_force=0.005 --fix surface_energy=0.43
value() { awk -F, -v t="$1" '$1 == t {print $3}' "$out/truth/evaluate.csv"; }
# The targets: the measured values of the file replaced by the truth run's.
set_target() { sed -e "/name: $1,/s/measured: [^,}]*/measured: $2/"; }
sed -e "$abs_soil" "$template" \
    | set_target repose_deg "$(value repose_deg)" \
    | set_target compaction_energy_J "$(value compaction_energy_J)" \
    | set_target max_cone_index_kPa "$(value max_cone_index_kPa)" > "$out/calibration.yaml"
echo "truth run: $(( $(date +%s) - start )) s" | tee "$out/timing.txt"
nice -n 10 "$tool" compare -c "$out/calibration.yaml" -o "$out" --state-dir "$out/dem_runs"
echo "total: $(( $(date +%s) - start )) s" | tee -a "$out/timing.txt"
