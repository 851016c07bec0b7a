#!/usr/bin/env bash
# The distributed path's scaling table (docs/distributed.md): each box scene on 1 and 2 ranks,
# `repeats` times, printing the sorted wall times of the run (summary.json) and the per-rank
# costs of the median run. "serial" is the serial path (CHOLMOD, one thread); 1 rank is the
# distributed path on one rank (the scene with "linear_solver": "petsc"). Usage:
#   bench/distributed/scaling.sh [repeats]      (from the repository root, after a build with
#                                                PETSc; RANKS="1 2" picks the configurations,
#                                                SCENES="box_20k_damped" the scenes)
set -euo pipefail
repeats="${1:-3}"
sinew="${SINEW:-build/bin/sinew}"
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none --mca btl self,vader --mca mpi_yield_when_idle 1)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for scene in ${SCENES:-box_10k box_20k box_80k}; do
  # One rank takes the distributed path only when the scene asks for PETSc.
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j.setdefault('solver', {})['linear_solver'] = 'petsc'; json.dump(j, open(sys.argv[2], 'w'))" \
    "bench/distributed/$scene.json" "$out/$scene.petsc.json"
  for ranks in ${RANKS:-serial 1 2}; do
    times=()
    for ((k = 0; k < repeats; ++k)); do
      log="$out/${scene}_${ranks}_$k.log"
      if [ "$ranks" = serial ]; then
        "$sinew" run "bench/distributed/$scene.json" -o "$out/run" --threads 1 >"$log" 2>&1
      else
        "${mpirun[@]}" -n "$ranks" "$sinew" run "$out/$scene.petsc.json" -o "$out/run" \
          --petsc-options "${PETSC_BENCH_OPTIONS:-}" >"$log" 2>&1
      fi
      times+=("$(python3 -c "import json; print(json.load(open('$out/run/summary.json'))['wall_seconds'])") $log")
    done
    median="$(printf '%s\n' "${times[@]}" | sort -g | sed -n "$(( (repeats + 1) / 2 ))p")"
    echo "== $scene, ranks: $ranks, run wall seconds (sorted): $(printf '%s\n' "${times[@]}" | sort -g | cut -d' ' -f1 | tr '\n' ' ')"
    grep -E "^rank |iterations per step" "${median#* }" || true
  done
done
