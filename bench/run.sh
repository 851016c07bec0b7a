#!/usr/bin/env bash
# Builds Sinew's benchmark suite (Release, in build-bench/), runs it and prints the table with
# the key ratios against their targets (bench/README.md).
#
#   bench/run.sh                  boxes of ~1k, 10k, 100k tets and the real meshes, 3 repetitions
#   bench/run.sh --large          also the ~1M-tet box (assembly and CG-based runs only)
#   bench/run.sh --repetitions N  medians of N repetitions (default 3)
#   bench/run.sh --filter REGEX   only the benchmarks whose name matches
#   bench/run.sh --steps N        timed steps of the dynamic scene (default 6)
#   bench/run.sh --smoke          the smallest box, one iteration each (seconds)
#   bench/run.sh --build-dir DIR  build and write results there instead of build-bench
#
# Writes DIR/bench_results.json (Google Benchmark's JSON), DIR/bench_summary.json (the table's
# numbers, ratios and exponents) and DIR/bench_table.md (what is printed).
set -euo pipefail
cd "$(dirname "$0")/.."

build=build-bench
repetitions=3
filter=""
flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    --large) flags+=(--large) ;;
    --smoke) flags+=(--smoke); repetitions=1 ;;
    --repetitions) repetitions="$2"; shift ;;
    --filter) filter="$2"; shift ;;
    --steps) flags+=("--steps=$2"); shift ;;
    --build-dir) build="$2"; shift ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench/run.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

mkdir -p "$build"
jobs="$(nproc 2>/dev/null || echo 2)"
if ! cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSINEW_BUILD_BENCHMARKS=ON \
     > "$build/configure.log" 2>&1; then
  cat "$build/configure.log" >&2
  exit 1
fi
cmake --build "$build" -j "$jobs" --target sinew_bench

results="$build/bench_results.json"
args=(--benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true
      --benchmark_out="$results" --benchmark_out_format=json)
[ -n "$filter" ] && args+=(--benchmark_filter="$filter")
[ "$repetitions" = 1 ] && args=("${args[@]:2}")
"$build/bin/sinew_bench" "${flags[@]}" "${args[@]}"

echo
/usr/bin/python3 bench/report.py "$results" --summary "$build/bench_summary.json" \
  | tee "$build/bench_table.md"
