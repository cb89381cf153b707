#!/usr/bin/env bash
# The mirror plane against the full bin (docs/resolution.md, "Mirror plane"): one condition on the
# same bin run full and as a half against the symmetry plane, for several seeds, interleaved
# (full, mirror, per seed) so both see the same machine load; prints per run the steady draft,
# vertical force, rupture area, particles and wall time, then the seed means, SDs and CVs and the
# wall-time ratio full / mirror (the speed-up, same run).
#
#   benchmarks/dem/mirror_plane.sh [BUILD_DIR] [OUT_DIR]
#   BIN=benchmarks/dem/bin_mirror.yaml SEEDS="1 2 3" SPEED=400 DEPTH=40 THREADS=1 \
#     benchmarks/dem/mirror_plane.sh build/ci /tmp/mirror
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/ci}" && pwd)"
OUT="${2:-${TMPDIR:-/tmp}/soilbin-mirror-bench}"
DEM="$BUILD/bin/soilbin-dem"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
BIN="${BIN:-$HERE/bin_mirror.yaml}"
BIN="$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")"
SEEDS="${SEEDS:-1 2 3}"
SPEED="${SPEED:-400}"
DEPTH="${DEPTH:-40}"
THREADS="${THREADS:-1}"
mkdir -p "$OUT"
# The two bins (the file itself is never modified): physics made absolute, mirror_plane set.
for mode in full mirror; do
  flag=false
  [ "$mode" = mirror ] && flag=true
  sed -e "s#^physics: \(.*\)#physics: $(dirname "$BIN")/\1#" \
      -e "s#^bin: {\(.*\)}#bin: {\1, mirror_plane: $flag}#" "$BIN" > "$OUT/bin_$mode.yaml"
done
echo "# bin $BIN, seeds $SEEDS, $SPEED mm/s, $DEPTH mm, $THREADS thread(s);" \
     "$(nproc) cores, load at start $(cut -d' ' -f1-3 /proc/loadavg)"
printf "mode\tseed\tdraft_N\tvertical_N\trupture_mm2\tparticles\tbed_s\trun_s\tload\n" \
  > "$OUT/runs.tsv"
for seed in $SEEDS; do
  for mode in full mirror; do
    dir="$OUT/${mode}_s$seed"
    rm -rf "$dir"
    "$DEM" bin "$OUT/bin_$mode.yaml" --speed "$SPEED" --depth "$DEPTH" --seed "$seed" \
      --threads "$THREADS" --output-dir "$dir" --bed-cache "$OUT/beds" > "$dir.log" 2>&1
    python3 - "$dir/summary.json" "$mode" "$seed" "$(cut -d' ' -f1 /proc/loadavg)" \
      >> "$OUT/runs.tsv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = lambda v: "nan" if v is None else f"{v:.4g}"
print("\t".join([sys.argv[2], sys.argv[3], f(s["draft_N"]), f(s["vertical_N"]),
                 f(s["rupture_mm2"]), str(s["particles"]), "-", f(s["wall_seconds"]),
                 sys.argv[4]]))
PY
    tail -1 "$OUT/runs.tsv"
  done
done
python3 - "$OUT/runs.tsv" <<'PY'
import csv, math, statistics as st, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
def col(mode, key):
    return [float(r[key]) for r in rows if r["mode"] == mode and r[key] != "nan"]
print("| quantity | full: mean ± SD (CV) | mirror: mean ± SD (CV) | mirror - full (in full SDs) |")
print("| --- | --- | --- | --- |")
for key in ("draft_N", "vertical_N", "rupture_mm2", "particles", "run_s"):
    a, b = col("full", key), col("mirror", key)
    if len(a) < 2 or len(b) < 2:
        continue
    ma, mb, sa, sb = st.mean(a), st.mean(b), st.stdev(a), st.stdev(b)
    cv = lambda m, s: 100 * s / abs(m) if m else math.nan
    z = (mb - ma) / sa if sa > 0 else math.nan
    print(f"| {key} | {ma:.4g} ± {sa:.3g} ({cv(ma, sa):.1f} %) | {mb:.4g} ± {sb:.3g} "
          f"({cv(mb, sb):.1f} %) | {z:+.2f} |")
a, b = col("full", "run_s"), col("mirror", "run_s")
print(f"speed-up (wall, full / mirror, same run): {sum(a) / sum(b):.2f}")
PY
echo "# load at end $(cut -d' ' -f1-3 /proc/loadavg)"
