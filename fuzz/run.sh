#!/usr/bin/env bash
# Builds the libFuzzer targets into build-fuzz/ (clang, ASan + UBSan) and runs each for
# SECONDS_PER_TARGET seconds (default 30), seeded from tests/data, the examples' scenes and
# ../shared/meshes when present. Prints per target: executions, exec/s, time, findings.
# Exits non-zero when any target found a crash, a hang, a leak or a sanitizer report; the
# inputs are in build-fuzz/findings/<target>/. See fuzz/README.md.
#   fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-30}"
shift || true
all_targets=(fuzz_read_medit fuzz_read_gmsh fuzz_read_tetgen fuzz_read_vtk fuzz_read_vtu
             fuzz_read_surface fuzz_scene)
if [ "$#" -gt 0 ]; then targets=("$@"); else targets=("${all_targets[@]}"); fi
build=build-fuzz
jobs="${SINEW_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# -O1 with line tables, as libFuzzer's documentation advises (fast to build, and reports name
# file and line); a unity build parses the library's headers once per 8 sources.
cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=8 \
  -DSINEW_BUILD_FUZZERS=ON -DSINEW_BUILD_TESTS=OFF -DSINEW_BUILD_APP=OFF \
  -DSINEW_BUILD_PYTHON=OFF -DSINEW_BUILD_BENCHMARKS=OFF \
  "-DSINEW_MODULES=common;mesh;fem;materials;energies;optimization;time_integration;scene" > /dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

shared=../shared/meshes
if [ -d "$shared" ]; then
  echo "Seeds: tests/data, examples and $shared"
else
  echo "Seeds: tests/data and examples ($shared is absent, skipped)"
  shared=""
fi

# Seed files for a target: every file matching the patterns, up to 1 MiB (larger ones would
# be cut to -max_len anyway).
seed() {  # seed TARGET PATTERN...
  local dir="$build/seeds/$1"; shift
  rm -rf "$dir"; mkdir -p "$dir"
  local f
  for f in "$@"; do
    [ -f "$f" ] || continue
    [ "$(stat -c %s "$f")" -le 1048576 ] || continue
    cp "$f" "$dir/$(echo "$f" | tr '/' '_')"
  done
}
shopt -s nullglob
mesh_dirs=(tests/data/mesh tests/data/mesh/bad tests/data/scenes examples/* ${shared:+"$shared"})
globs() { local d e; for d in "${mesh_dirs[@]}"; do for e in "$@"; do echo "$d"/*."$e"; done; done; }
seed fuzz_read_medit $(globs mesh)
seed fuzz_read_gmsh $(globs msh)
seed fuzz_read_vtk $(globs vtk)
seed fuzz_read_vtu $(globs vtu)
seed fuzz_read_surface tests/data/surface/* $(globs obj off stl ply)
seed fuzz_scene tests/data/scenes/*.json examples/*/*.json
# TetGen: the .node text, a NUL byte, the .ele text.
rm -rf "$build/seeds/fuzz_read_tetgen"; mkdir -p "$build/seeds/fuzz_read_tetgen"
for node in $(globs node); do
  ele="${node%.node}.ele"
  [ -f "$ele" ] || continue
  { cat "$node"; printf '\0'; cat "$ele"; } > "$build/seeds/fuzz_read_tetgen/$(echo "${node%.node}" | tr '/' '_')"
done

max_len() {
  case "$1" in
    fuzz_scene) echo 16384 ;;
    *) echo 65536 ;;
  esac
}

# Leaks inside Debian's Assimp are not Sinew's (fuzz/lsan.supp says which).
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

# Readers that take a path get their inputs through files in tmpfs, removed at the end.
SINEW_FUZZ_SCRATCH="$(mktemp -d "$([ -d /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")/sinew-fuzz.XXXXXX")"
export SINEW_FUZZ_SCRATCH
trap 'rm -rf "$SINEW_FUZZ_SCRATCH"' EXIT

# Runs one target and leaves its summary line in logs/TARGET.summary and its status in
# logs/TARGET.status (0, or 1 for a finding).
fuzz_one() {  # fuzz_one TARGET
  local target="$1"
  local corpus="$build/corpus/$target" findings="$build/findings/$target" log="$build/logs/$target.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  local start rc=0
  start=$(date +%s)
  # A fixed seed (SINEW_FUZZ_SEED, default 1): the same inputs mutate the same way on every
  # machine, so a short run in CI repeats what a longer run here already explored.
  "$build/fuzz/$target" -seed="${SINEW_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 \
    -max_len="$(max_len "$target")" \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$build/seeds/$target" \
    > "$log" 2>&1 || rc=$?
  local elapsed runs speed found
  elapsed=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  found=$(find "$findings" -type f | wc -l)
  printf '%-18s %10s execs %7s exec/s %5ss  findings: %s\n' "$target" "${runs:-?}" "${speed:-?}" "$elapsed" \
    "$found" > "$build/logs/$target.summary"
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    echo 1 > "$build/logs/$target.status"
    {
      echo "  FINDING in $target (exit $rc); log: $log; inputs: $findings/"
      grep -m 5 -E '^==[0-9]+==ERROR|runtime error|deadly signal|timeout|out-of-memory|terminate called' "$log" || true
    } >&2
  else
    echo 0 > "$build/logs/$target.status"
  fi
  cat "$build/logs/$target.summary"
}

# The targets run SINEW_FUZZ_JOBS at a time (default: one per core); each is single-threaded,
# so this divides the wall time without changing what each target explores in its seconds.
mkdir -p "$build/logs"
rm -f "$build"/logs/*.summary "$build"/logs/*.status
running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  fuzz_one "$target" &
  running=$((running + 1))
done
wait

status=0
echo
echo "Fuzzing summary (${seconds} s per target, ${jobs} at a time):"
for target in "${targets[@]}"; do
  printf '  %s' "$(cat "$build/logs/$target.summary" 2>/dev/null || echo "$target: no result")"
  echo
  [ "$(cat "$build/logs/$target.status" 2>/dev/null || echo 1)" = 0 ] || status=1
done
exit "$status"
