#!/usr/bin/env bash
# The diagnosis on lab sessions made from DEM runs on OTHER packings than the baseline's (issue
# 18): a real soil never shares the model's packing, so every truth here runs on a seed that is
# neither the baseline's (1) nor one of its extra seeds (2 .. SEEDS+1).
#
#   once, reused by every truth: soilbin-dem sweep of the baseline (seed 1), its SEEDS extra seeds,
#     the fingerprints (tool_adhesion, liquid_bridge, rate_damping on seed 1, common random
#     numbers) and the recalibration soil_friction +10 % (its own bin file, same bed and seed)
#   per truth seed s in TRUTH_SEEDS: soilbin-dem sweep of the truth on seed s -> soilbin-synth
#     session (exports + frames) -> soilbin-session process -> soilbin-archive add ->
#     soilbin-diagnose analyze --experiment-archive (the shared-offset model on, the default)
#
# and counts the verdicts: for TRUTH=null the gate's false-alarm rate (any verdict other than
# "agrees") next to its nominal α, with its 95 % interval.
#
# Usage: benchmarks/diagnose_e2e/other_packings.sh [BUILD_DIR]      (default build/ci)
# Environment (defaults in brackets):
#   OUT      output folder [out/diagnose_packings]; kept, a rerun reuses every finished table
#   BIN      bin file [tests/data/pipeline/bin_e2e.yaml]
#   SPEEDS   [350,400,450]   DEPTHS [30,35,40,45,50]   (mm/s, mm; every combination)
#   SEEDS    extra baseline seeds [4] (seeds 2 .. SEEDS+1; the shared offset's τ has SEEDS dof)
#   TRUTH    null | hidden | friction | unlisted | two | bridge_friction | bridge_damping [null]
#              null      the baseline scenario itself
#              hidden    liquid_bridge at HIDDEN_VALUE N/m (a candidate; θ = HIDDEN_VALUE)
#              friction  soil-soil friction x FRICTION_FACTOR (a recalibration case: +30 % is
#                        θ = 3 of the soil_friction candidate's +10 %)
#              unlisted  linear_cohesion at UNLISTED_VALUE J/m3 (not among the candidates)
#              two       liquid_bridge at HIDDEN_VALUE and tool_adhesion at TWO_ADHESION Pa
#              bridge_friction  liquid_bridge at HIDDEN_VALUE on the bin with the soil-soil friction
#                        x FRICTION_FACTOR: an effect and a mis-set parameter (two steps)
#              bridge_damping  liquid_bridge at HIDDEN_VALUE and rate_damping at TWO_DAMPING Pa:
#                        two physical effects (two steps)
#   TRUTH_SEEDS  the truths' packings: a list "101,102" or a range "101-120" [101-120]
#   FP_ADHESION  the tool_adhesion fingerprint's reference stress, Pa [5e5] (since the bin walls
#            have their own material it acts on the shank only: a larger one stands above the noise)
#   FP_RATE_DAMPING  the rate_damping fingerprint's coefficient, Pa [2000000] (a larger one
#            stands above the noise: 2 MPa moves this bin's draft by +6 ± 14 %)
#   HIDDEN_VALUE [0.8]   FRICTION_FACTOR [1.3]   UNLISTED_VALUE [3e5]   TWO_ADHESION [1e6]
#   TWO_DAMPING [2e7]
#   DRAFT_CV RUPTURE_CV replicate CVs [0.04 0.05]   REPLICATES [3]
#   FLAGS    analyze flags [--reference-is-dem --fingerprint-correlation 0]: the "lab" is one
#            DEM run on its own packing (its bed offset τ_lab = the bed's τ)
#   ALT_FLAGS  a second analysis of every session ["--reference-is-dem"] (ρ = 1, the linear
#            fit; the gate is the same, the fits differ); empty = none
#   RECAL_FACTOR  the recalibration candidate's reference: soil-soil friction x RECAL_FACTOR [1.1]
#            (a factor below 1 is a reference below the baseline: the candidate is two-sided)
#   RECAL    1 = the recalibration candidate soil_friction (+10 %) is offered [1]; 0 = the three
#            effects only (the candidates of tests/pipeline/hidden_effect_test.cpp)
#   REANALYZE  1 = analyze again every session of this truth already made (after a change of
#            soilbin-diagnose; no DEM run, no new session) [0]
#   NICE [10]   (one DEM process at a time, one thread: the shared machine's rule)
#   LANES [1]   2 = the shared tables of step 1 as two lanes of one-thread sweeps (a machine of
#            your own with two free cores; the CPU seconds per sweep stay comparable)
# Writes OUT/results.csv (one row per truth, seed and flag set: verdict, what it names, the gate's
# p-values, the leading candidate), OUT/timing.csv (wall and CPU seconds of every DEM sweep, with
# the load average) and prints the counts; OUT/summary_<TRUTH>.txt keeps them. A truth whose DEM
# sweep fails (a condition that stopped writes no table) gets the verdict `dem-failed` in
# results.csv and the other packings go on; the next call retries it. A shared table (step 1) that
# fails stops the script.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$repo/build/ci}" && pwd)
B=$build/bin
OUT=${OUT:-$repo/out/diagnose_packings}
BIN=${BIN:-$repo/tests/data/pipeline/bin_e2e.yaml}
SPEEDS=${SPEEDS:-350,400,450}
DEPTHS=${DEPTHS:-30,35,40,45,50}
SEEDS=${SEEDS:-4}
TRUTH=${TRUTH:-null}
TRUTH_SEEDS=${TRUTH_SEEDS:-101-120}
HIDDEN_VALUE=${HIDDEN_VALUE:-0.8}
FRICTION_FACTOR=${FRICTION_FACTOR:-1.3}
UNLISTED_VALUE=${UNLISTED_VALUE:-3e5}
TWO_ADHESION=${TWO_ADHESION:-1e6}
TWO_DAMPING=${TWO_DAMPING:-2e7}
DRAFT_CV=${DRAFT_CV:-0.04}
RUPTURE_CV=${RUPTURE_CV:-0.05}
REPLICATES=${REPLICATES:-3}
FLAGS=${FLAGS:---reference-is-dem --fingerprint-correlation 0}
ALT_FLAGS=${ALT_FLAGS---reference-is-dem}
RECAL=${RECAL:-1}
RECAL_FACTOR=${RECAL_FACTOR:-1.1}
FP_ADHESION=${FP_ADHESION:-500000}
FP_RATE_DAMPING=${FP_RATE_DAMPING:-2000000}
REANALYZE=${REANALYZE:-0}
NICE=${NICE:-10}
LANES=${LANES:-1}
[[ $LANES == 1 || $LANES == 2 ]] || { echo "other_packings.sh: LANES=$LANES (expected 1 or 2)" >&2; exit 2; }
for t in soilbin-dem soilbin-synth soilbin-session soilbin-archive soilbin-diagnose; do
  [[ -x $B/$t ]] || { echo "other_packings.sh: $B/$t is missing (build it first)" >&2; exit 1; }
