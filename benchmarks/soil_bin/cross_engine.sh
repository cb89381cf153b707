#!/usr/bin/env bash
# The bundled DEM core against LIGGGHTS 3.8 on the same beds (docs/scale-out.md#liggghts-over-mpi):
# one condition of a bin, several seeds (beds), both engines from the same prepared bed of each
# seed; per engine the steady draft and rupture area with their seed scatter, both wall times.
#
#   benchmarks/soil_bin/cross_engine.sh [BUILD_DIR] [WORKDIR]
#   BIN=FILE SEEDS="1 2 3" SPEED=600 DEPTH=40 RANKS=1 THREADS=1 benchmarks/soil_bin/cross_engine.sh
#
# Each seed: `soilbin-dem sweep BIN --seed S` (bundled, THREADS threads) and the same with
# `--engine liggghts --ranks RANKS`, sharing WORKDIR/beds. Prints one line per run and the summary:
# mean, SD over seeds, the engines' difference and its combined scatter sqrt(sd1^2/n + sd2^2/n).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/ci}" && pwd)"
WORK="${2:-${TMPDIR:-/tmp}/soilbin-cross-engine}"
DEM="$BUILD/bin/soilbin-dem"
BIN="${BIN:-$HERE/bin_cross_engine.yaml}"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
command -v liggghts >/dev/null && command -v mpirun >/dev/null || {
  echo "needs liggghts and mpirun (scripts/setup: packages liggghts, openmpi-bin)" >&2; exit 2; }
mkdir -p "$WORK"
printf "speed_mm_s,depth_mm\n%s,%s\n" "${SPEED:-600}" "${DEPTH:-40}" > "$WORK/condition.csv"
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); $BIN"
for seed in ${SEEDS:-1 2 3}; do
  "$DEM" sweep "$BIN" --conditions "$WORK/condition.csv" --seed "$seed" --bed-cache "$WORK/beds" \
    --table "$WORK/soilbin_s$seed.csv" --threads "${THREADS:-1}" -q
  "$DEM" sweep "$BIN" --conditions "$WORK/condition.csv" --seed "$seed" --bed-cache "$WORK/beds" \
    --table "$WORK/liggghts_s$seed.csv" --engine liggghts --ranks "${RANKS:-1}" -q
done
python3 - "$WORK" ${SEEDS:-1 2 3} <<'PY'
import csv, math, sys
work, seeds = sys.argv[1], sys.argv[2:]
cols = ["draft_N", "rupture_mm2", "width_mm", "wall_seconds", "particles"]
runs = {}
print("%-8s %4s %9s %10s %8s %8s %9s" % ("engine", "seed", "particles", "draft_N", "rupt_mm2",
                                         "width_mm", "wall_s"))
for engine in ("soilbin", "liggghts"):
    for s in seeds:
        row = next(csv.DictReader(open("%s/%s_s%s_sweep/all_units.csv" % (work, engine, s))))
        v = {c: float(row[c]) for c in cols}
        runs.setdefault(engine, []).append(v)
        print("%-8s %4s %9.0f %10.3f %8.0f %8.1f %9.1f" % (engine, s, v["particles"], v["draft_N"],
              v["rupture_mm2"], v["width_mm"], v["wall_seconds"]))
def stats(engine, c):
    x = [r[c] for r in runs[engine] if not math.isnan(r[c])]
    m = sum(x) / len(x)
    sd = math.sqrt(sum((a - m) ** 2 for a in x) / (len(x) - 1)) if len(x) > 1 else float("nan")
    return m, sd, len(x)
for c in ("draft_N", "rupture_mm2", "wall_seconds"):
    (m1, s1, n1), (m2, s2, n2) = stats("soilbin", c), stats("liggghts", c)
    comb = math.sqrt(s1 ** 2 / n1 + s2 ** 2 / n2)
    print("%-12s soilbin %.4g +- %.2g (n=%d), liggghts %.4g +- %.2g (n=%d): liggghts - soilbin "
          "= %+.3g (%+.1f %%), combined scatter of the means %.2g" %
          (c, m1, s1, n1, m2, s2, n2, m2 - m1, 100 * (m2 / m1 - 1), comb))
PY
echo "# $(date -u +%FT%TZ) load $(cut -d' ' -f1-3 /proc/loadavg)"
