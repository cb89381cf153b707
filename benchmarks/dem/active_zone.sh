#!/usr/bin/env bash
# The active zone against the same bin without it (docs/resolution.md, "Active zone"): one
# condition on a long bin, several seeds, interleaved (off, on, per seed) so both see the same
# machine load; prints per run the steady draft, vertical force, rupture area, the mean frozen
# fraction and the wall time, then the seed means, SDs and CVs and the wall-time ratio off / on
# (the speed-up, same run).
#
#   benchmarks/dem/active_zone.sh [BUILD_DIR] [OUT_DIR]
#   BIN=benchmarks/dem/bin_long.yaml SEEDS="1 2" SPEED=400 DEPTH=40 THREADS=1 \
#     ZONE="{}" benchmarks/dem/active_zone.sh build/ci /tmp/zone
# ZONE: the bin file's active_zone section (default {}: the defaults, rest speed 1 % of the
# travel speed, wake distance twice the bed height).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/ci}" && pwd)"
OUT="${2:-${TMPDIR:-/tmp}/soilbin-zone-bench}"
DEM="$BUILD/bin/soilbin-dem"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
BIN="${BIN:-$HERE/bin_long.yaml}"
BIN="$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")"
SEEDS="${SEEDS:-1 2}"
SPEED="${SPEED:-400}"
DEPTH="${DEPTH:-40}"
THREADS="${THREADS:-1}"
ZONE="${ZONE:-{\}}"
mkdir -p "$OUT"
sed -e "s#^physics: \(.*\)#physics: $(dirname "$BIN")/\1#" "$BIN" | grep -v '^active_zone:' \
  > "$OUT/bin_off.yaml"
{ cat "$OUT/bin_off.yaml"; echo "active_zone: $ZONE"; } > "$OUT/bin_on.yaml"
echo "# bin $BIN, active_zone: $ZONE, seeds $SEEDS, $SPEED mm/s, $DEPTH mm, $THREADS thread(s);" \
     "$(nproc) cores, load at start $(cut -d' ' -f1-3 /proc/loadavg)"
printf "mode\tseed\tdraft_N\tvertical_N\trupture_mm2\tparticles\tfrozen\trun_s\tload\twarnings\n" \
  > "$OUT/runs.tsv"
for seed in $SEEDS; do
  for mode in off on; do
    dir="$OUT/${mode}_s$seed"
    rm -rf "$dir"
    "$DEM" bin "$OUT/bin_$mode.yaml" --speed "$SPEED" --depth "$DEPTH" --seed "$seed" \
      --threads "$THREADS" --output-dir "$dir" --bed-cache "$OUT/beds" > "$dir.log" 2>&1
    python3 - "$dir/summary.json" "$mode" "$seed" "$(cut -d' ' -f1 /proc/loadavg)" \
      >> "$OUT/runs.tsv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = lambda v: "nan" if v is None else f"{v:.4g}"
zone = [w for w in s["warnings"] if "active zone" in w]
print("\t".join([sys.argv[2], sys.argv[3], f(s["draft_N"]), f(s["vertical_N"]),
                 f(s["rupture_mm2"]), str(s["particles"]), f(s["frozen_fraction"]),
                 f(s["wall_seconds"]), sys.argv[4], "; ".join(zone) or "-"]))
PY
    tail -1 "$OUT/runs.tsv"
  done
done
python3 - "$OUT/runs.tsv" <<'PY'
import csv, math, statistics as st, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
def col(mode, key):
    return [float(r[key]) for r in rows if r["mode"] == mode and r[key] != "nan"]
print("| quantity | off: mean ± SD (CV) | on: mean ± SD (CV) | on / off |")
print("| --- | --- | --- | --- |")
for key in ("draft_N", "vertical_N", "rupture_mm2", "frozen", "run_s"):
    a, b = col("off", key), col("on", key)
    if not a or not b:
        continue
    sd = lambda x: st.stdev(x) if len(x) > 1 else math.nan
    cv = lambda x: 100 * sd(x) / abs(st.mean(x)) if st.mean(x) else math.nan
    ratio = st.mean(b) / st.mean(a) if st.mean(a) else math.nan
    print(f"| {key} | {st.mean(a):.4g} ± {sd(a):.3g} ({cv(a):.1f} %) | {st.mean(b):.4g} ± "
          f"{sd(b):.3g} ({cv(b):.1f} %) | {ratio:.3f} |")
a, b = col("off", "run_s"), col("on", "run_s")
print(f"speed-up (wall, off / on, same run): {sum(a) / sum(b):.2f}")
PY
echo "# load at end $(cut -d' ' -f1-3 /proc/loadavg)"