done
case $TRUTH in null | hidden | friction | unlisted | two | bridge_friction | bridge_damping) ;;
  *) echo "other_packings.sh: TRUTH=$TRUTH (expected null, hidden, friction, unlisted, two, bridge_friction, bridge_damping)" >&2
     exit 2 ;;
esac
mkdir -p "$OUT"/{tables,scenarios,overrides,dem}
OUT=$(cd "$OUT" && pwd)
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
cd "$OUT"

# The truths' seeds: never the baseline's nor an extra seed's.
seeds=()
IFS=, read -ra parts <<< "$TRUTH_SEEDS"
for p in "${parts[@]}"; do
  if [[ $p == *-* ]]; then seeds+=($(seq "${p%-*}" "${p#*-}")); else seeds+=("$p"); fi
done
for s in "${seeds[@]}"; do
  if (( s >= 1 && s <= SEEDS + 1 )); then
    echo "other_packings.sh: truth seed $s is the baseline's or an extra seed's (1..$((SEEDS + 1)))" >&2
    exit 2
  fi
done

# The conditions (written only when they change, so the tables stay valid).
{ echo "speed_mm_s,depth_mm"
  IFS=, read -ra sp <<< "$SPEEDS"; IFS=, read -ra dp <<< "$DEPTHS"
  for v in "${sp[@]}"; do for d in "${dp[@]}"; do echo "$v,$d"; done; done; } > conditions.new
