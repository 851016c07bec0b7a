#!/usr/bin/env bash
# Peak memory per process of the distributed path (docs/distributed.md, "Memory per rank"): each
# box scene serially (CHOLMOD, one thread), on 1 rank and under `mpirun -n 2`, printing each
# process's maximum resident set size (GNU time's %M) in MB. Usage, from the repository root
# after a build with PETSc:
#   bench/distributed/memory.sh            (SCENES="box_10k box_80k" picks the scenes)
set -euo pipefail
sinew="${SINEW:-build/bin/sinew}"
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none --mca btl self,vader --mca mpi_yield_when_idle 1)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
peak() { /usr/bin/time -f "peak RSS %M kB" "$@" 2>&1 >/dev/null | sed -n 's/^peak RSS \([0-9]*\) kB$/\1/p' | awk '{printf " %.1f", $1 / 1024}'; }
# Each rank's GNU time writes its own file: through mpirun's forwarded stderr a rank's figure
# went missing now and then (printed as the rank exits).
two_ranks_peaks() {
  rm -f "$out"/rss.*
  "${mpirun[@]}" -n 2 sh -c '/usr/bin/time -o "$0.$OMPI_COMM_WORLD_RANK" -f "%M" "$@" >/dev/null 2>&1' "$out/rss" \
    "$sinew" run "$1" -o "$out/run" -q
  for rank in 0 1; do awk '{printf " %.1f", $1 / 1024}' "$out/rss.$rank"; done
}
for scene in ${SCENES:-box_10k box_20k box_80k}; do
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j.setdefault('solver', {})['linear_solver'] = 'petsc'; json.dump(j, open(sys.argv[2], 'w'))" \
    "bench/distributed/$scene.json" "$out/$scene.petsc.json"
  echo "$scene, peak RSS in MB:" \
    "serial$(peak "$sinew" run "bench/distributed/$scene.json" -o "$out/run" -q --threads 1)," \
    "1 rank$(peak "$sinew" run "$out/$scene.petsc.json" -o "$out/run" -q)," \
    "2 ranks (each)$(two_ranks_peaks "$out/$scene.petsc.json")"
done
