#!/usr/bin/env bash
# Sinew's two commands (see README.md):
#   ./build.sh          install what is missing, build (Release), run the default example
#   ./build.sh test     the same, then run the whole test suite
# The sinew program lands at build/bin/sinew.
set -euo pipefail
cd "$(dirname "$0")"

mode="${1:-example}"
case "$mode" in
  example|test) ;;
  *) echo "usage: ./build.sh [example|test]" >&2; exit 2 ;;
esac

scripts/install-dependencies.sh

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release ${SINEW_CMAKE_ARGS:-}
cmake --build build -j "$jobs"

if [ "$mode" = example ]; then
  build/bin/sinew run examples/01_cantilever/scene.json -o results/01_cantilever
  echo
  echo "The sinew program is build/bin/sinew (try: build/bin/sinew --help)."
  echo "Results of the default example are in results/01_cantilever: open frames.pvd in ParaView,"
  echo "or import surface_*.obj in Blender; per-step stats are in stats.csv."
  if ls build/python/sinew/_sinew.* >/dev/null 2>&1; then
    if (cd / && /usr/bin/python3 -c "import sinew" 2>/dev/null); then
      echo "Python: /usr/bin/python3 imports sinew from build/python (python/README.md)."
    else
      echo "Python: PYTHONPATH=$PWD/build/python /usr/bin/python3 imports sinew (python/README.md)."
    fi
  fi
else
  ctest --test-dir build --output-on-failure -j "$jobs"
fi
