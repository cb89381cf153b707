#!/usr/bin/env bash
# The end-to-end diagnosis of a lab session with a hidden effect, timed (issue 10; the CI-sized
# version is tests/pipeline/hidden_effect_test.cpp, the walkthrough docs/diagnose-walkthrough.md):
#
#   soilbin-dem sweep (the bin WITH the hidden effect, liquid_bridge, on the baseline's bed) -> truth
#   soilbin-synth session -> soilbin-session process -> soilbin-archive add -> soilbin-validate
#   soilbin-diagnose plan --execute (baseline, extra seeds, fingerprints) -> analyze
#   confirmation rerun from effect_override.json -> analyze again
#   null session (truth = the baseline) -> analyze: "no effect needed"
#
# Its truth shares the baseline's bed; truths on other packings, with the shared-offset model and
# the false-alarm rate over many of them (issue 18), are other_packings.sh beside it.
#
# Usage: benchmarks/diagnose_e2e/run.sh [BUILD_DIR]      (default build/ci)
# Environment (defaults in brackets):
#   OUT      output folder [out/diagnose_e2e]; kept, and a rerun reuses finished DEM tables
#   BIN      bin file [tests/data/pipeline/bin_e2e.yaml]
#   SPEEDS   [350,400,450]   DEPTHS [30,35,40,45,50]   (mm/s, mm; every combination)
#   SEEDS    extra baseline seeds [1]
#   HIDDEN_VALUE  liquid_bridge surface tension of the truth, N/m [0.8] (θ = 0.8 of the reference 1)
#   DRAFT_CV RUPTURE_CV replicate CVs [0.04 0.05]   REPLICATES [3]
#   PARALLEL conditions at once [2]   NICE [10]   REPORT 1 = HTML reports and figures [1]
# Prints every stage's wall time, the DEM run counts and the diagnosis numbers.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$repo/build/ci}" && pwd)
bin_dir=$build/bin
OUT=${OUT:-$repo/out/diagnose_e2e}
BIN=${BIN:-$repo/tests/data/pipeline/bin_e2e.yaml}
SPEEDS=${SPEEDS:-350,400,450}
DEPTHS=${DEPTHS:-30,35,40,45,50}
SEEDS=${SEEDS:-1}
HIDDEN_VALUE=${HIDDEN_VALUE:-0.8}
DRAFT_CV=${DRAFT_CV:-0.04}
RUPTURE_CV=${RUPTURE_CV:-0.05}
REPLICATES=${REPLICATES:-3}
PARALLEL=${PARALLEL:-2}
NICE=${NICE:-10}
REPORT=${REPORT:-1}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
cd "$OUT"
for t in soilbin-dem soilbin-synth soilbin-session soilbin-archive soilbin-validate soilbin-diagnose; do
  [[ -x $bin_dir/$t ]] || { echo "run.sh: $bin_dir/$t is missing (build it first)" >&2; exit 1; }
done

now() { date +%s.%N; }
declare -a stage_names stage_secs
timed() {  # timed NAME COMMAND...: runs it and records its wall time
  local name=$1 t0 t1
  shift
  t0=$(now)
  "$@"
  t1=$(now)
  stage_names+=("$name")
  stage_secs+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}')")
  echo "== $name: ${stage_secs[-1]} s" >&2
}
report_flags() { [[ $REPORT == 1 ]] || echo "$@"; }

