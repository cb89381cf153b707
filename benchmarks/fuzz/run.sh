#!/usr/bin/env bash
# Runs every libFuzzer harness (tests/fuzz, preset fuzz) single-process for a time limit or a
# number of executions and prints a table: harness, seconds, executions, exec/s, corpus, crashes.
#   benchmarks/fuzz/run.sh [--build DIR] [--seconds S] [--runs N] [--only a,b] [--work DIR]
#                          [--seed N] [--deterministic]
#     --build    the fuzz build folder (default build/fuzz; cmake --preset fuzz &&
#                cmake --build --preset fuzz)
#     --seconds  time limit per harness (default 60)
#     --runs     stop after N executions instead (with --seconds as a cap)
#     --only     a comma list of harness names
#     --work     where the growing corpora and crash inputs live (default build/fuzz/work);
#                a later run starts from the corpus an earlier one grew
#     --seed     libFuzzer's random seed (default 0: a new one each run); the CI smoke run
#                (scripts/test --fuzz) uses a fixed one, so a red run can be repeated
#     --deterministic  the same executions on every run of one build (the CI smoke run, scripts/test
#                --fuzz-runs): needs --runs and --seed; no time limit; a fresh corpus folder; the
#                seeds and regressions handed over as one sorted list (-seed_inputs, -shuffle=0);
#                no address randomisation (setarch -R, where the system allows it), so neither
#                the file system's directory order, the machine's speed nor the load addresses
#                change what is run
# Each corpus starts from the harness's seeds (sample_data, tests/data, tests/data/bad) and
# tests/fuzz/regressions/<harness>/ (the crashes found and fixed). A crash input is left as
# WORK/crashes/<harness>/crash-<sha1>: fix the parser, then copy it into
# tests/fuzz/regressions/<harness>/ so the unit suite keeps it (fuzz_regression_test).
# Exit 1 when a harness crashed. Single process: the machine is shared.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/fuzz
seconds=60
runs=0
only=""
work=""
seed=0
deterministic=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift ;;
    --seconds) seconds=$2; shift ;;
    --runs) runs=$2; shift ;;
    --only) only=$2; shift ;;
    --work) work=$2; shift ;;
    --seed) seed=$2; shift ;;
    --deterministic) deterministic=1 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
work=${work:-$build/work}
if [[ $deterministic -eq 1 && ( $runs -le 0 || $seed -le 0 ) ]]; then
  echo "run.sh: --deterministic needs --runs N and --seed N" >&2
  exit 2
fi
# A huge allocation returns NULL, as glibc's malloc does, instead of ASan's
# allocation-size-too-big report (libFuzzer's -rss_limit_mb still flags any malloc over 2 GiB as
# out-of-memory: a parser must not ask for one on a damaged size field).
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
shopt -s nullglob
fuzzers=("$build"/fuzz/soilbin_fuzz_*)
if [[ ${#fuzzers[@]} -eq 0 ]]; then
  echo "run.sh: no fuzzers in $build/fuzz (cmake --preset fuzz && cmake --build --preset fuzz)" >&2
  exit 1
fi
printf '%-18s %8s %12s %9s %8s %8s\n' harness seconds executions exec/s corpus crashes
failed=0
for bin in "${fuzzers[@]}"; do
  name=${bin##*/soilbin_fuzz_}
  if [[ -n $only && ",$only," != *",$name,"* ]]; then continue; fi
  corpus=$work/corpus/$name
  crashes=$work/crashes/$name
  if [[ $deterministic -eq 1 ]]; then rm -rf "$corpus" "$crashes"; fi
  mkdir -p "$corpus" "$crashes"
  regressions=tests/fuzz/regressions/$name
  extra=()
  launch=()
  if [[ $deterministic -eq 1 ]]; then
    # Every seed and regression file, in byte order of the path, as one list.
    list=$work/$name.seeds
    { SOILBIN_FUZZ_LIST_SEEDS=1 "$bin"; if [[ -d $regressions ]]; then echo "$regressions"; fi; } |
      while IFS= read -r seed_path; do find "$seed_path" -type f 2>/dev/null; done |
      LC_ALL=C sort -u >"$list.lines"
    if grep -q , "$list.lines"; then  # libFuzzer splits the list at commas.
      echo "run.sh: a seed path holds a comma, which -seed_inputs cannot take: $(grep -m1 , "$list.lines")" >&2
      exit 2
    fi
    paste -sd, "$list.lines" >"$list"
    # -reload=0: libFuzzer rereads its corpus folder every second by default, a clock in the run.
    limit=(-runs="$runs" -seed="$seed" -shuffle=0 -reload=0 -seed_inputs=@"$list")
    # Address randomisation changes what the instrumented code runs (hash tables and orders over
    # addresses), so two runs of one binary grew different corpora; without it they do not.
    launch=()
    if setarch "$(uname -m)" -R true 2>/dev/null; then launch=(setarch "$(uname -m)" -R); fi
  else
    # Seeds, flattened into the corpus under their path (files only; folders recursively).
    while IFS= read -r seed_path; do
      find "$seed_path" -type f -print0 2>/dev/null | while IFS= read -r -d '' f; do
        cp -n "$f" "$corpus/seed_$(echo "$f" | tr '/' '_')"
      done
    done < <(SOILBIN_FUZZ_LIST_SEEDS=1 "$bin")
    [[ -d $regressions ]] && extra=("$regressions")
    limit=(-max_total_time="$seconds")
    [[ $runs -gt 0 ]] && limit+=(-runs="$runs")
    [[ $seed -gt 0 ]] && limit+=(-seed="$seed")
  fi
  log=$work/$name.log
  t0=$(date +%s.%N)
  set +e
  "${launch[@]}" "$bin" "${limit[@]}" -timeout=20 -rss_limit_mb=2048 -max_len=131072 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "$corpus" "${extra[@]}" >"$log" 2>&1
  rc=$?
  set -e
  t1=$(date +%s.%N)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  execs=${execs:-0}
  n_crash=$(find "$crashes" -type f | wc -l)
  n_corpus=$(find "$corpus" -type f | wc -l)
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.0f", b - a}')
  rate=$(awk -v e="$execs" -v w="$wall" 'BEGIN{printf "%.0f", (w > 0 ? e / w : 0)}')
  printf '%-18s %8s %12s %9s %8s %8s\n' "$name" "$wall" "$execs" "$rate" "$n_corpus" "$n_crash"
  if [[ $rc -ne 0 || $n_crash -gt 0 ]]; then
    failed=1
    echo "  $name: exit $rc, see $log and $crashes/" >&2
    grep -m3 -E "ERROR|SUMMARY|contract broken" "$log" | sed 's/^/    /' >&2 || true
  fi
done
exit $failed
