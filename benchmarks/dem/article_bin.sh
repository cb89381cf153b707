#!/usr/bin/env bash
# The article's 15 conditions on the resolved article bin (sample_data/dem/soil_bin_article_resolved.yaml:
# the article's cross-section, the half against the mirror plane, the active zone, the length and
# travel sized by the rule; docs/resolution.md §7) as a benchmark: the bed once per seed (in the
# first run's row), then every (speed, depth) one after the other under /usr/bin/time, so that each row
# has its wall time, user and system CPU time and peak memory next to the machine's load, the
# particles and steps, and the outputs (steady draft, vertical force, rupture area with its
# section SD, domain warnings, the loosened soil's reach ahead of the tool). Writes
#   OUT_DIR/article_bin.csv   one row per run (with_bed 1: the run that prepared the seed's bed)
#   OUT_DIR/article_bin.md    the same as a Markdown table, with the totals
#   OUT_DIR/runs/...          every run's files (summary.json, forces.csv, profile.csv)
# Not run in CI (hours): about 30 min per condition on 2 cores by the file's estimate, 7.5 h for
# the sweep with one seed. One DEM process at a time; nice -n 10. It resumes: a run whose folder
# has its summary.json and time file is not run again (its row is rebuilt from them), so the sweep
# can be run in pieces: a finished run is kept, and a run cut short continues from its last
# mid-run checkpoint (every CHECKPOINT_S = 600 wall seconds; its time is the sum of its pieces,
# less a piece killed together with its /usr/bin/time, which leaves no line).
# RERUN=1 reruns all.
#
#   benchmarks/dem/article_bin.sh [BUILD_DIR] [OUT_DIR]
#   BIN=sample_data/dem/soil_bin_article_resolved.yaml SPEEDS="350 400 450" \
#     DEPTHS="100 150 175 200 250" SEEDS="1" THREADS=2 benchmarks/dem/article_bin.sh build/ci /tmp/article
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build/ci}" && pwd)"
OUT="${2:-${TMPDIR:-/tmp}/soilbin-article-bin}"
DEM="$BUILD/bin/soilbin-dem"
[ -x "$DEM" ] || { echo "no $DEM: build the soilbin-dem target first" >&2; exit 2; }
BIN="${BIN:-$ROOT/sample_data/dem/soil_bin_article_resolved.yaml}"
BIN="$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")"
SPEEDS="${SPEEDS:-350 400 450}"
DEPTHS="${DEPTHS:-100 150 175 200 250}"
SEEDS="${SEEDS:-1}"
THREADS="${THREADS:-2}"
# Two threads on a shared machine wait at the barriers for a core another job holds; libgomp's
# default spin-wait then takes that core (docs/dem-engine.md, issue 19's night round: 2-4x slower
# at load 4). Passive waiting unless the caller says otherwise.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
# Every run checkpoints its shank pass every CHECKPOINT_S wall seconds (default 600), so a run
# killed at a session's end continues from its last checkpoint when the script is run again.
CHECKPOINT_S="${CHECKPOINT_S:-600}"
mkdir -p "$OUT/runs" "$OUT/beds"
CSV="$OUT/article_bin.csv"
echo "seed,speed_mm_s,depth_mm,with_bed,particles,steps,wall_s,user_s,sys_s,peak_rss_kB,load_start,load_end,draft_N,vertical_N,rupture_mm2,rupture_section_sd_mm2,steady_found,domain_warnings,reach_ahead_depths,frozen_fraction,length_m,travel_m" \
  > "$CSV"
echo "# $BIN: speeds $SPEEDS mm/s, depths $DEPTHS mm, seeds $SEEDS, $THREADS thread(s);" \
     "$(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