# The conditions.
echo "speed_mm_s,depth_mm" > conditions.csv
IFS=, read -ra speeds <<< "$SPEEDS"
IFS=, read -ra depths <<< "$DEPTHS"
for v in "${speeds[@]}"; do for d in "${depths[@]}"; do echo "$v,$d" >> conditions.csv; done; done
n=$(( ${#speeds[@]} * ${#depths[@]} ))

# The diagnosis' command template: soilbin-dem sweep with the hand-over flags.
tmpl="nice -n $NICE $bin_dir/soilbin-dem sweep $BIN --conditions {conditions} --seed {seed}"
tmpl+=" --effect-override {override} --table {table} --output-dir $OUT/dem/{name}"
tmpl+=" --bed-cache $OUT/beds --max-parallel $PARALLEL --threads 1 -q"
expand() {  # expand CONDITIONS SEED OVERRIDE TABLE NAME
  local s=$tmpl
  s=${s//\{conditions\}/$1}; s=${s//\{seed\}/$2}; s=${s//\{override\}/$3}
  s=${s//\{table\}/$4}; s=${s//\{name\}/$5}
  echo "$s"
}

# 1. The truth: liquid bridges (moist soil) hidden in the bin, on the baseline's own bed (seed 1).
cat > truth_override.json <<EOF
{
  "format": "soilbin-effect-override/1",
  "baseline_scenario": "$BIN",
  "status": "hidden-truth",
  "effects": [{"name": "liquid_bridge", "effect": "liquid_bridge", "pair": "particle-particle",
               "parameter": "surface_tension", "unit": "N/m", "value": $HIDDEN_VALUE}]
}
EOF
[[ -f dem_truth.csv ]] || timed "DEM truth ($n runs)" \
  sh -c "$(expand "$OUT/conditions.csv" 1 "$OUT/truth_override.json" "$OUT/dem_truth.csv" truth)"

# 2. The lab session, processed and archived.
lab_session() {  # lab_session TRUTH_TABLE ID SEED
  rm -rf "session_$2" "processed_$2"
  "$bin_dir/soilbin-synth" session --conditions "$1" --out "session_$2" --replicates "$REPLICATES" \
    --draft-cv "$DRAFT_CV" --rupture-cv "$RUPTURE_CV" --session-id "$2" --seed "$3" -q
  "$bin_dir/soilbin-session" process "session_$2" --out-dir "processed_$2" --jobs 2 \
    --px-per-mm 1 --processed-at 2026-12-14T00:00:00Z $(report_flags --no-figures --no-overlays --no-report) -q
  "$bin_dir/soilbin-archive" add "processed_$2" --archive lab.sqlite --replace -q
}
timed "lab session: synth, process, archive ($((n * REPLICATES)) runs)" \
  lab_session dem_truth.csv e2e-hidden 1010

# 3. The manifest and the plan (baseline, seeds, fingerprints).
candidates() {
  local conf=${1:-}
  cat <<EOF
{
  "description": "benchmarks/diagnose_e2e: an effect hidden in the bin (the truth: truth_override.json, dem_truth.csv)",
  "factors": ["speed_mm_s", "depth_mm"],
  "outputs": ["draft_N", "rupture_mm2"],
  "baseline": "plan/baseline.csv",
  "baseline_scenario": "$BIN",
  "baseline_seeds": [$(for s in $(seq 2 $((SEEDS + 1))); do printf '%s"plan/baseline_seed%d.csv"' "$([[ $s -gt 2 ]] && echo ', ')" "$s"; done)],
  "candidates": [
    {"name": "tool_adhesion", "effect": "tool_adhesion", "pair": "particle-tool",
     "parameter": "adhesion_stress", "unit": "Pa", "baseline_value": 0, "reference_value": 500000,
     "table": "plan/fp_tool_adhesion.csv"},
    {"name": "liquid_bridge", "effect": "liquid_bridge", "pair": "particle-particle",
     "parameter": "surface_tension", "unit": "N/m", "baseline_value": 0, "reference_value": 1.0,
     "table": "plan/fp_liquid_bridge.csv"},
    {"name": "rate_damping", "effect": "rate_damping", "pair": "particle-particle",
     "parameter": "coefficient", "unit": "Pa", "baseline_value": 0, "reference_value": 2000000,
     "table": "plan/fp_rate_damping.csv"}
  ],${conf}
  "command_template": "$tmpl"
}
EOF
}
candidates > manifest.json
arch="--experiment-archive lab.sqlite --archive-session"
timed "plan --execute (baseline, $SEEDS seed(s), 3 fingerprints: $(( n * (1 + SEEDS + 3) )) runs)" \
  "$bin_dir/soilbin-diagnose" plan --manifest manifest.json $arch e2e-hidden --seeds "$SEEDS" \
  --out-dir plan --execute

# 4. The baseline against the measurements.
timed "validate the baseline" "$bin_dir/soilbin-validate" $arch e2e-hidden \
  --simulation plan/baseline.csv --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2 \
  -o validation $( [[ $REPORT == 1 ]] && echo --report) -q

# 5. The diagnosis. The "lab" is one DEM run (--reference-is-dem) and each fingerprint one run
# that diverges from the baseline like another seed (--fingerprint-correlation 0).
noise=(--reference-is-dem --fingerprint-correlation 0)
timed "analyze" "$bin_dir/soilbin-diagnose" analyze --manifest manifest.json $arch e2e-hidden \
  "${noise[@]}" -o diagnosis $(report_flags --no-report) | tee diagnosis.txt

# 6. The confirmation rerun from effect_override.json, and the diagnosis again; one correction
# rerun when the secant step asks for it (next_runs.csv not empty).
last=diagnosis
for name in confirm correct; do
  [[ -f $last/effect_override.json && $(wc -l < "$last/next_runs.csv") -gt 1 ]] || break
  chosen=$(awk -F, 'NR == 2 {print $2}' "$last/next_runs.csv")
  value=$(awk -F, 'NR == 2 {print $4}' "$last/next_runs.csv")
  [[ -f $name.csv ]] || timed "DEM $name ($n runs)" \
    sh -c "$(expand "$OUT/plan/conditions_all.csv" 1 "$OUT/$last/effect_override.json" "$OUT/$name.csv" "$name")"
  candidates "
  \"confirmation\": {\"candidate\": \"$chosen\", \"value\": $value, \"table\": \"$name.csv\"}," \
    > "manifest_$name.json"
  timed "analyze with the $name run" "$bin_dir/soilbin-diagnose" analyze \
    --manifest "manifest_$name.json" $arch e2e-hidden "${noise[@]}" -o "diagnosis_$name" \
    $(report_flags --no-report) | tee "diagnosis_$name.txt"
  last=diagnosis_$name
done

# 7. The null session: truth = the baseline, same pipeline, no new DEM runs.
timed "null session: synth, process, archive" lab_session plan/baseline.csv e2e-null 2020
timed "analyze the null session" "$bin_dir/soilbin-diagnose" analyze --manifest manifest.json \
  $arch e2e-null "${noise[@]}" -o diagnosis_null $(report_flags --no-report) | tee diagnosis_null.txt

echo
echo "== diagnose_e2e: $n conditions x $REPLICATES replicates, bin $(basename "$BIN")"
reruns=0
for f in confirm.csv correct.csv; do if [[ -f $f ]]; then reruns=$((reruns + 1)); fi; done
runs=$(( n * (1 + 1 + SEEDS + 3 + reruns) ))
echo "DEM runs: $runs (truth $n, baseline $n, seeds $((SEEDS * n)), fingerprints $((3 * n)), confirmation/correction $((reruns * n)))"
for i in "${!stage_names[@]}"; do printf '  %-70s %8s s\n' "${stage_names[$i]}" "${stage_secs[$i]}"; done
if [[ -f dem/truth/sweep_summary.json ]]; then
  echo "DEM seconds per condition (sweep_summary.json):"
  for d in dem/*/; do
    printf '  %-20s %s\n' "$(basename "$d")" "$(grep -ho '"mean_seconds_per_condition[^,}]*' "$d/sweep_summary.json" || true)"
  done
fi
echo "candidates: diagnosis/candidates.csv; stages: $last/stages.csv"
column -s, -t < "$last/stages.csv" 2>/dev/null || cat "$last/stages.csv"