if [[ -f conditions.csv ]] && ! cmp -s conditions.new conditions.csv; then
  echo "other_packings.sh: $OUT holds tables of other conditions; use another OUT" >&2; exit 2
fi
mv conditions.new conditions.csv
n=$(( $(wc -l < conditions.csv) - 1 ))

# A bin file with the soil-soil friction scaled: the physics file copied with that one number
# changed, the bin file copied with its `physics:` pointing at the copy. The bin's name stays, so
# the bed (prepared at the bin's preparation_friction, not the soil's) is the same checkpoint.
physics_rel=$(awk '/^physics:/ {print $2}' "$BIN")
physics=$(cd "$(dirname "$BIN")" && cd "$(dirname "$physics_rel")" && pwd)/$(basename "$physics_rel")
scaled_bin() {  # scaled_bin FACTOR -> prints the bin file's path
  local f=$1 tag phys out
  tag=$(echo "$f" | tr . p)
  phys=$OUT/scenarios/physics_soil_friction_x$tag.yaml
  out=$OUT/scenarios/$(basename "${BIN%.yaml}")_soil_friction_x$tag.yaml
  awk -v f="$f" '
    /materials: \[soil, soil\]/ {soil = 1}
    soil && /^ *friction:/ {sub(/friction: *[0-9.eE+-]+/, sprintf("friction: %.6g", f * $2)); soil = 0}
    {print}' "$physics" > "$phys.tmp" && mv "$phys.tmp" "$phys"
  cmp -s "$physics" "$phys" && { echo "other_packings.sh: no soil-soil friction in $physics" >&2; exit 1; }
  sed "s|^physics:.*|physics: $phys|" "$BIN" > "$out.tmp" && mv "$out.tmp" "$out"
  echo "$out"
}
base_friction=$(awk '/materials: \[soil, soil\]/ {s = 1} s && /^ *friction:/ {print $2; exit}' "$physics")
recal_bin=$(scaled_bin "$RECAL_FACTOR")
# The +10 % table keeps its old name (tables made before RECAL_FACTOR stay valid).
recal_table=tables/fp_soil_friction.csv
[[ $RECAL_FACTOR == 1.1 ]] || recal_table=tables/fp_soil_friction_x$(echo "$RECAL_FACTOR" | tr . p).csv

override() {  # override FILE EFFECT-JSON...: an effect override with these entries
  local file=$1 body
  shift
  body=$(IFS=,; echo "$*")
  printf '{"format": "soilbin-effect-override/1", "baseline_scenario": "%s", "status": "hidden-truth",\n "effects": [%s]}\n' \
    "$BIN" "$body" > "$file"
}
lb() { printf '{"name": "liquid_bridge", "effect": "liquid_bridge", "pair": "particle-particle", "parameter": "surface_tension", "unit": "N/m", "value": %s}' "$1"; }
ta() { printf '{"name": "tool_adhesion", "effect": "tool_adhesion", "pair": "particle-tool", "parameter": "adhesion_stress", "unit": "Pa", "value": %s}' "$1"; }
rd() { printf '{"name": "rate_damping", "effect": "rate_damping", "pair": "particle-particle", "parameter": "coefficient", "unit": "Pa", "value": %s}' "$1"; }
lc() { printf '{"name": "linear_cohesion", "effect": "linear_cohesion", "pair": "particle-particle", "parameter": "energy_density", "unit": "J/m3", "value": %s}' "$1"; }
# The 0.5 MPa table keeps its old name (tables made before FP_ADHESION stay valid).
ta_name=fp_tool_adhesion
[[ $FP_ADHESION == 500000 ]] || ta_name=fp_tool_adhesion_$FP_ADHESION
override "overrides/$ta_name.json" "$(ta "$FP_ADHESION")"
override overrides/fp_liquid_bridge.json "$(lb 1.0)"
# The 2 MPa table keeps its old name too.
rd_name=fp_rate_damping
[[ $FP_RATE_DAMPING == 2000000 ]] || rd_name=fp_rate_damping_$FP_RATE_DAMPING
override "overrides/$rd_name.json" "$(rd "$FP_RATE_DAMPING")"

