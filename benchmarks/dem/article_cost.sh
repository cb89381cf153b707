#!/usr/bin/env bash
# The cost of the article bin per particle-step at a few candidate particle sizes
# (sample_data/dem/soil_bin_article_resolved.yaml's header, docs/resolution.md §6): a short piece
# of the article condition (the article's cross-section, 610 mm wide and high with a 450 mm bed,
# run as the half against the mirror plane, but only LENGTH m long; a settle of SETTLE s; the
# shank at the deepest depth and the slowest speed over TRAVEL m), one DEM thread, nice -n 10.
# Per size: the user CPU time of the bed (the first call minus the second) and of the run (the
# second call, the bed cached), the particles and steps from bed.json / summary.json, and the
# user CPU seconds per particle-step of each. CPU time, not wall time: the machine is shared
# (the load average is printed next to each row). The active zone is off: this is the cost of an
# integrated particle-step. OMP_NUM_THREADS is set to THREADS: the bed stage runs with the
# model's thread count (0: all cores), not the bin file's `threads`, and an OpenMP thread that
# waits for a busy core spins, which inflates the user time on a loaded machine (measured: 5x
# on the 15 mm bed at load 6 with two threads); OMP_WAIT_POLICY=passive for the same reason.
#
#   benchmarks/dem/article_cost.sh [BUILD_DIR] [OUT_DIR]
#   DIAMETERS="18 15 12" LENGTH=0.4 SETTLE=0.6 TRAVEL=0.035 SPEED=350 DEPTH=250 THREADS=1 \
#     benchmarks/dem/article_cost.sh build/ci /tmp/cost
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/ci}" && pwd)"
OUT="${2:-${TMPDIR:-/tmp}/soilbin-article-cost}"
DEM="$BUILD/bin/soilbin-dem"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
DIAMETERS="${DIAMETERS:-18 15 12}"
LENGTH="${LENGTH:-0.4}"
SETTLE="${SETTLE:-0.6}"
TRAVEL="${TRAVEL:-0.035}"
SPEED="${SPEED:-350}"
DEPTH="${DEPTH:-250}"
THREADS="${THREADS:-1}"
mkdir -p "$OUT"
echo "# article cross-section, half bin, length $LENGTH m, settle $SETTLE s, travel $TRAVEL m at" \
     "$SPEED mm/s, $DEPTH mm deep, $THREADS thread(s); $(nproc) cores"
export OMP_NUM_THREADS="$THREADS" OMP_WAIT_POLICY=passive
printf "d_mm\tparticles\tbed_steps\tbed_cpu_s\tbed_cpu_per_ps\trun_steps\trun_cpu_s\trun_cpu_per_ps\tpeak_rss_kB\tload\n" \
  > "$OUT/cost.tsv"
for d in $DIAMETERS; do
  bin="$OUT/article_d$d.yaml"
  cat > "$bin" <<YAML
name: article_cost_d$d
physics: $ROOT/sample_data/dem/soil_bin_physics.yaml
bin: {length: $LENGTH, width: 0.61, height: 0.61, mirror_plane: true}
particles: {diameter: $(python3 -c "print($d / 1000)"), spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.45, settle_time: $SETTLE, preparation_friction: 0.0,
      relax_time: 0.1}
tool: {start_x: 0.15, travel: $TRAVEL, ramp_time: 0.05}
output: {force_interval_s: 0.01, energy_interval_s: 0.01, figures: false}
threads: $THREADS
YAML
  dir="$OUT/d$d"
  rm -rf "$dir" "$OUT/beds_d$d"
  load1=$(cut -d' ' -f1 /proc/loadavg)
  nice -n 10 /usr/bin/time -f "%U %S %M" -o "$OUT/time1_d$d" "$DEM" bin "$bin" --speed "$SPEED" \
    --depth "$DEPTH" --output-dir "$dir" --bed-cache "$OUT/beds_d$d" > "$OUT/log1_d$d" 2>&1 || true
  nice -n 10 /usr/bin/time -f "%U %S %M" -o "$OUT/time2_d$d" "$DEM" bin "$bin" --speed "$SPEED" \
    --depth "$DEPTH" --output-dir "$dir" --bed-cache "$OUT/beds_d$d" > "$OUT/log2_d$d" 2>&1 || true
  load2=$(cut -d' ' -f1 /proc/loadavg)
  python3 - "$OUT" "$d" "$load1-$load2" >> "$OUT/cost.tsv" <<'PY'
import glob, json, sys
out, d, load = sys.argv[1:4]
t1 = [float(x) for x in open(f"{out}/time1_d{d}").read().split()[-3:]]
t2 = [float(x) for x in open(f"{out}/time2_d{d}").read().split()[-3:]]
bed = json.load(open(glob.glob(f"{out}/beds_d{d}/bed_*.json")[0]))
run = json.load(open(f"{out}/d{d}/summary.json"))
bed_cpu, run_cpu = t1[0] - t2[0], t2[0]
n, bs, rs = run["particles"], bed.get("steps", 0), run["steps"]
nb = bed.get("particles", n)
print(f"{d}\t{n}\t{bs}\t{bed_cpu:.1f}\t{bed_cpu / (nb * bs):.3e}\t{rs}\t{run_cpu:.1f}\t"
      f"{run_cpu / (n * rs):.3e}\t{int(max(t1[2], t2[2]))}\t{load}")
PY
  tail -1 "$OUT/cost.tsv"
done
# The full condition at each candidate size (article_cost_estimate.py's header says how).
python3 "$HERE/article_cost_estimate.py" "$OUT/cost.tsv"
