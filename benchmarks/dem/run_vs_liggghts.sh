#!/usr/bin/env bash
# The DEM core against LIGGGHTS 3.8 on the same workloads, side by side, in the same run.
#
#   benchmarks/dem/run_vs_liggghts.sh [BUILD_DIR] [WORKDIR]
#   STEPS=1000 benchmarks/dem/run_vs_liggghts.sh        shorter timed runs
#   WORKLOADS="W1:20k:0 W2:20k:0" benchmarks/dem/run_vs_liggghts.sh   a subset
#   BASELINE=build/old benchmarks/dem/run_vs_liggghts.sh build/ci   also an older build, same run
#   REPS=3 benchmarks/dem/run_vs_liggghts.sh          best of 3 interleaved repetitions (default 1)
#   NPS=1 ...                                           only 1 rank / thread (default "1 2")
#   SKIP_LIGGGHTS=1 ...                                 soilbin-dem only (compare with LIGGGHTS
#                                   figures measured before, e.g. ../shared/bench/README.md)
#   PRECISION=mixed ...                                 soilbin's runs with precision: mixed
#                                   (docs/dem-engine.md "Precision"; the baseline gets it too, and
#                                   a build older than the option refuses the key)
#   EPSD_STIFFNESS=7.224 WORKLOADS="W2:20k:1" ...       soilbin's rolling_epsd with this
#                                   stiffness_factor (7.224 is LIGGGHTS epsd2's spring on this
#                                   material, docs/dem-effects.md; default 2.25, LIGGGHTS epsd)
#
# Workloads (../shared/bench/README.md): W1 = the settled bed (20k or 100k spheres), W2 = a 45 deg
# plate pulled through the 20k bed at 0.45 m/s; roll 0 = Hertz-Mindlin, 1 = + EPSD rolling
# (LIGGGHTS epsd2, soilbin rolling_epsd). Each workload runs LIGGGHTS (1 and 2 MPI ranks, via the
# shared peer.sh, which installs the Debian package `liggghts` when missing and builds the beds
# once, ~10 min) and then soilbin-dem (1 and 2 threads), interleaved, and prints
# particle-steps per second = N x steps / loop time (setup excluded) for both and the ratio; for
# W2 also the tool's mean Fx over the second half of the run in each code (lig_fx_N: LIGGGHTS'
# instantaneous samples every 100 steps; tool_fx_N: soilbin's, the same sampling).
# soilbin-dem runs with track_energy off, like LIGGGHTS (which computes no energy budget).
# With BASELINE (another build dir) its soilbin-dem runs right after each of ours (same workload,
# same thread count) and the columns before/ratio_before/speedup compare the two builds.
# With REPS > 1 the whole group (LIGGGHTS 1 and 2 ranks, ours, the baseline) is repeated REPS
# times per workload and each column keeps its best rate: on a shared machine the slow runs are the
# ones another job interrupted, and the best of a few interleaved runs is what each code can do.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/default}" && pwd)"
WORK="${2:-${TMPDIR:-/tmp}/soilbin-dem-bench}"
PEER="$ROOT/../shared/bench/liggghts"
DEM="$BUILD/bin/soilbin-dem"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
BASE_DEM=""
if [ -n "${BASELINE:-}" ]; then
  BASE_DEM="$(cd "$BASELINE" && pwd)/bin/soilbin-dem"
  [ -x "$BASE_DEM" ] || { echo "no $BASE_DEM: build the baseline's soilbin-dem first" >&2; exit 2; }
fi
command -v liggghts >/dev/null && command -v mpirun >/dev/null || {
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts openmpi-bin >/dev/null; }
mkdir -p "$WORK/dem" "$WORK/liggghts"
for b in 20k 100k; do
  [ -f "$WORK/dem/bed_$b.txt" ] || gunzip -c "$PEER/bed_$b.particles.txt.gz" > "$WORK/dem/bed_$b.txt"
done
# The plate: the shared copy, or the repository's (tests/data/dem, the same file) where the shared
# folder lacks it.
if [ -f "$PEER/tool_plate.stl" ]; then cp -f "$PEER/tool_plate.stl" "$WORK/dem/"
else cp -f "$ROOT/tests/data/dem/tool_plate.stl" "$WORK/dem/"; fi

box() { case $1 in 20k) echo "0.15 0.06";; 100k) echo "0.30 0.15";; esac; }

scenario() {  # scenario WL BED ROLL STEPS > file
  local wl=$1 bed=$2 roll=$3 steps=$4; set -- $(box "$bed"); local lx=$1 ly=$2
  cat <<YAML
name: ${wl}_${bed}_r${roll}
steps: $steps
time_step: 2.0e-5
skin: 0.001
track_energy: false
$( [ -n "${PRECISION:-}" ] && echo "precision: $PRECISION" )
domain: {min: [-0.01, -0.01, -0.01], max: [$(python3 -c "print($lx + 0.01)"), $(python3 -c "print($ly + 0.01)"), 0.2]}
materials:
  - {name: m, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}
pairs:
  - materials: [m, m]
    restitution: 0.1
    friction: 0.21
    rolling_friction: 0.41
$( [ "$roll" = 1 ] && echo "    effects: [{name: rolling_epsd, parameters: {stiffness_factor: ${EPSD_STIFFNESS:-2.25}}}]" )
particles:
  - liggghts_dump: {file: bed_$bed.txt, material: m}
geometry:
  - {name: bin, material: m, box: {min: [0, 0, 0], max: [$lx, $ly, 0.2], open_top: true}}
$( [ "$wl" = W2 ] && cat <<TOOL
  - name: tool
    material: m
    stl: {file: tool_plate.stl}
    motion: {velocity: [0.45, 0, 0]}
    reference_point: [0.06, 0.03, 0.028]
    carve_distance: 0.0017
TOOL
)
output: {vtk: false, force_interval: 100}
YAML
}

