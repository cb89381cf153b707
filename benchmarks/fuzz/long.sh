#!/usr/bin/env bash
# The long fuzz runs of issue 22: every harness for 10 million executions or an hour (wall),
# whichever comes first, one harness at a time (the machine is shared), each under
# /usr/bin/time, appending one row per harness to OUT/long.csv:
#   harness, start and end (UTC), wall s, executions, exec/s, CPU s (user + system), load at
#   start, corpus after, crashes, exit code
# Resumable: a harness with a row in OUT/long.csv is not run again, so the sixteen hours this
# can take at worst are spread over several sessions (stop it between harnesses or in one: a
# harness cut short is run again whole, from the corpus it had grown in OUT/work). Touch
# OUT/PAUSE to hold it before the next harness (for a quiet benchmark), remove it to go on.
# Never stop a running fuzzer with SIGSTOP instead: libFuzzer's per-input -timeout counts wall
# time, so the input it was on when stopped is reported as a timeout after SIGCONT (session 11:
# csv_table "timeout after 884 s" on a 35-byte input that runs in 0.07 s).
#
#   benchmarks/fuzz/long.sh [--build DIR] [--out DIR] [--runs N] [--seconds S] [--nice K]
#                           [--only a,b]
#     --build   the fuzz build (default build/fuzz; cmake --preset fuzz && cmake --build --preset fuzz)
#     --out     where the table, the logs and the growing corpora live (default build/fuzz/long)
#     --runs    executions per harness (default 10000000)
#     --seconds the wall-time cap per harness (default 3600)
#     --nice    the niceness of the fuzzers (default 15: they take the idle CPU only)
#     --only    a comma list of harnesses (default: all, the fast ones first)
# Exit 1 when a harness crashed (its input is in OUT/work/crashes/NAME: fix, then keep it in
# tests/fuzz/regressions/NAME/); the other harnesses still run.
set -uo pipefail
cd "$(dirname "$0")/../.."
build=build/fuzz
out=""
runs=10000000
seconds=3600
nice_level=15
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift ;;
    --out) out=$2; shift ;;
    --runs) runs=$2; shift ;;
    --seconds) seconds=$2; shift ;;
    --nice) nice_level=$2; shift ;;
    --only) only=$2; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "long.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
out=${out:-$build/long}
mkdir -p "$out"
csv=$out/long.csv
[[ -s $csv ]] || echo "harness,start_utc,end_utc,wall_s,executions,exec_per_s,cpu_s,load_start,corpus,crashes,rc" >"$csv"
# The order: by executions per CPU second measured in session 8 (docs/reliability.md), so the
# harnesses that reach 10 million soonest come first; the YAML/JSON ones take their hour.
order="stl profile_csv imagej csv_table effect_override diagnosis dewesoft_text table_schema
       dem_trace dewesoft_mat sweep bin scenario calibration checkpoint session_manifest"
[[ -n $only ]] && order=${only//,/ }
failed=0
for h in $order; do
  if grep -q "^$h," "$csv"; then continue; fi
  [[ -x $build/fuzz/soilbin_fuzz_$h ]] || { echo "long.sh: no harness $h in $build/fuzz" >&2; exit 2; }
  while [[ -e $out/PAUSE ]]; do sleep 10; done
  start=$(date -u +%FT%TZ)
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%U %S" -o "$out/time_$h" nice -n "$nice_level" benchmarks/fuzz/run.sh \
    --build "$build" --runs "$runs" --seconds "$seconds" --only "$h" --work "$out/work" \
    >"$out/table_$h.txt" 2>"$out/err_$h.txt"
  rc=$?
  end=$(date -u +%FT%TZ)
  # run.sh's row: harness seconds executions exec/s corpus crashes.
  read -r _ wall execs rate corpus crashes < <(grep "^$h " "$out/table_$h.txt")
  cpu=$(awk '{printf "%.0f", $1 + $2}' "$out/time_$h")
  echo "$h,$start,$end,${wall:-},${execs:-},${rate:-},$cpu,$load,${corpus:-},${crashes:-},$rc" >>"$csv"
  [[ $rc -ne 0 ]] && failed=1
done
column -s, -t "$csv"
exit $failed