# One sweep: sweep NAME SCENARIO SEED TABLE [OVERRIDE]; a finished table is kept. Its wall and
# CPU seconds go to timing.csv with the 1-minute load average at its start.
[[ -f timing.csv ]] || echo "name,conditions,wall_s,user_s,sys_s,load_1min" > timing.csv
# A sweep in which a condition failed writes no table (soilbin-dem sweep --table): it returns 1
# after its timing row, so that a truth's failure costs that packing only (below); the shared
# tables of step 1 stop the script (nothing can be diagnosed without them).
sweep() {
  local name=$1 scenario=$2 seed=$3 table=$4 ovr=${5:-} load rc=0
  [[ -f $table ]] && return 0
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f '%e,%U,%S' -o "dem/$name.time" nice -n "$NICE" "$B/soilbin-dem" sweep "$scenario" \
    --conditions conditions.csv --seed "$seed" ${ovr:+--effect-override "$ovr"} --table "$table" \
    --output-dir "dem/$name" --bed-cache beds --max-parallel 1 --threads 1 -q || rc=$?
  echo "$name,$n,$(tail -1 "dem/$name.time"),$load" >> timing.csv
  echo "  DEM $name: $(tail -1 "dem/$name.time" | cut -d, -f1,2 | sed 's/,/ s wall, /') s CPU (load $load)" >&2
  if (( rc != 0 )); then
    echo "  DEM $name: the sweep failed (exit $rc; dem/$name/ has each condition's error)" >&2
    return 1
  fi
}
shared() { sweep "$@" || { echo "other_packings.sh: a shared table failed: $1" >&2; exit 1; }; }

# 1. The shared tables: baseline, extra seeds, fingerprints, the recalibration.
# With LANES=2 they run as two lanes of one-thread sweeps: seed 1 and its fingerprints (seed 1's
# bed is prepared first, by base_s1) next to the extra seeds, which reach rate_damping and the
# recalibration (seed 1's bed again, from the cache) only after their own four beds.
lane_seed1() {
  shared base_s1 "$BIN" 1 tables/baseline.csv
  shared "$ta_name" "$BIN" 1 "tables/$ta_name.csv" "overrides/$ta_name.json"
  shared fp_liquid_bridge "$BIN" 1 tables/fp_liquid_bridge.csv overrides/fp_liquid_bridge.json
}
lane_seeds() {
  local s
  for s in $(seq 2 $((SEEDS + 1))); do shared "base_s$s" "$BIN" "$s" "tables/baseline_seed$s.csv"; done
  [[ -f tables/baseline.csv ]] || { echo "other_packings.sh: lane 2 needs seed 1's bed (tables/baseline.csv)" >&2; exit 1; }
  shared "$rd_name" "$BIN" 1 "tables/$rd_name.csv" "overrides/$rd_name.json"
  [[ $RECAL != 1 ]] || shared "$(basename "${recal_table%.csv}")" "$recal_bin" 1 "$recal_table"
}
if [[ $LANES == 2 ]]; then
  lane_seed1 &
  lane1=$!
  # lane 2 waits for seed 1's bed only if its own seeds finish first
  (for s in $(seq 2 $((SEEDS + 1))); do shared "base_s$s" "$BIN" "$s" "tables/baseline_seed$s.csv"; done
   while [[ ! -f tables/baseline.csv ]] && kill -0 "$lane1" 2> /dev/null; do sleep 5; done
   lane_seeds) &
  lane2=$!
  rc1=0 rc2=0
  wait "$lane1" || rc1=$?
  wait "$lane2" || rc2=$?
  (( rc1 == 0 && rc2 == 0 )) || { echo "other_packings.sh: a shared lane failed" >&2; exit 1; }
else
  lane_seed1
  lane_seeds
fi