ours() {  # ours WL BED ROLL THREADS STEPS [BINARY] -> "pss N bytes fx_mean"
  local wl=$1 bed=$2 roll=$3 th=$4 steps=$5 tag="${1}_${2}_r${3}_t${4}" bin="${6:-$DEM}"
  [ "$bin" = "$DEM" ] || tag="${tag}_base"
  scenario "$wl" "$bed" "$roll" "$steps" > "$WORK/dem/$tag.yaml"
  (cd "$WORK/dem" && OMP_PROC_BIND=true "$bin" run "$tag.yaml" -q --threads "$th" \
     --output-dir "out_$tag" --summary-json "out_$tag.json")
  python3 - "$WORK/dem/out_$tag.json" "$WORK/dem/out_$tag/geometry_forces.csv" "$wl" <<'PY'
import json, sys, csv
s = json.load(open(sys.argv[1]))
fx = ""
if sys.argv[3] == "W2":
    rows = list(csv.DictReader(open(sys.argv[2])))
    half = rows[len(rows) // 2:]
    fx = "%.3f" % (sum(float(r["tool.fx_N"]) for r in half) / len(half))
print("%.4e %d %.0f %s" % (s["particle_steps_per_second"], s["particles"], s["bytes_per_particle"], fx))
PY
}

echo "# $(date -u +%FT%TZ) $(nproc) cores; $(liggghts -h 2>/dev/null | grep -m1 -o 'LIGGGHTS[^,]*' || echo LIGGGHTS)"
printf "%-4s %-5s %-4s %-4s %-7s %-6s %11s %11s %7s %9s %-9s %-9s" workload bed roll np N steps \
  liggghts soilbin ratio B/part tool_fx_N lig_fx_N
[ -n "$BASE_DEM" ] && printf " %11s %12s %7s %9s" before ratio_before speedup B/p_before
echo
best() { python3 -c "import sys; v=[float(x) for x in sys.argv[1:] if x not in ('', '?')]; print('%.4e' % max(v) if v else '?')" "$@"; }
ratio() { python3 -c "import sys; a, b = sys.argv[1:]; print('%.2f' % (float(a) / float(b)))" "$1" "$2" 2>/dev/null || echo "?"; }
for w in ${WORKLOADS:-W1:20k:0 W1:20k:1 W2:20k:0 W2:20k:1 W1:100k:0}; do
  IFS=: read -r wl bed roll <<< "$w"
  steps=${STEPS:-5000}; [ "$bed" = 100k ] && [ -z "${STEPS:-}" ] && steps=2000
  declare -A L=() S=() B=() N=() BY=() FX=() BBY=()
  for rep in $(seq "${REPS:-1}"); do
    lig=""
    [ -n "${SKIP_LIGGGHTS:-}" ] || \
      lig=$(STEPS=$steps ONLY="$wl $bed $roll" bash "$PEER/peer.sh" "$WORK/liggghts" | grep "^$wl $bed $roll ")
    for np in ${NPS:-1 2}; do
      L[$np]="${L[$np]:-} $(echo "$lig" | awk -v np=$np '$4 == np {print $8}')"
      read -r pss n bytes fx <<< "$(ours "$wl" "$bed" "$roll" "$np" "$steps")"
      S[$np]="${S[$np]:-} $pss"; N[$np]=$n; BY[$np]=$bytes; FX[$np]=$fx
      if [ -n "$BASE_DEM" ]; then
        read -r bpss bn bbytes bfx <<< "$(ours "$wl" "$bed" "$roll" "$np" "$steps" "$BASE_DEM")"
        B[$np]="${B[$np]:-} $bpss"; BBY[$np]=$bbytes
      fi
    done
  done
  for np in ${NPS:-1 2}; do
    l=$(best ${L[$np]}); pss=$(best ${S[$np]})
    lfx=""
    lf="$WORK/liggghts/force_${wl}_${bed}_r${roll}_np${np}.txt"
    [ "$wl" = W2 ] && [ -f "$lf" ] && lfx=$(awk '!/^#/ {s[n++] = $2} END {for (i = int(n / 2); i < n; ++i) {t += s[i]; m++} if (m) printf "%.3f", t / m}' "$lf")
    printf "%-4s %-5s %-4s %-4s %-7s %-6s %11s %11s %7s %9s %-9s %-9s" "$wl" "$bed" "$roll" "$np" \
      "${N[$np]}" "$steps" "$l" "$pss" "$(ratio "$pss" "$l")" "${BY[$np]}" "${FX[$np]}" "$lfx"
    if [ -n "$BASE_DEM" ]; then
      bpss=$(best ${B[$np]})
      printf " %11s %12s %7s %9s" "$bpss" "$(ratio "$bpss" "$l")" "$(ratio "$pss" "$bpss")" "${BBY[$np]}"
    fi
    echo
  done
done