row() {  # seed speed depth with_bed dir timefile load_start load_end
  python3 - "$@" >> "$CSV" <<'PY'
import json, os, sys
seed, speed, depth, with_bed, d, tf, l0, l1 = sys.argv[1:9]
wall, user, syst, rss = open(tf).read().split()[-4:]
s = json.load(open(os.path.join(d, "summary.json"))) if os.path.exists(os.path.join(d, "summary.json")) else {}
f = lambda k, sub=None: "" if (sub or s).get(k) is None else f"{(sub or s)[k]:.6g}"
dom = s.get("domain", {})
n_p = s.get("particles")
print(",".join([seed, speed, depth, with_bed, "" if n_p is None else str(int(n_p)), str(s.get("steps", "")), wall,
                user, syst, rss, l0, l1, f("draft_N"), f("vertical_N"), f("rupture_mm2"),
                f("rupture_section_sd_mm2"), f("steady_found"), f("domain_warnings"),
                f("reach_ahead_depths", dom) if dom else "", f("frozen_fraction"),
                f("length_m"), f("travel_m")]))
PY
}
for seed in $SEEDS; do
  # The first condition of a seed prepares the bed (its row has with_bed 1); the others
  # reuse it from OUT_DIR/beds.
  first=1
  for v in $SPEEDS; do
    for dep in $DEPTHS; do
      dir="$OUT/runs/s${seed}_v${v}_d${dep}"
      if [ "${RERUN:-0}" != 1 ] && [ -f "$dir/summary.json" ] && [ -s "$dir.time" ] &&
         [ -f "$dir.load" ]; then
        read -r l0 l1 < "$dir.load"
        row "$seed" "$v" "$dep" "$first" "$dir" "$dir.time" "$l0" "$l1"
        first=0
        echo "kept $dir (finished earlier)"
        continue
      fi
      # A run killed after a mid-run checkpoint keeps its folder and continues from it; its
      # pieces' times add up ($dir.pieces: one "wall user sys rss" line per piece).
      if [ -f "$dir/run_state.json" ] && [ "${RERUN:-0}" != 1 ]; then
        echo "resuming $dir from its checkpoint"
      else
        rm -rf "$dir" "$dir.pieces"
      fi
      rm -f "$dir.load"
      l0=$(cut -d' ' -f1 /proc/loadavg)
      nice -n 10 /usr/bin/time -f "%e %U %S %M" -o "$dir.piece" "$DEM" bin "$BIN" --speed "$v" \
        --depth "$dep" --seed "$seed" --threads "$THREADS" --output-dir "$dir" \
        --bed-cache "$OUT/beds" --checkpoint-every "$CHECKPOINT_S" >> "$dir.log" 2>&1 ||
        echo "run s$seed v$v d$dep failed (see $dir.log)" >&2
      tail -1 "$dir.piece" >> "$dir.pieces"
      awk '{w += $1; u += $2; s += $3; if ($4 > m) m = $4} END {print w, u, s, m}' "$dir.pieces" \
        > "$dir.time"
      l1=$(cut -d' ' -f1 /proc/loadavg)
      [ -f "$dir/summary.json" ] && echo "$l0 $l1" > "$dir.load"
      row "$seed" "$v" "$dep" "$first" "$dir" "$dir.time" "$l0" "$l1"
      first=0
      tail -1 "$CSV"
    done
  done
done
python3 - "$CSV" > "$OUT/article_bin.md" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
keys = list(rows[0].keys()) if rows else []
print("| " + " | ".join(keys) + " |")
print("|" + " --- |" * len(keys))
for r in rows:
    print("| " + " | ".join(r[k] for k in keys) + " |")
tot = lambda k: sum(float(r[k]) for r in rows if r[k])
if rows:
    print(f"\nruns {len(rows)}: wall {tot('wall_s'):.0f} s, user {tot('user_s'):.0f} s, "
          f"system {tot('sys_s'):.0f} s, peak memory {max(int(r['peak_rss_kB']) for r in rows)} kB")
PY
cat "$OUT/article_bin.md"
echo "# load at end $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