# The manifest (relative paths to it).
recal_json=
if [[ $RECAL == 1 ]]; then
  recal_json=",
    {\"name\": \"soil_friction\", \"kind\": \"recalibration\", \"effect\": \"soil_friction\",
     \"pair\": \"soil-soil\", \"parameter\": \"friction\", \"unit\": \"-\",
     \"baseline_value\": $base_friction, \"reference_value\": $(awk -v f="$base_friction" -v r="$RECAL_FACTOR" 'BEGIN {printf "%.6g", r * f}'),
     \"scenario\": \"$recal_bin\", \"table\": \"$recal_table\"}"
fi
seed_list=$(for s in $(seq 2 $((SEEDS + 1))); do printf '"tables/baseline_seed%d.csv",' "$s"; done)
cat > manifest.json <<EOF
{
  "description": "benchmarks/diagnose_e2e/other_packings.sh: truths on other packings than the baseline's",
  "factors": ["speed_mm_s", "depth_mm"],
  "outputs": ["draft_N", "rupture_mm2"],
  "baseline": "tables/baseline.csv",
  "baseline_scenario": "$BIN",
  "baseline_seeds": [${seed_list%,}],
  "candidates": [
    {"name": "tool_adhesion", "effect": "tool_adhesion", "pair": "particle-tool",
     "parameter": "adhesion_stress", "unit": "Pa", "baseline_value": 0, "reference_value": $FP_ADHESION,
     "value_range": [0, 1e8], "table": "tables/$ta_name.csv"},
    {"name": "liquid_bridge", "effect": "liquid_bridge", "pair": "particle-particle",
     "parameter": "surface_tension", "unit": "N/m", "baseline_value": 0, "reference_value": 1.0,
     "value_range": [0, 1], "table": "tables/fp_liquid_bridge.csv"},
    {"name": "rate_damping", "effect": "rate_damping", "pair": "particle-particle",
     "parameter": "coefficient", "unit": "Pa", "baseline_value": 0, "reference_value": $FP_RATE_DAMPING,
     "value_range": [0, 1e10], "table": "tables/$rd_name.csv"}$recal_json
  ],
  "not_offered": [{"effect": "linear_cohesion", "pair": "particle-particle"},
                  {"effect": "hysteretic_spring", "pair": "particle-particle"},
                  {"effect": "eepa", "pair": "particle-particle"}],
  "command_template": "nice -n $NICE $B/soilbin-dem sweep {scenario} --conditions {conditions} --seed {seed} --effect-override {override} --table {table} --bed-cache $OUT/beds --max-parallel 1 --threads 1 -q"
}
EOF

# 2. The truth's scenario and override.
truth_bin=$BIN truth_ovr=
case $TRUTH in
  hidden) truth_ovr=overrides/truth_hidden.json; override "$truth_ovr" "$(lb "$HIDDEN_VALUE")" ;;
  unlisted) truth_ovr=overrides/truth_unlisted.json; override "$truth_ovr" "$(lc "$UNLISTED_VALUE")" ;;
  two) truth_ovr=overrides/truth_two.json
       override "$truth_ovr" "$(lb "$HIDDEN_VALUE")" "$(ta "$TWO_ADHESION")" ;;
  friction) truth_bin=$(scaled_bin "$FRICTION_FACTOR") ;;
  bridge_damping) truth_ovr=overrides/truth_bridge_damping.json
                  override "$truth_ovr" "$(lb "$HIDDEN_VALUE")" "$(rd "$TWO_DAMPING")" ;;
  bridge_friction) truth_ovr=overrides/truth_hidden.json; override "$truth_ovr" "$(lb "$HIDDEN_VALUE")"
                   truth_bin=$(scaled_bin "$FRICTION_FACTOR") ;;
esac
tag=$TRUTH
case $TRUTH in
  hidden) tag+="_lb$HIDDEN_VALUE" ;; unlisted) tag+="_lc$UNLISTED_VALUE" ;;
  two) tag+="_lb${HIDDEN_VALUE}_ta$TWO_ADHESION" ;; friction) tag+="_x$FRICTION_FACTOR" ;;
  bridge_friction) tag+="_lb${HIDDEN_VALUE}_x$FRICTION_FACTOR" ;;
  bridge_damping) tag+="_lb${HIDDEN_VALUE}_rd$TWO_DAMPING" ;;
esac
mkdir -p "truth_$tag"

# 3. Per truth seed: the truth, the lab session, the diagnosis.
[[ -f results.csv ]] ||
  echo "truth,bin,seed,flags,verdict,named,gate_p,p_omnibus,shift_p,chi2_gls,cells,leader,leader_posterior,leader_theta,steps" > results.csv
analyze() {  # analyze SEED OUTDIR FLAGS...
  local s=$1 dir=$2
  shift 2
  rm -rf "$dir"
  if ! "$B/soilbin-diagnose" analyze --manifest manifest.json --experiment-archive "truth_$tag/lab.sqlite" \
      --archive-session "$tag-s$s" "$@" --no-report -o "$dir" -q > "$dir.txt" 2>&1; then
    printf '"%s","%s","%s","%s","error",,,,,,,,,,\n' "$tag" "$(basename "$BIN")" "$s" "$*" >> results.csv
    echo "  analyze failed: $(tail -2 "$dir.txt")" >&2
    return 0
  fi
  jq -r --arg t "$tag" --arg b "$(basename "$BIN")" --arg s "$s" --arg f "$*" '
    .statement as $st
    | ([.candidates[] | select(.name != "none")] | max_by(.posterior)) as $lead
    | [$t, $b, $s, $f, $st.verdict, ($st.named | join("|")), $st.gate.p, $st.gate.p_omnibus,
       ($st.gate.shift_p | map(tostring) | join("|")), $st.gate.chi2_gls, .misfit.cells,
       ($lead.name // ""), ($lead.posterior // ""), ($lead.theta // ""),
       ([$st.steps[] | .added] | join(">"))] | @csv' "$dir/diagnosis.json" >> results.csv
}
for s in "${seeds[@]}"; do
  table=truth_$tag/truth_s$s.csv
  key="^\"$tag\",\"$(basename "$BIN")\",\"$s\","
  truth_ok=1
  if [[ $TRUTH == null ]]; then
    sweep "null_s$s" "$BIN" "$s" "$table" || truth_ok=0
  else
    sweep "${tag}_s$s" "$truth_bin" "$s" "$table" "$truth_ovr" || truth_ok=0
  fi
  if (( truth_ok == 0 )); then
    # One packing's failed DEM run costs that packing, not the rest of the benchmark.
    grep -q "$key" results.csv ||
      printf '"%s","%s","%s","%s","dem-failed",,,,,,,,,,\n' "$tag" "$(basename "$BIN")" "$s" "$FLAGS" >> results.csv
    continue
  fi
  # A packing whose DEM failed on an earlier call and ran now: its old row goes.
  if grep -q "${key}.*\"dem-failed\"" results.csv; then
    grep -v "${key}.*\"dem-failed\"" results.csv > results.tmp || true
    mv results.tmp results.csv
  fi
  if [[ $REANALYZE == 1 && -d truth_$tag/processed_s$s ]]; then
    grep -v "$key" results.csv > results.tmp || true
    mv results.tmp results.csv
    # shellcheck disable=SC2086
    analyze "$s" "truth_$tag/diag_s$s" $FLAGS
    # shellcheck disable=SC2086
    [[ -z $ALT_FLAGS ]] || analyze "$s" "truth_$tag/diag_alt_s$s" $ALT_FLAGS
    continue
  fi
  # The lab session (its replicate noise seeded by the truth's seed), processed and archived.
  if ! grep -q "$key" results.csv; then
    sid=$tag-s$s
    rm -rf "truth_$tag/session_s$s" "truth_$tag/processed_s$s"
    # A condition whose truth run found no steady draft (steady_found 0, an empty draft_N) is
    # not a lab run: the session leaves it out (a lab that skipped one condition), said here.
    synth_in=$table
    dropped=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "draft_N") c = i; next}
                       c && $c == "" {k++} END {print k + 0}' "$table")
    if (( dropped > 0 )); then
      synth_in=truth_$tag/lab_input_s$s.csv
      awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "draft_N") c = i; print; next}
               $c != ""' "$table" > "$synth_in"
      echo "  truth s$s: no steady draft at $dropped condition(s); the lab session leaves them out" >&2
    fi
    if ! { "$B/soilbin-synth" session --conditions "$synth_in" --out "truth_$tag/session_s$s" \
             --replicates "$REPLICATES" --draft-cv "$DRAFT_CV" --rupture-cv "$RUPTURE_CV" \
             --session-id "$sid" --seed "$((1000 * s + 7))" -q &&
           "$B/soilbin-session" process "truth_$tag/session_s$s" \
             --out-dir "truth_$tag/processed_s$s" --jobs 1 --px-per-mm 1 \
             --processed-at 2026-12-24T00:00:00Z --no-figures --no-overlays --no-report -q &&
           "$B/soilbin-archive" add "truth_$tag/processed_s$s" --archive "truth_$tag/lab.sqlite" \
             --replace -q; }; then
      printf '"%s","%s","%s","%s","no-session",,,,,,,,,,\n' "$tag" "$(basename "$BIN")" "$s" "$FLAGS" >> results.csv
      echo "  truth s$s: the lab session could not be made (above)" >&2
      continue
    fi
    rm -rf "truth_$tag/session_s$s"  # the frames and exports (4 MB a session); the truth stays
    # shellcheck disable=SC2086
    analyze "$s" "truth_$tag/diag_s$s" $FLAGS
    # shellcheck disable=SC2086
    [[ -z $ALT_FLAGS ]] || analyze "$s" "truth_$tag/diag_alt_s$s" $ALT_FLAGS
  fi
done

# 4. The counts.
{
  echo "== other_packings: TRUTH=$tag, bin $(basename "$BIN"), $n conditions x $REPLICATES replicates,"
  echo "   baseline seed 1 + $SEEDS extra seeds, truths on seeds $TRUTH_SEEDS (${#seeds[@]} packings)"
  for f in "$FLAGS" ${ALT_FLAGS:+"$ALT_FLAGS"}; do
    echo "-- analyze $f:"
    awk -F'","' -v t="\"$tag" -v b="$(basename "$BIN")" -v f="$f" '
      $1 == t && $2 == b && $4 == f {v[$5]++; if ($5 == "no-session" || $5 == "error" || $5 == "dem-failed") next
                                     n++; if ($5 != "agrees") fa++}
      END {
        for (k in v) printf "   %-14s %d\n", k, v[k]
        if (n == 0) exit
        p = fa / n; z = 1.96
        c = (p + z*z/(2*n)) / (1 + z*z/n); h = z * sqrt(p*(1-p)/n + z*z/(4*n*n)) / (1 + z*z/n)
        lo = c - h; hi = c + h; if (lo < 0) lo = 0; if (hi > 1) hi = 1  # rounding at p = 0 or 1
        printf "   not \"agrees\": %d of %d sessions = %.3f (Wilson 95 %% %.3f-%.3f)\n", fa, n, p, lo, hi
      }' results.csv
  done
  d=$(ls -d truth_"$tag"/diag_s* 2>/dev/null | head -1)
  if [[ -n $d && -f $d/diagnosis.json ]]; then
    echo "-- detectable sizes (80 % at the gate's α), first session ($d):"
    jq -r '.statement.detectable[] | "   \(.name) (\(.kind)): θ \(.theta // "not at any strength"), change % \(.change_pct | map(if . == null then "-" else (. * 10 | round / 10 | tostring) end) | join(" / "))"' "$d/diagnosis.json"
    jq -r '.uncertainty[] | "   \(.output): replicate CV \(.cv_pooled), DEM CV \(.dem_cv), within \(.within_dem_cv), bed \(.bed_cv) (\(.bed_dof) dof)"' "$d/diagnosis.json"
  fi
  echo "-- DEM time (timing.csv): $(awk -F, 'NR > 1 {w += $3; c += $4 + $5; k++} END {printf "%d sweeps, %.0f s wall, %.0f s CPU", k, w, c}' timing.csv)"
} | tee "summary_$tag.txt"
